"""ParticleState: the particle data as Taichi fields (SoA), allocated once at capacity.

The live particles are the first `n_live` slots, fluid first: slots [0, n_fluid) are fluid and
[n_fluid, n_live) boundary, an order the neighbour list (sph/cells.py) restores at every step.
`carried` names the fields that the reorder moves with the particles (integrators add theirs):
together with the counts they are the whole particle state, what a checkpoint saves.

With `layout: packed` (solver.layout) a particle's position and density sit side by side in
memory, and its velocity and mass: the four things PI reads of every neighbour come in two
records, not four arrays (Domínguez et al. 2015, "Optimisation and SPH tricks", section 4, pack
pos+press and vel+rho as float4).

In a multi-process run (parallel/domain.py) a rank's slots also hold ghosts, copies of the
neighbouring ranks' particles within the halo width: they take part in PI as neighbours and are not
integrated. A `role` field then says, per particle, its kind and whether it is a ghost (and from
which neighbour) or an owned particle the neighbours need (ROLE_* bits); the sort reads the kind
from it instead of from the slot.
"""

from dataclasses import dataclass

import numpy as np
import taichi as ti
from taichi.lang.util import to_numpy_type

from ..geometry.particles import BOUNDARY, FLUID

ROLE_BOUNDARY = 1                       # the kind: fluid 0, boundary 1
GHOST = 2                               # a copy of a neighbouring rank's particle
SEND = 4                                # an owned particle within the halo width of a neighbour's box
SOURCE_SHIFT = 3                        # a ghost's bits from here: which neighbour sent it
FILL_ROWS = 1 << 16  # particles per host-to-device copy when a field is filled (see _fill)


@ti.kernel
def _copy_rows(field: ti.template(), rows: ti.types.ndarray(), first: ti.i32, components: ti.template()):
    """field[first + k] = rows[k] (components > 0: a vector field, rows (k, components))."""
    for k in range(rows.shape[0]):
        if ti.static(components == 0):
            field[first + k] = rows[k]
        else:
            for c in ti.static(range(components)):
                field[first + k][c] = rows[k, c]


@dataclass(frozen=True)
class ParticleField:
    """A per-particle field a model declares (sph/viscosity/model.py): its name (the state's
    attribute), its components, whether the cell sort carries it with its particle (a value one
    step leaves for the next) and whether a ghost needs it (sent with every halo refresh)."""
    name: str
    components: int
    carried: bool
    halo: bool


@ti.data_oriented
class ParticleState:
    def __init__(self, particles, real, shifting=False, capacity=None, ids=None, roles=False,
                 layout="packed", reference=False, slip=False, fields=(), zone_bodies=None):
        """`capacity`: slots to allocate (default the particle count); `ids`: the particles'
        ids (default 0..N-1); `roles`: allocate the role field (a multi-process run); `layout`:
        'packed' interleaves (position, density) and (velocity, mass) per particle, the
        4-vectors of Domínguez et al. 2015 (section 4; pressure and sound speed are derived from
        the density, not stored), 'separate' gives each its own array. `reference`: keep every
        particle's place at t = 0 (`pos_ref`, where a moving body's motion starts; bodies/motion.py).
        `slip`: keep the velocity each mDBC wall particle shows the fluid (`wall_vel`, sph/boundary/mdbc.py).
        `fields`: the ParticleFields the models declare (a viscosity's sub-particle stress), each an
        attribute of its name, zero at the start. `zone_bodies`: with open boundaries, the body index
        of the first zone's particles (geometry/buffers.py): a `zone` field then says, per particle,
        0 for water and k + 1 for a buffer particle of zone k (sph/open_boundary.py), and the role
        field is allocated (a particle made in a free slot carries its kind there)."""
        n, dim = particles.n, particles.pos.shape[1]
        capacity = capacity or n
        self.capacity, self.dim, self.real = capacity, dim, real
        cap = capacity
        self.pos = ti.Vector.field(dim, real)
        self.vel = ti.Vector.field(dim, real)
        self.rho = ti.field(real)
        self.mass = ti.field(real)
        if layout == "packed":  # what a neighbour loop reads of particle j: two 16-byte records
            ti.root.dense(ti.i, cap).place(self.pos, self.rho)
            ti.root.dense(ti.i, cap).place(self.vel, self.mass)
        else:
            for field in (self.pos, self.vel, self.rho, self.mass):
                ti.root.dense(ti.i, cap).place(field)
        self.pid = ti.field(ti.i32, cap)      # particle id, fixed for the life of a particle
        self.body = ti.field(ti.i32, cap)     # geometry entry that made it (gauges, colouring)
        self.acc = ti.Vector.field(dim, real, cap)   # PI output: dv/dt without gravity
        self.drho = ti.field(real, cap)              # PI output: drho/dt
        self.excluded = ti.field(ti.i32, cap)         # set by SU, removed by the next NL
        if shifting:  # PI output for particle shifting: grad C and div r (Lind et al. 2012)
            self.grad_c = ti.Vector.field(dim, real, cap)
            self.div_r = ti.field(real, cap)
        roles = roles or zone_bodies is not None
        self.has_roles = roles
        if roles:
            self.role = ti.field(ti.i32, cap)
        self.n_live = ti.field(ti.i32, ())
        self.n_fluid = ti.field(ti.i32, ())
        self.extent = ti.field(real, ())  # largest_fluid_x's reduction, on the device
        self.carried = {"pos": self.pos, "vel": self.vel, "rho": self.rho, "mass": self.mass,
                        "pid": self.pid, "body": self.body}
        if roles:
            self.carried["role"] = self.role
        self.has_zones = zone_bodies is not None
        if self.has_zones:
            self.zone = ti.field(ti.i32, cap)
            self.carried["zone"] = self.zone
        if reference:
            self.pos_ref = ti.Vector.field(dim, real, cap)
            self.carried["pos_ref"] = self.pos_ref
        self.has_walls = particles.wall is not None
        if self.has_walls:  # modified dynamic boundaries: mirror node - position (geometry/walls.py, sph/boundary/mdbc.py)
            self.wall = ti.Vector.field(dim, real, cap)
            self.carried["wall"] = self.wall
            if reference:  # a moving body's offsets turn with it from these
                self.wall_ref = ti.Vector.field(dim, real, cap)
                self.carried["wall_ref"] = self.wall_ref
        self.has_slip = slip and self.has_walls
        if self.has_slip:  # carried: a gauge between steps reads the velocity the last PI saw
            self.wall_vel = ti.Vector.field(dim, real, cap)
            self.carried["wall_vel"] = self.wall_vel
        self.halo_fields = []  # the models' fields a ghost needs: sent with the halo (parallel/domain.py)
        for spec in fields:
            field = ti.Vector.field(spec.components, real, cap)
            setattr(self, spec.name, field)
            if spec.carried:
                self.carried[spec.name] = field
            if spec.halo:
                self.halo_fields.append(field)
        order = np.argsort(particles.kind, kind="stable")  # fluid (0) before boundary (1)
        self.np_real = np.float64 if real == ti.f64 else np.float32
        ids = np.arange(n) if ids is None else np.asarray(ids)
        initial = {"pos": particles.pos, "vel": particles.vel, "rho": particles.rho,
                   "mass": particles.mass, "pid": ids, "body": particles.body, "pos_ref": particles.pos,
                   "wall": particles.wall, "wall_ref": particles.wall, "wall_vel": particles.vel}
        for spec in fields:
            initial[spec.name] = np.zeros((n, spec.components))
        if roles:
            initial["role"] = np.where(particles.kind == BOUNDARY, ROLE_BOUNDARY, 0)
        if self.has_zones:
            initial["zone"] = np.where((particles.kind == FLUID) & (particles.body >= zone_bodies),
                                       particles.body - zone_bodies + 1, 0)
        for name, field in self.carried.items():
            self._fill(field, initial[name], n, order)
        self.excluded.fill(0)
        self.n_live[None] = n
        self.n_fluid[None] = particles.n_fluid

    @staticmethod
    def _fill(field, values, n, order=None):
        """Slots [0, n) of `field` from `values` (taken in `order` if given), in the field's own
        dtype, and zero beyond; a cast that would change the kind of number (fractions into an
        integer field) is an error, not a truncation. The copy goes FILL_ROWS particles at a
        time: no full-size host copy is made, and Taichi, which keeps the arguments of the call
        that compiled a kernel, keeps one block, not the field's contents."""
        dtype = to_numpy_type(field.dtype)
        values = np.asarray(values)
        if not np.can_cast(values.dtype, dtype, casting="same_kind"):
            raise TypeError(f"cannot fill a {np.dtype(dtype).name} field from {values.dtype.name} values")
        field.fill(0)
        for first in range(0, n, FILL_ROWS):
            rows = slice(first, min(first + FILL_ROWS, n))
            block = values[rows] if order is None else values[order[rows]]
            _copy_rows(field, np.ascontiguousarray(block, dtype=dtype), first, getattr(field, "n", None) or 0)

    def add_carried(self, **fields):
        self.carried.update(fields)

    # ------------------------------------------------------------------ on the device
    @ti.func
    def has_mirror(self, i):
        """Boundary particle i takes its density from the fluid at its mirror node (modified dynamic
        boundaries): it has a wall offset."""
        has = False
        if ti.static(self.has_walls):
            has = self.wall[i].norm_sqr() > 0
        return has

    @ti.func
    def viscous_velocity(self, i):
        """The velocity boundary particle i shows the fluid in the viscous terms: its body's, or
        under mDBC with `physics.wall_velocity` no_slip or free_slip, the one its mirror node
        gives it (sph/boundary/mdbc.py)."""
        vel = self.vel[i]
        if ti.static(self.has_slip):
            if self.has_mirror(i):
                vel = self.wall_vel[i]
        return vel

    @ti.func
    def in_buffer(self, i):
        """A buffer particle of an open boundary's zone: it moves at its zone's velocity, which
        sph/open_boundary.py sets, and keeps the density set there (never without zones)."""
        buffer = False
        if ti.static(self.has_zones):
            buffer = self.zone[i] != 0
        return buffer

    @ti.func
    def is_ghost(self, i):
        """A copy of another rank's particle (never in a single-process run)."""
        ghost = False
        if ti.static(self.has_roles):
            ghost = (self.role[i] & GHOST) != 0
        return ghost

    @ti.func
    def is_boundary(self, i, n_fluid):
        """The kind of slot i before the sort: from the role, or from the slot (fluid first)."""
        boundary = i >= n_fluid
        if ti.static(self.has_roles):
            boundary = (self.role[i] & ROLE_BOUNDARY) != 0
        return boundary

    # ------------------------------------------------------------------ on the host
    def largest_fluid_x(self):
        """The largest x of this process's own fluid particles (-inf without any), reduced on the
        device: one number comes back, not the positions."""
        self._largest_fluid_x()
        return float(self.extent[None])

    @ti.kernel
    def _largest_fluid_x(self):
        self.extent[None] = -ti.math.inf
        for i in range(self.n_fluid[None]):
            if not self.is_ghost(i):
                ti.atomic_max(self.extent[None], self.pos[i][0])

    def owned(self):
        """Slots [0, n_live) that this process integrates (all but the ghosts), as a mask."""
        n_live = int(self.n_live[None])
        if not self.has_roles:
            return np.ones(n_live, dtype=bool)
        return (self.role.to_numpy()[:n_live] & GHOST) == 0

    def save(self):
        """The owned particle state as numpy arrays (in slot order: fluid first), with the counts;
        the role is left out (a run on any number of ranks can load it)."""
        n_live, n_fluid = self.counts()
        keep = self.owned()
        arrays = {name: self.carried[name].to_numpy()[:n_live][keep] for name in self.saved_keys}
        arrays.update(n_live=np.int64(keep.sum()), n_fluid=np.int64(keep[:n_fluid].sum()))
        return arrays

    @property
    def saved_keys(self):
        """The per-particle arrays `save` writes: every carried field but the role."""
        return tuple(name for name in self.carried if name != "role")

    def load(self, arrays):
        """Inverse of `save` (the excluded flags are clear: `save` follows a neighbour-list update)."""
        n_live, n_fluid = int(arrays["n_live"]), int(arrays["n_fluid"])
        if n_live > self.capacity:  # a resume on other ranks than wrote it, into boxes that hold less
            raise RuntimeError(f"the checkpoint gives this rank {n_live} particles, more than its {self.capacity} "
                               "slots; raise parallel.capacity (a multiple of the most particles, owned and "
                               "ghosts, a rank held at the start)")
        for name, field in self.carried.items():
            if name == "role":
                values = np.where(np.arange(n_live) < n_fluid, 0, ROLE_BOUNDARY)
            else:
                values = arrays[name]
            self._fill(field, values, n_live)
        self.excluded.fill(0)
        self.n_live[None] = n_live
        self.n_fluid[None] = n_fluid

    def counts(self):
        """(live slots, fluid slots): ghosts included in a multi-process run."""
        return int(self.n_live[None]), int(self.n_fluid[None])

    def snapshot(self, extra=None):
        """Owned particles as numpy arrays, ordered by particle id: pos, vel, rho, mass, kind, id,
        body, with open boundaries zone (0 water, k + 1 a buffer particle of zone k), and the
        fields in `extra` ({name: per-slot field}) under their names."""
        n_live, n_fluid = self.counts()
        keep = self.owned()
        pid = self.pid.to_numpy()[:n_live][keep]
        order = np.argsort(pid, kind="stable")
        kind = np.where(np.arange(n_live) < n_fluid, FLUID, BOUNDARY).astype(np.int32)[keep]

        def live(field):
            return field.to_numpy()[:n_live][keep][order]

        snap = {"pos": live(self.pos), "vel": live(self.vel), "rho": live(self.rho),
                "mass": live(self.mass), "kind": kind[order], "id": pid[order],
                "body": live(self.body)}
        if self.has_zones:
            snap["zone"] = live(self.zone)
        snap.update({name: live(field) for name, field in (extra or {}).items()})
        return snap
