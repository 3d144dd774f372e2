"""NL alternative: Verlet neighbour lists (Verlet 1967; Domínguez et al. 2015, "Optimisation and
SPH tricks", section 2.1).

Each particle stores the slots of its neighbours within 2h + skin, found through the cell grid
(whose cells are enlarged by the skin): fluid particles their fluid neighbours, then their boundary
neighbours; boundary particles their fluid neighbours, floating ones their boundary neighbours
too. Between rebuilds the particles keep their
slots (no reorder) and PI walks the list instead of the cell rows, testing r < 2h as before.

- classic (`solver.verlet.rebuild_every: C`): rebuilt every C steps; a pair that closes in from
  beyond 2h + skin within C steps is missed (the skin must cover C steps of motion);
- improved (`rebuild_every: 0`, the default): rebuilt when some particle (fluid, or of a moving or
  floating body) has moved more than half the skin since the last build, so no pair is ever missed.
Either is rebuilt when a particle was excluded, and when a checkpoint re-sorts the cells. Deciding
reads the excluded count (and, improved, the largest displacement) back every step: a host round
trip per step that the cell-list default does not make. The list costs K slots of 4 bytes per
particle, K about (1 + skin)^dim times the neighbour count: the memory the paper weighs against a
few per cent of speed. A list is indexed by 32-bit integers (i * K), so capacity x K must stay
below 2^31: some 4.5 million particles in 3D, and 17 GB of list at that (`check_list_size`).
"""

import math

import taichi as ti

from .cells import BOUNDARY_GROUP, FLUID_GROUP
from .neighbours import Neighbours

INDEX_LIMIT = 2 ** 31 - 1  # the largest 32-bit index


def list_capacity(params, skin):
    """Slots per particle: twice the neighbours of a lattice particle within 2h + skin, which
    leaves room for compression well beyond the 1 % of weakly compressible flow."""
    reach = (2.0 * params.h + skin) / params.dp
    volume = math.pi * reach ** 2 if params.dim == 2 else 4.0 / 3.0 * math.pi * reach ** 3
    return int(2 * volume) + 16


class ListTooLarge(ValueError):
    """A Verlet list whose indices 32-bit integers cannot hold (the driver reports it as the case key
    solver.neighbour_list)."""


def check_list_size(capacity, slots):
    """Refuse a list whose last index (capacity x slots) a 32-bit integer cannot hold."""
    if capacity * slots > INDEX_LIMIT:
        raise ListTooLarge(f"cells for {capacity:,} particle slots: a Verlet list of {slots} slots each indexes "
                           f"{capacity * slots:,} entries, more than 32-bit indices reach ({INDEX_LIMIT:,}); "
                           f"lists hold at most {INDEX_LIMIT // slots:,} particles here")


@ti.data_oriented
class VerletList:
    def __init__(self, state, grid, params, n_excluded, floating=None):
        """`floating`: the floating bodies, whose particles list their boundary neighbours too
        (the walls and other bodies push them); None or inactive: none."""
        self.state, self.grid = state, grid
        self.floating = floating
        self.has_floating = floating is not None and floating.active
        self.dim = params.dim
        skin = params.verlet_skin
        self.radius2 = (2.0 * params.h + skin) ** 2
        self.cells = Neighbours(state, grid, self.radius2)  # the walk that builds the lists
        self.half_skin2 = (0.5 * skin) ** 2
        self.rebuild_every = params.verlet_rebuild_every
        self.n_excluded = n_excluded  # the integrator's count: a rise means a rebuild
        self.slots = list_capacity(params, skin)
        cap = state.capacity
        check_list_size(cap, self.slots)
        self.nbr = ti.field(ti.i32, cap * self.slots)  # particle i's list starts at i * slots
        self.n_fluid_nbr = ti.field(ti.i32, cap)
        self.n_nbr = ti.field(ti.i32, cap)
        self.pos_at_build = ti.Vector.field(self.dim, state.real, cap)
        self.overflow = ti.field(ti.i32, ())
        self.move2 = ti.field(state.real, ())
        self.excluded_at_build = -1
        self.steps_since_build = 0
        self.builds = 0

    # ------------------------------------------------------------------ used by PI kernels
    @ti.func
    def row_range(self, group, i):
        base = i * self.slots
        begin, end = base, base + self.n_fluid_nbr[i]
        if group == BOUNDARY_GROUP:
            begin, end = end, base + self.n_nbr[i]
        return begin, end

    @ti.func
    def slot(self, k):
        return self.nbr[k]

    # ------------------------------------------------------------------ the NL stage
    def update(self, step=True, force=False):
        """Rebuild (cell sort, then the lists) when the criterion says so or when forced; `step`:
        called by a step (counts towards rebuild_every), not between steps. The criterion depends
        only on the state, so a check between steps (outputs) does not change when rebuilds
        happen, and runs stay independent of the output frequency."""
        excluded = int(self.n_excluded[None])
        if step:
            self.steps_since_build += 1
        elif self.rebuild_every:
            force = True  # a classic list may be stale: probes between steps get fresh cells
        if self.rebuild_every:
            due = self.steps_since_build > self.rebuild_every
        else:
            self._max_move2()
            due = self.move2[None] > self.half_skin2
        if force or due or excluded != self.excluded_at_build:
            self.grid.update()
            self.build()
            if self.overflow[None]:
                raise RuntimeError(f"a particle has more than {self.slots} neighbours within 2h + skin: "
                                   "the fluid is far denser than at rest; use solver.neighbour_list: cells")
            self.excluded_at_build = excluded
            self.steps_since_build = 1 if step else 0
            self.builds += 1

    @ti.kernel
    def _max_move2(self):
        """The largest squared displacement of a particle since the last build: fluid, and
        boundary particles that a prescribed motion or the water moves (fixed ones stay at 0)."""
        s = self.state
        self.move2[None] = 0.0
        for i in range(s.n_live[None]):
            ti.atomic_max(self.move2[None], (s.pos[i] - self.pos_at_build[i]).norm_sqr())

    @ti.kernel
    def build(self):
        s = self.state
        self.overflow[None] = 0
        for i in range(s.n_live[None]):
            pos_i = s.pos[i]
            self.pos_at_build[i] = pos_i
            listed = ti.Struct(base=i * self.slots, n=0)
            self.cells.around(pos_i, FLUID_GROUP, self.radius2, i, self.enter, listed)
            self.n_fluid_nbr[i] = ti.min(listed.n, self.slots)
            if self.lists_walls(i):
                self.cells.around(pos_i, BOUNDARY_GROUP, self.radius2, i, self.enter, listed)
            if listed.n > self.slots:
                self.overflow[None] = 1
            self.n_nbr[i] = ti.min(listed.n, self.slots)

    @ti.func
    def lists_walls(self, i):
        """Whether particle i lists its boundary neighbours: fluid and floating particles do."""
        walls = i < self.state.n_fluid[None]
        if ti.static(self.has_floating):
            walls = walls or self.floating.body_of(i) >= 0
        return walls

    @ti.func
    def enter(self, group: ti.template(), i, j, r, r2, listed: ti.template()):
        """Slot j into particle i's list (counted past the end, so that an overflow shows)."""
        if listed.n < self.slots:
            self.nbr[listed.base + listed.n] = j
        listed.n += 1
