"""One rank's box of a multi-process run: migration, halos, global reductions.

Domínguez et al. 2015, "Optimisation and SPH tricks", section 5, on MPI (mpi4py); the 2D and 3D
decomposition its future work asks for. Rank r owns the particles in its box of the grid (plan.py)
and holds, as ghosts, its neighbours' particles within the halo width of its box (across faces,
edges and corners); ghosts take part in PI as neighbours and are not integrated (sph/state.py's
role bits, which also say which neighbour sent a ghost).

- NL, once a step (`redistribute`): owned particles that left the box migrate to their new owner,
  any rank (all carried fields, so a Verlet integrator's v^{n-1} goes with them), the old ghosts
  go, the particles within the halo width of a neighbour's box are sent to it as its new ghosts,
  and the one sort of the step puts owned particles and ghosts into the cells. Every message is a
  typed buffer of the packed particles (mpi4py's buffer calls: no pickles); a receive learns its
  size from an all-to-all of the counts (migration) or by probing (halos). Both sides list a halo
  in particle-id order, so a refresh sends only the moving fields, slot to slot, with no ids.
- PI (`interact`): the first PI after NL sees fresh ghosts; any later one in the step (the
  symplectic corrector's) refreshes positions, velocities and densities (and the models' fields
  a ghost needs, a sub-particle stress: sph/state.py's halo_fields) first, overlapped with the
  interior particles' PI: post the exchange, evaluate the particles with no ghost in reach, wait,
  evaluate the particles next to the neighbours' boxes.
- The time step is the global minimum (the PI maxima are reduced over ranks), exclusions and
  boundary failures are counted globally, gauges are summed over ranks (each probe point is
  evaluated by the rank that owns it); each rank writes its own particles' part of an output or a
  checkpoint (output/), and only the PNG frames are gathered on rank 0.
- Balancing (`rebalance`): the faces along each cut axis move so that each interval of it carries
  the same weight: particles (count) or particles weighted by their rank's measured PI time per
  particle (time, for unequal hardware or load), from each rank's particles counted per bin of
  each axis's lattice on the device (only the bins come to the host). A rank that has filled
  CROWDED of its slots (owned and ghosts) makes the faces move at the next step, whatever the
  setting, to even out the owned particles, walls too: the water that gathers in one box does
  not run it out of slots. The faces of one axis are shared by every box along it (a rectilinear
  grid), so a balanced axis evens out the boxes' sums over the others, not each box.

Ghosts make a rank's sums the same sums, in the same order, as a single process makes: the cells
hold the same particles in the same (cell, x, id) order near a particle, and those farther than 2h
are rejected by the same test. So the particle data of R ranks are bit-identical to one rank's
(tests/test_mpi.py); the gauges sum partial sums over ranks, equal to rounding.
"""
import csv
import os
import time as wallclock

import numpy as np
import taichi as ti

from ..files import atomic_path
from ..sph.forces import ALL, FACE, INTERIOR
from ..sph.state import GHOST, ROLE_BOUNDARY, SEND, SOURCE_SHIFT
from . import faces as lattice
from .compact import Compactor

RELAXATION = 0.5  # share of the way a face moves towards its balanced place at a rebalance
# share of its slots past which a rank's box sheds particles at the next step, whatever
# parallel.balance says: a box the water gathers in would otherwise run out of slots
CROWDED = 0.85
REFRESH_TAG = 11  # a halo refresh's message; the NL halo's two (reals, ints) from SWAP_TAG
SWAP_TAG = 100    # (one message each way between two neighbours in each: no more tags are needed)
LEAVING, SHELL, GHOSTS = -1, -2, -3  # what GridDomain.wanted picks: emigrants, halos to send, ghosts


def offsets(counts):
    """Where each of consecutive blocks of `counts` begins."""
    return np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)


@ti.data_oriented
class GridDomain:
    def __init__(self, comm, state, grid, forces, plan, balance, balance_every, integrator):
        from mpi4py import MPI
        from mpi4py.util.dtlib import from_numpy_dtype

        self.MPI, self.comm, self.mpi_type = MPI, comm, from_numpy_dtype
        self.rank, self.size = comm.Get_rank(), comm.Get_size()
        self.state, self.grid, self.forces = state, grid, forces
        self.plan, self.dim = plan, state.dim
        self.halo_width = plan.halo_width
        self.shape, self.cut_axes = plan.grid, plan.cut_axes
        self.strides = [int(np.prod(plan.grid[a + 1:])) for a in range(self.dim)]  # C order over the grid
        self.periods = [plan.period(a) for a in range(self.dim)]
        self.neighbours = plan.neighbours(self.rank)  # ranks, ascending: a ghost's source is its place here
        # the faces per axis, and each neighbour's box (lo, hi per axis), on the device
        self.face_values = ti.field(ti.f64, (self.dim, max(max(plan.grid) - 1, 1)))
        self.neighbour_boxes = ti.field(ti.f64, (max(len(self.neighbours), 1), 2, self.dim))
        # per slot: bit k set where an owned particle lies within the halo width of neighbour k's box
        self.near_mask = ti.field(ti.i32, state.capacity)
        self.owner = ti.field(ti.i32, state.capacity)  # an emigrant's new owner at the last NL, else -1
        self.bin_edges = [lattice.bin_edges(plan.lo[a], plan.hi[a], plan.step) for a in range(self.dim)]
        # per cut axis and bin of its lattice: this rank's owned particles, and its owned fluid ones
        self.bin_counts = ti.field(ti.i32, (self.dim, 2, max(len(e) for e in self.bin_edges) - 1))
        self.compactor = Compactor(state.capacity)
        self.set_faces(plan.faces)
        self.balance, self.balance_every = balance, balance_every
        self.integrator = integrator
        self.excluded_total = 0      # over all ranks, as of the last count (health checks)
        self.real_columns, self.int_columns = self._columns(state)
        # pos, vel, rho, the mass where open boundaries set it (a wave inlet's buffer), then each model
        # field a ghost needs (a sub-particle stress PI reads), at its offset
        self.sends_mass = state.has_zones
        offsets = np.cumsum([2 * self.dim + 1 + int(self.sends_mass)] + [f.n for f in state.halo_fields])
        self.halo_layout = tuple(zip(state.halo_fields, offsets[:-1].tolist(), [f.n for f in state.halo_fields]))
        self.motion_columns = int(offsets[-1])
        # a refresh's lists: the slots sent (every neighbour's halo once, in id order) and, per
        # neighbour, the places in it of the particles that neighbour takes; the slots the ghosts
        # from each neighbour are in (id order), and all of them, one neighbour after another
        self.send_slots = np.zeros(0, np.int32)
        self.send_rows = [np.zeros(0, np.int64) for _ in self.neighbours]
        self.ghost_slots = [np.zeros(0, np.int32) for _ in self.neighbours]
        self.all_ghost_slots = np.zeros(0, np.int32)
        self.fresh = False           # ghosts current for the next PI (set by NL, used by PI)
        self.compute_seconds = 0.0   # this rank's PI time since the last balance (time balancing)
        self.total_compute = 0.0
        self.seconds = {"halo": 0.0, "migration": 0.0, "balance": 0.0}
        self.bytes_sent = 0
        self.history = []            # (step, faces, (owned, fluid) per rank, PI seconds per rank)
        self.crowded = False         # some rank past CROWDED of its slots at the last NL
        self.crowded_rebalances = 0
        self.earlier_rows = []       # balance.csv's rows from before a resume, as written

    @staticmethod
    def _columns(state):
        """(field, first column, components) of every carried field, real and integer apart."""
        reals, ints = [], []
        for field in state.carried.values():
            n = getattr(field, "n", None) or 0
            table = reals if field.dtype == state.real else ints
            first = table[-1][1] + max(table[-1][2], 1) if table else 0
            table.append((field, first, n))
        return reals, ints

    # ------------------------------------------------------------------ kernels
    @ti.kernel
    def _count_in_bins(self):
        """`bin_counts`: along each cut axis, the owned particles (row 0) and the owned fluid ones
        (row 1) in each bin of its lattice, as faces.histogram bins them (outside it: the end
        bins)."""
        s = self.state
        for a, row, k in self.bin_counts:
            self.bin_counts[a, row, k] = 0
        for i in range(s.n_live[None]):
            if (s.role[i] & GHOST) == 0:
                for a in ti.static(self.cut_axes):
                    last = ti.static(len(self.bin_edges[a]) - 2)
                    place = (ti.cast(s.pos[i][a], ti.f64) - ti.static(float(self.plan.lo[a]))) / ti.static(self.plan.step)
                    k = ti.cast(ti.min(ti.max(place, 0.0), ti.cast(last, ti.f64)), ti.i32)
                    ti.atomic_add(self.bin_counts[a, 0, k], 1)
                    if (s.role[i] & ROLE_BOUNDARY) == 0:
                        ti.atomic_add(self.bin_counts[a, 1, k], 1)

    @ti.kernel
    def _pack(self, slots: ti.types.ndarray(), reals: ti.types.ndarray(), ints: ti.types.ndarray()):
        for k in range(slots.shape[0]):
            i = slots[k]
            for field, first, n in ti.static(self.real_columns):
                if ti.static(n == 0):
                    reals[k, first] = field[i]
                else:
                    for c in ti.static(range(n)):
                        reals[k, first + c] = field[i][c]
            for field, first, n in ti.static(self.int_columns):
                ints[k, first] = field[i]

    @ti.kernel
    def _append(self, reals: ti.types.ndarray(), ints: ti.types.ndarray(), origin: ti.i32):
        """Particles from a message into the slots after the live ones: owned (origin 0) or
        ghosts from one neighbour (GHOST and the neighbour's place from SOURCE_SHIFT up)."""
        s = self.state
        first = s.n_live[None]
        for k in range(reals.shape[0]):
            i = first + k
            for field, col, n in ti.static(self.real_columns):
                if ti.static(n == 0):
                    field[i] = reals[k, col]
                else:
                    for c in ti.static(range(n)):
                        field[i][c] = reals[k, col + c]
            for field, col, n in ti.static(self.int_columns):
                field[i] = ints[k, col]
            s.role[i] = (s.role[i] & ROLE_BOUNDARY) | origin
            s.excluded[i] = 0
        s.n_live[None] = first + reals.shape[0]

    @ti.func
    def _owner(self, i):
        """The rank whose box holds particle i (a coordinate on a face belongs to the box above)."""
        owner = 0
        for a in ti.static(self.cut_axes):
            x, index = ti.cast(self.state.pos[i][a], ti.f64), 0
            for f in range(ti.static(self.shape[a] - 1)):
                if self.face_values[a, f] <= x:
                    index += 1
            owner += index * ti.static(self.strides[a])
        return owner

    @ti.func
    def _outside_by(self, x, lo, hi):
        return ti.max(ti.max(lo - x, x - hi), 0.0)

    @ti.func
    def _near(self, i, k):
        """Whether particle i lies in neighbour k's box grown by the halo width along every cut
        axis (the nearest image along a periodic one): plan.BoxPlan.near on the device."""
        near = True
        for a in ti.static(self.cut_axes):
            x = ti.cast(self.state.pos[i][a], ti.f64)
            lo, hi = self.neighbour_boxes[k, 0, a], self.neighbour_boxes[k, 1, a]
            gap = self._outside_by(x, lo, hi)
            if ti.static(self.periods[a] > 0):
                length = ti.static(self.periods[a])
                gap = ti.min(gap, ti.min(self._outside_by(x + length, lo, hi), self._outside_by(x - length, lo, hi)))
            if gap >= self.halo_width:
                near = False
        return near

    @ti.kernel
    def _classify(self):
        """Each owned live particle that left the box gets its new owner in `owner` (-1 for the
        rest); those and the ghosts are marked for the next sort to remove (not counted as
        excluded); the SEND bits are cleared."""
        s = self.state
        for i in range(s.n_live[None]):
            owner = self._owner(i)
            ghost = (s.role[i] & GHOST) != 0
            leaving = (not ghost) and s.excluded[i] == 0 and owner != self.rank
            self.owner[i] = owner if leaving else -1
            if ghost or leaving:
                s.excluded[i] = 1
            s.role[i] &= ~SEND

    @ti.kernel
    def _mark_near(self):
        """`near_mask` of every live slot: the neighbours whose boxes an owned particle lies within
        the halo width of (0 for ghosts and the excluded)."""
        s = self.state
        for i in range(s.n_live[None]):
            mask = 0
            if s.excluded[i] == 0 and (s.role[i] & GHOST) == 0:
                for k in range(ti.static(len(self.neighbours))):
                    if self._near(i, k):
                        mask |= 1 << k
            self.near_mask[i] = mask

    @ti.func
    def wanted(self, i, mode: ti.template()):
        """Whether the compactor takes slot i (compact.py): an emigrant (mode LEAVING, after
        _classify), an owned particle some neighbour needs (SHELL, after _mark_near), or a ghost
        (GHOSTS)."""
        s = self.state
        take = False
        if ti.static(mode == LEAVING):
            take = self.owner[i] >= 0
        elif ti.static(mode == SHELL):
            take = self.near_mask[i] != 0
        else:
            take = (s.role[i] & GHOST) != 0
        return take

    @ti.kernel
    def _mark_sent(self, slots: ti.types.ndarray()):
        for k in range(slots.shape[0]):
            self.state.role[slots[k]] |= SEND

    @ti.kernel
    def _pack_motion(self, slots: ti.types.ndarray(), buf: ti.types.ndarray()):
        s = self.state
        for k in range(slots.shape[0]):
            i = slots[k]
            for c in ti.static(range(self.dim)):
                buf[k, c] = s.pos[i][c]
                buf[k, self.dim + c] = s.vel[i][c]
            buf[k, 2 * self.dim] = s.rho[i]
            if ti.static(self.sends_mass):
                buf[k, 2 * self.dim + 1] = s.mass[i]
            for field, first, n in ti.static(self.halo_layout):
                for c in ti.static(range(n)):
                    buf[k, first + c] = field[i][c]

    @ti.kernel
    def _unpack_motion(self, slots: ti.types.ndarray(), buf: ti.types.ndarray()):
        s = self.state
        for k in range(slots.shape[0]):
            i = slots[k]
            for c in ti.static(range(self.dim)):
                s.pos[i][c] = buf[k, c]
                s.vel[i][c] = buf[k, self.dim + c]
            s.rho[i] = buf[k, 2 * self.dim]
            if ti.static(self.sends_mass):
                s.mass[i] = buf[k, 2 * self.dim + 1]
            for field, first, n in ti.static(self.halo_layout):
                for c in ti.static(range(n)):
                    field[i][c] = buf[k, first + c]

    # ------------------------------------------------------------------ host side
    def pack(self, slots):
        slots = np.ascontiguousarray(slots, dtype=np.int32)
        reals = np.empty((len(slots), self._width(self.real_columns)), self.state.np_real)
        ints = np.empty((len(slots), self._width(self.int_columns)), np.int32)
        if len(slots):
            self._pack(slots, reals, ints)
        return reals, ints

    @property
    def bytes_per_particle(self):
        """What one particle takes in a migration or NL halo message (every carried field)."""
        real = np.dtype(self.state.np_real).itemsize
        return self._width(self.real_columns) * real + self._width(self.int_columns) * 4

    @staticmethod
    def _width(columns):
        field, first, n = columns[-1]
        return first + max(n, 1)

    def append(self, message, origin):
        reals, ints = message
        if not len(reals):
            return
        n_live = int(self.state.n_live[None])
        if n_live + len(reals) > self.state.capacity:
            raise RuntimeError(
                f"rank {self.rank} needs {n_live + len(reals)} particle slots (owned and ghosts), "
                f"more than its {self.state.capacity}; raise parallel.capacity (a multiple of "
                "the most particles, owned and ghosts, a rank held at the start)")
        self._append(reals, ints, origin)

    def update_neighbours(self, steps, step, force):
        """NL over ranks: at a step due for it, or when a rank's slots were nearly full at the
        last NL, rebalance the faces; then migrate, refresh the ghosts and sort (cell lists
        only: `force` is for Verlet lists, refused over ranks)."""
        due = self.balance != "none" and steps and steps % self.balance_every == 0
        if step and steps and (due or self.crowded):
            self.rebalance(steps, self.crowded)
        self.redistribute()
        crowded = self.n_live() > CROWDED * self.state.capacity
        self.crowded = bool(self.comm.allreduce(crowded, op=self.MPI.LOR))

    def redistribute(self):
        """NL's multi-process part and the sort: migrate, replace the ghosts, sort once, index
        the halo. The particles to send are chosen on the device (compact.py): what comes to the
        host is their slots and ids, O(halo), never the whole layout."""
        start = wallclock.perf_counter()
        self._classify()
        emigrants, owner = self.compactor.selected(self.n_live(), self, LEAVING, self.owner)
        by_destination = np.argsort(owner, kind="stable")  # slot order within each destination
        emigrants, owner = emigrants[by_destination], owner[by_destination]
        reals, ints = self._migrate(self.pack(emigrants), np.bincount(owner, minlength=self.size))
        if len(reals):  # from every other rank, in rank order
            self.append((reals, ints), 0)
        middle = wallclock.perf_counter()
        self._exchange_ghosts()
        sort = wallclock.perf_counter()
        self.grid.update()  # NL's own work, as in a single process: not booked here
        indexing = wallclock.perf_counter()
        self._index_halo()
        self.fresh = True
        self.seconds["migration"] += middle - start
        self.seconds["halo"] += (sort - middle) + (wallclock.perf_counter() - indexing)

    def n_live(self):
        return int(self.state.n_live[None])

    @property
    def faces(self):
        """The faces per axis now (the plan's: set_faces moves them)."""
        return self.plan.faces

    def set_faces(self, faces):
        """The faces per axis, on the host (the plan) and the device, with the neighbours' boxes."""
        self.plan = self.plan.with_faces(faces)
        padded = np.zeros(self.face_values.shape)
        for a, values in enumerate(self.faces):
            padded[a, :len(values)] = values
        self.face_values.from_numpy(padded)
        boxes = np.zeros(self.neighbour_boxes.shape)
        for k, other in enumerate(self.neighbours):
            boxes[k] = self.plan.box(other)
        self.neighbour_boxes.from_numpy(boxes)

    def _migrate(self, message, counts):
        """All-to-all of the emigrants: `message` (reals, ints) holds counts[r] particles for
        each rank r, in rank order; returns what the others send here, in rank order. Only the
        counts and the two typed buffers cross (MPI's v-variant, no pickles)."""
        self.bytes_sent += sum(sent.nbytes for sent in message)
        incoming = np.zeros(self.size, np.int64)
        self.comm.Alltoall(np.asarray(counts, np.int64), incoming)
        received = []
        for sent in message:
            width = sent.shape[1]
            got = np.empty((int(incoming.sum()), width), sent.dtype)
            self.comm.Alltoallv([sent, (counts * width, offsets(counts) * width)],
                                [got, (incoming * width, offsets(incoming) * width)])
            received.append(got)
        return tuple(received)

    def _exchange_ghosts(self):
        """Send each neighbour the owned particles within the halo width of its box, in id order
        (marked SEND: PI takes them after the others); append what they send as ghosts, each
        with its neighbour's place. The particles any neighbour needs are chosen and packed once,
        then each neighbour's message is cut from them on the host."""
        shell, rows = self._shell()
        if len(shell):
            self._mark_sent(shell)
        reals, ints = self.pack(shell)
        outgoing = [(reals[r], ints[r]) for r in rows]
        self.bytes_sent += sum(a.nbytes + b.nbytes for a, b in outgoing)
        for k, message in enumerate(self._swap(outgoing)):
            self.append(message, GHOST | (k << SOURCE_SHIFT))

    def _shell(self):
        """(the slots of the owned particles some neighbour needs, in id order; per neighbour, the
        places in that list of those it needs), chosen on the device in one pass."""
        self._mark_near()
        slots, pid, mask = self.compactor.selected(self.n_live(), self, SHELL, self.state.pid, self.near_mask)
        order = np.argsort(pid, kind="stable")
        slots, mask = slots[order], mask[order]
        return slots, [np.flatnonzero((mask >> k) & 1) for k in range(len(self.neighbours))]

    def _swap(self, outgoing):
        """Each neighbour's message (reals, ints) sent, the neighbour's to us received, as typed
        buffers (tags SWAP_TAG and the next: reals, ints); each receive is sized by probing the
        message that came, so no count goes first."""
        requests = []
        for other, message in zip(self.neighbours, outgoing):
            for k, sent in enumerate(message):
                requests.append(self.comm.Isend(sent, dest=other, tag=SWAP_TAG + k))
        received, status = [], self.MPI.Status()
        for other, message in zip(self.neighbours, outgoing):
            got = []
            for k, sent in enumerate(message):
                self.comm.Probe(source=other, tag=SWAP_TAG + k, status=status)
                width = sent.shape[1]
                buf = np.empty((status.Get_count(self.mpi_type(sent.dtype)) // width, width), sent.dtype)
                self.comm.Recv(buf, source=other, tag=SWAP_TAG + k)
                got.append(buf)
            received.append(tuple(got))
        self.MPI.Request.Waitall(requests)
        return received

    def _index_halo(self):
        """After the sort: the slots to send on a refresh (chosen again: the same particles as the
        exchange's, the positions unchanged since) and, per neighbour, the slots its ghosts are in,
        each in id order (how both sides of a halo list it)."""
        self.send_slots, self.send_rows = self._shell()
        slots, pid, role = self.compactor.selected(self.n_live(), self, GHOSTS, self.state.pid, self.state.role)
        order = np.argsort(pid, kind="stable")
        slots, source = slots[order], role[order] >> SOURCE_SHIFT
        self.ghost_slots = [slots[source == k] for k in range(len(self.neighbours))]
        self.all_ghost_slots = np.concatenate(self.ghost_slots) if self.neighbours else slots

    def interact(self):
        """PI with current ghosts; the global time-step maxima into forces.stats."""
        if self.fresh:
            self._timed_compute(ALL)
        else:
            self._refresh_overlapped()
        self.fresh = False
        stats = self.forces.stats.to_numpy()
        self.comm.Allreduce(self.MPI.IN_PLACE, stats, op=self.MPI.MAX)
        self.forces.stats.from_numpy(stats)

    def _timed_compute(self, part):
        start = wallclock.perf_counter()
        self.forces.compute(part)
        ti.sync()
        elapsed = wallclock.perf_counter() - start
        self.compute_seconds += elapsed
        self.total_compute += elapsed

    def _refresh_overlapped(self):
        """Post the halo refresh, evaluate the interior, wait, update the ghosts, evaluate the
        particles next to the neighbours' boxes."""
        start = wallclock.perf_counter()
        requests, received = self._post_refresh()
        posted = wallclock.perf_counter()
        self._timed_compute(INTERIOR)
        waited = wallclock.perf_counter()
        self._finish_refresh(requests, received)
        self.seconds["halo"] += (posted - start) + (wallclock.perf_counter() - waited)
        self._timed_compute(FACE)

    def refresh_ghosts(self):
        """The ghosts' positions, velocities and densities from their owners now (after a pass that
        set owned particles' values between NL and PI: the open boundaries' buffers)."""
        start = wallclock.perf_counter()
        self._finish_refresh(*self._post_refresh())
        self.seconds["halo"] += wallclock.perf_counter() - start

    def _post_refresh(self):
        """Post the halo refresh's sends and receives: (requests, one receive buffer for every
        ghost, a view of it per neighbour). The moving fields of every particle sent are packed
        once; each neighbour's message is cut from them."""
        columns, real = self.motion_columns, self.state.np_real
        received = np.empty((len(self.all_ghost_slots), columns), real)
        views = np.split(received, np.cumsum([len(g) for g in self.ghost_slots])[:-1]) if self.neighbours else []
        packed = np.empty((len(self.send_slots), columns), real)
        if len(packed):
            self._pack_motion(self.send_slots, packed)
        requests, self._sent = [], []
        for other, view, rows in zip(self.neighbours, views, self.send_rows):
            requests.append(self.comm.Irecv(view, source=other, tag=REFRESH_TAG))
            out = packed[rows]
            self.bytes_sent += out.nbytes
            self._sent.append(out)  # alive until the send completes
            requests.append(self.comm.Isend(out, dest=other, tag=REFRESH_TAG))
        return requests, received

    def _finish_refresh(self, requests, received):
        """Wait for the refresh and write the ghosts' new values, every neighbour's at once."""
        self.MPI.Request.Waitall(requests)
        if len(received):
            self._unpack_motion(self.all_ghost_slots, received)
        self._sent = []

    # ------------------------------------------------------------------ balancing
    def rebalance(self, step, crowded=False):
        """New faces along each cut axis from the global weight histogram on its lattice: by
        count, each fluid particle weighs 1 (the first approach of Domínguez et al. 2015: fluid
        particles carry the work); by time, each owned particle weighs its rank's PI seconds per owned
        particle (the second); `crowded` (a rank's slots nearly full), each owned particle, walls
        too, weighs 1, so that the boxes along each axis hold as many. Each face moves RELAXATION
        of the way from where it is (measured times are noisy; a face that jumps to every estimate
        makes particles migrate to and fro). The bins are counted on the device; only they come to
        the host, every axis's in one reduction."""
        start = wallclock.perf_counter()
        self._count_in_bins()
        bins = self.bin_counts.to_numpy().astype(np.float64)
        owned, fluid = bins[self.cut_axes[0]]  # each particle counted once along any axis
        counts = self.comm.allgather((int(owned.sum()), int(fluid.sum())))
        seconds = self.compute_seconds
        times = self.comm.allgather(seconds)
        # by time once every rank has a period of PI behind it that holds no compilation
        if crowded:
            hist = bins[:, 0]
            self.crowded_rebalances += 1
        elif self.balance == "time" and self.history and min(times) > 0:
            hist = bins[:, 0] * (seconds / max(owned.sum(), 1.0))
        else:
            hist = bins[:, 1]
        hist = np.ascontiguousarray(hist)
        self.comm.Allreduce(self.MPI.IN_PLACE, hist, op=self.MPI.SUM)
        faces = list(self.faces)
        for a in self.cut_axes:
            edges = self.bin_edges[a]
            target = lattice.faces_from_histogram(edges, hist[a, :len(edges) - 1], self.shape[a], self.halo_width)
            faces[a] = lattice.relax_faces(self.faces[a], target, RELAXATION, edges, self.halo_width)
        self.set_faces(faces)
        self.history.append((step, self.faces, counts, times))
        self.compute_seconds = 0.0
        self.seconds["balance"] += wallclock.perf_counter() - start

    # ------------------------------------------------------------------ reductions and gathers
    def excluded(self):
        """Fluid particles excluded so far over all ranks, as of the last `count_excluded`."""
        return self.excluded_total

    def count_excluded(self):
        """Sum the ranks' excluded counts (every rank must call it)."""
        self.excluded_total = self.sum(int(self.integrator.n_excluded[None]))
        return self.excluded_total

    def resume_excluded(self, total):
        """A checkpoint's excluded count: the total over ranks, carried on by rank 0's integrator."""
        self.excluded_total = total
        return total if self.rank == 0 else 0

    def sharing(self):
        """What a checkpoint keeps of how the particles are shared out: the grid and its faces."""
        return {"grid": np.asarray(self.shape, dtype=np.int64),
                **{f"faces_{'xyz'[a]}": np.asarray(self.faces[a], dtype=np.float64) for a in range(self.dim)}}

    def adopt_sharing(self, saved):
        """Before a checkpoint's particles are read: on the grid that wrote it, take its faces,
        where each rank's share fitted its slots (the faces balanced since the start may lie far
        from the build's: a dam break's water gathers in one box); on another grid, keep the
        build's."""
        grid = saved.get("grid")
        if grid is not None and tuple(int(n) for n in grid) == tuple(self.shape):
            self.set_faces([np.asarray(saved[f"faces_{'xyz'[a]}"], dtype=np.float64) for a in range(self.dim)])

    def bcast(self, value):
        """Rank 0's `value` on every rank."""
        return self.comm.bcast(value, root=0)

    def allgather(self, value):
        return self.comm.allgather(value)

    def describe(self):
        return f", {self.size} ranks: {self.plan.describe()}"

    def sum(self, value):
        return self.comm.allreduce(value, op=self.MPI.SUM)

    def max(self, value):
        return self.comm.allreduce(value, op=self.MPI.MAX)

    def sum_array(self, array):
        array = np.ascontiguousarray(array, dtype=np.float64)
        self.comm.Allreduce(self.MPI.IN_PLACE, array, op=self.MPI.SUM)
        return array

    def max_field(self, field):
        """The largest of a small device field's entries over ranks, in place (an open boundary's
        surface levels)."""
        values = np.ascontiguousarray(field.to_numpy(), dtype=np.float64)
        self.comm.Allreduce(self.MPI.IN_PLACE, values, op=self.MPI.MAX)
        field.from_numpy(values.astype(field.to_numpy().dtype))

    def sum_field(self, field):
        """Sum a small device field over ranks, in place (the floating bodies' integer loads: exact)."""
        values = field.to_numpy()
        self.comm.Allreduce(self.MPI.IN_PLACE, values, op=self.MPI.SUM)
        field.from_numpy(values)

    def owns(self, points):
        """Which of `points` (N, dim) lie in this rank's box."""
        points = np.asarray(points).reshape(-1, self.dim)
        return self.plan.owners(points[:, list(self.cut_axes)]) == self.rank

    def gather_snapshot(self, snap):
        """The owned snapshots of all ranks as one, ordered by id, on rank 0 (None elsewhere)."""
        parts = self.comm.gather(snap, root=0)
        if self.rank != 0:
            return None
        merged = {key: np.concatenate([p[key] for p in parts]) for key in snap}
        order = np.argsort(merged["id"], kind="stable")
        return {key: value[order] for key, value in merged.items()}

    def agree(self, stop, save):
        """(any rank stops, rank 0 saves): decisions taken on one rank's clock or signal, made
        the same on all."""
        flags = np.array([int(stop), int(save) if self.rank == 0 else 0])
        self.comm.Allreduce(self.MPI.IN_PLACE, flags, op=self.MPI.MAX)
        return bool(flags[0]), bool(flags[1])

    def gather_reports(self, steps):
        """One line per rank, on rank 0: where its communication time went, what it sent per step."""
        parts = ", ".join(f"{k} {v:.2f} s" for k, v in self.seconds.items())
        line = (f"rank {self.rank}: {parts}, PI compute {self.total_compute:.2f} s; "
                f"{self.bytes_sent / max(steps, 1):,.0f} bytes sent per step")
        if self.rank == 0 and self.crowded_rebalances:
            line += (f"; {self.crowded_rebalances} rebalances by particle count when a rank had used "
                     f"{CROWDED:.0%} of its slots (parallel.capacity)")
        return self.comm.gather(line, root=0) or []

    def _balance_header(self):
        return (["step"] + [f"face_{'xyz'[a]}{k}" for a in self.cut_axes for k in range(1, self.shape[a])]
                + [f"particles_{r}" for r in range(self.size)]
                + [f"fluid_{r}" for r in range(self.size)] + [f"pi_seconds_{r}" for r in range(self.size)])

    def resume_balance_table(self, folder, steps):
        """At a resume from step `steps`: keep the rows of balance.csv before it, when the run
        before had the same grid (another grid's table starts afresh). A rebalance at a step
        comes before that step's NL, after the checkpoint of the step before: the resumed run
        makes the one at `steps` again (a killed run may have written it with a later checkpoint)."""
        path = os.path.join(folder, "balance.csv")
        if not os.path.exists(path):
            return
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        if rows and rows[0] == self._balance_header():
            self.earlier_rows = [row for row in rows[1:] if int(row[0]) < steps]

    def write_balance_table(self, folder):
        """balance.csv: at every rebalance, the step, the new faces (face_x1 .. along x, then y, z:
        the cut axes), each rank's owned particles
        and owned fluid particles, and its PI seconds over the period before (a resumed run's
        table goes on from the rows of the run it resumed)."""
        path = os.path.join(folder, "balance.csv")
        with atomic_path(path) as tmp:
            with open(tmp, "w", newline="") as f:
                out = csv.writer(f)
                out.writerow(self._balance_header())
                out.writerows(self.earlier_rows)
                for step, faces, counts, times in self.history:
                    out.writerow([step] + [f"{x:.6g}" for a in self.cut_axes for x in faces[a]] + [c[0] for c in counts]
                                 + [c[1] for c in counts] + [f"{t:.4g}" for t in times])
