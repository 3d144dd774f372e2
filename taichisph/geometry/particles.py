"""Geometry entries of a case -> initial particles as numpy arrays (no Taichi).

Each entry's shape (geometry/shapes.py) says which lattice points it holds: a fluid box its inside, a
boundary box (an obstacle) or a floating box the same, filled, so its faces lie on the box faces; a
tank the layers outside its interior box, so a fluid box that touches a tank wall sits dp from the
first wall layer, as the particles inside the fluid do. Fluid points that a solid or an inlet's
buffer covers are removed (a fluid box may contain an obstacle or a floating body).

The fluid starts at hydrostatic density (DualSPHysics does the same): depth is measured from the top
of each fluid box, P = rho0 g depth (g the downward component of gravity), and rho follows from inverting the Tait equation of state.
A boundary particle under or beside a fluid box (within the kernel support 2h of it horizontally)
starts at the hydrostatic density of that water column's depth, so the walls carry the column from
the first step instead of letting it sink into them; elsewhere it starts at rho0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .buffers import in_inlet, inlet_parts, zone_body
from .shapes import ball_offsets, fill_pieces, windowed
from .walls import mirror_offsets

FLUID, BOUNDARY = 0, 1


@dataclass
class Particles:
    pos: np.ndarray     # (N, dim)
    vel: np.ndarray     # (N, dim)
    rho: np.ndarray     # (N,)
    mass: np.ndarray    # (N,)
    kind: np.ndarray    # (N,) 0 fluid, 1 boundary
    body: np.ndarray    # (N,) index of the geometry entry that made the particle
    wall: np.ndarray | None = None  # (N, dim) mirror node - position (geometry/walls.py), with mDBC only

    @property
    def n(self):
        return len(self.rho)

    @property
    def n_fluid(self):
        return int(np.count_nonzero(self.kind == FLUID))

    def subset(self, mask):
        return Particles(self.pos[mask], self.vel[mask], self.rho[mask], self.mass[mask],
                         self.kind[mask], self.body[mask], None if self.wall is None else self.wall[mask])


def smoothing_length(case):
    """h = coefh * sqrt(dim) * dp (docs/formulation.md)."""
    return case.physics.coefh * math.sqrt(case.dim) * case.dp


def default_layers(case):
    """Boundary layers that cover the kernel support 2h."""
    return max(1, math.ceil(2 * smoothing_length(case) / case.dp - 1e-9))


def particle_parts(case, window=None):
    """The initial particles in pieces, in the order of the joined set (fluid entries first, then
    the solids, each in the case's order, then the inlets' buffers, geometry/buffers.py):
    (positions, densities, kind, geometry index (a zone's: zone_body), initial velocity or None). A solid is one piece; a fluid block may come in several (shapes.fill_pieces).
    A piece needs none of another's particles, so a caller may keep what it wants of each and let
    the rest go. With `window` ((axis, keep), ...: which coordinates along each axis to keep), only
    the particles whose coordinates it keeps along every one of those axes, in the same order (a
    fluid block's others are not made)."""
    dp, dim = case.dp, case.dim
    phys = case.physics
    g = max(0.0, -phys.gravity[dim - 1])  # the downward part: a body force along x is no weight
    b_eos = eos_stiffness(case)
    boundaries = [(i, b) for i, b in enumerate(case.geometry) if b.role != "fluid"]  # floating ones too
    fluids = [b for b in case.geometry if b.role == "fluid"]

    def hydrostatic(depth):
        return phys.rho0 * (1.0 + phys.rho0 * g * np.maximum(depth, 0.0) / b_eos) ** (1.0 / phys.gamma)

    for index, body in enumerate(case.geometry):
        if body.role != "fluid":
            continue
        for pts in fill_pieces(body.shape, dp, window):  # a large block a few planes at a time
            for _, solid in boundaries:
                pts = pts[~solid.shape.covers(pts, dp)]
            pts = pts[~in_inlet(case, pts)]
            yield pts, hydrostatic(body.shape.max[dim - 1] - pts[:, dim - 1]), FLUID, index, body.velocity
    reach = 2 * smoothing_length(case)
    for index, body in boundaries:
        pts = windowed(body.shape.boundary_points(dp), window)
        depth = np.zeros(len(pts))
        for fluid in fluids:
            lo, hi = np.asarray(fluid.shape.min[:-1]), np.asarray(fluid.shape.max[:-1])
            near = np.all((pts[:, :-1] > lo - reach) & (pts[:, :-1] < hi + reach), axis=1)
            depth = np.where(near, np.maximum(depth, fluid.shape.max[-1] - pts[:, -1]), depth)
        yield pts, hydrostatic(depth), BOUNDARY, index, None
    for pts, k, zone in inlet_parts(case):  # last: their ids follow every other particle's
        pts = windowed(pts, window)
        yield pts, hydrostatic(zone.elevation - pts[:, dim - 1]), FLUID, zone_body(case, k), None


def build_particles(case):
    """All initial particles of a case, fluid first, then boundary, in lattice order."""
    parts = [list(part) for part in particle_parts(case)]
    particles = joined_particles(case, parts)
    if case.physics.mirror_nodes:  # the wall model reads the fluid there (config/models.py)
        particles.wall = mirror_offsets(case, particles, 2 * smoothing_length(case))
    return particles


def joined_particles(case, parts):
    """The Particles of `parts` ([positions, densities, kind, index, velocity] lists) end to end,
    each part's arrays let go as they are joined."""
    sizes = [len(p[0]) for p in parts]
    n = sum(sizes)
    vel = np.zeros((n, case.dim))
    for (_, _, _, _, velocity), start, size in zip(parts, np.cumsum([0] + sizes), sizes):
        if velocity:
            vel[start:start + size] = velocity
    return Particles(
        pos=_joined(parts, 0),
        vel=vel,
        rho=_joined(parts, 1),
        mass=np.full(n, case.physics.rho0 * case.dp ** case.dim),
        kind=np.repeat(np.array([p[2] for p in parts], np.int32), sizes),
        body=np.repeat(np.array([p[3] for p in parts], np.int32), sizes),
    )


def _joined(parts, column):
    """One column of every part, end to end; each part's copy is let go on the way, so that a
    build of millions of particles holds one copy of them, not two."""
    joined = np.concatenate([p[column] for p in parts])
    for p in parts:
        p[column] = None
    return joined


def still_water_height(case):
    """H_swl: the case's `physics.hswl`, or the vertical extent of the initial fluid boxes."""
    if case.physics.hswl is not None:
        return case.physics.hswl
    v = case.dim - 1
    fluid = [b.shape for b in case.geometry if b.role == "fluid"]
    return max(s.max[v] for s in fluid) - min(s.min[v] for s in fluid)


def sound_speed(case):
    """c0 = coefsound * sqrt(|g| H_swl), or the case's `physics.speed_of_sound`."""
    phys = case.physics
    if phys.speed_of_sound is not None:
        return phys.speed_of_sound
    g = math.sqrt(sum(x * x for x in phys.gravity))
    return phys.coefsound * math.sqrt(g * still_water_height(case))


def eos_stiffness(case):
    """Tait B = c0^2 rho0 / gamma."""
    return sound_speed(case) ** 2 * case.physics.rho0 / case.physics.gamma


def outward_normals(particles, dp, reach):
    """Unit normals of the boundary particles pointing out of their body's material (fluid
    particles: 0). Each is the negated first moment of the body's own particles within `reach` dp
    (sum of the offsets to them), which points into the material near its surface; it is left 0
    where that sum is below a tenth of a dp (deep inside a solid, where the offsets cancel).
    Works on every shape alike, since it looks only at the particles a shape made."""
    dim = particles.pos.shape[1]
    normals = np.zeros_like(particles.pos)
    span = int(math.ceil(reach))
    offsets = ball_offsets(reach, dim)
    for body in np.unique(particles.body[particles.kind != FLUID]):
        mine = np.flatnonzero(particles.body == body)
        cell = np.rint((particles.pos[mine] - particles.pos[mine].min(axis=0)) / dp).astype(np.int64) + span
        size = cell.max(axis=0) + span + 1
        occupied = np.zeros(size, bool)
        occupied[tuple(cell.T)] = True
        moment = np.zeros((len(mine), dim))
        for offset in offsets:
            moment += occupied[tuple((cell + offset).T)][:, None] * offset
        length = np.linalg.norm(moment, axis=1)
        keep = length > 0.1
        normals[mine[keep]] = -moment[keep] / length[keep, None]
    return normals
