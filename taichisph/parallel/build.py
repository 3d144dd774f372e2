"""A rank's share of the initial particles, built without holding every particle at once.

A multi-process run makes each rank's particles in two passes over the geometry entries
(geometry.particle_parts), one entry at a time. The census keeps what the slabs and the bodies
need of all of them: each particle's coordinate along the slab axis and whether it is fluid (the
faces are balanced on them), the extent (the cell grid), each body's centroid and a floating
body's positions (its mass properties), and with mDBC every wall particle's mirror offset (the
widest sets the halo; walls are a surface, a small share in 3D). The share then keeps, of each
entry, the particles in this rank's slab, with the ids one process gives them (the entry's first
id plus the particle's place in it), so 1 rank and R ranks hold the same particles with the same
ids and mirror offsets, bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bodies import FLOATING_ROLE
from ..geometry import FLUID, joined_particles, particle_parts, smoothing_length
from ..walls import mirror_offsets


@dataclass
class BuildSummary:
    """What a run needs to know of all its initial particles besides its own: their counts and
    extent, each solid body's centroid ({geometry index: (dim,)}) and each floating body's
    particles' positions ({geometry index: (N, dim)})."""
    n: int
    n_fluid: int
    lo: np.ndarray
    hi: np.ndarray
    centroids: dict
    floating: dict
    sizes: list  # the particles of each entry, in particle_parts' order

    @classmethod
    def of(cls, case, particles):
        """The summary of a set of all the particles (one process)."""
        bodies = [k for k, b in enumerate(case.geometry) if b.role != "fluid"]
        fluids = [k for k, b in enumerate(case.geometry) if b.role == "fluid"]
        return cls(particles.n, particles.n_fluid, particles.pos.min(axis=0), particles.pos.max(axis=0),
                   {k: _centroid(case, particles.pos[particles.body == k]) for k in bodies},
                   {k: particles.pos[particles.body == k] for k in bodies
                    if case.geometry[k].role == FLOATING_ROLE},
                   [int(np.count_nonzero(particles.body == k)) for k in fluids + bodies])


def _centroid(case, pos):
    return pos.mean(axis=0) if len(pos) else np.zeros(case.dim)


def census(case, axis):
    """(BuildSummary, every particle's coordinate along `axis`, which are fluid, every wall
    particle's mirror offset under mDBC or None), one geometry entry at a time."""
    coords, fluid, walls = [], [], []
    lo, hi = np.full(case.dim, np.inf), np.full(case.dim, -np.inf)
    centroids, floating, sizes = {}, {}, []
    for pts, rho, kind, index, _ in particle_parts(case):
        sizes.append(len(pts))
        coords.append(pts[:, axis].copy())
        fluid.append(np.full(len(pts), kind == FLUID))
        if len(pts):
            lo, hi = np.minimum(lo, pts.min(axis=0)), np.maximum(hi, pts.max(axis=0))
        if kind != FLUID:
            centroids[index] = _centroid(case, pts)
            if case.geometry[index].role == FLOATING_ROLE:
                floating[index] = pts
            if case.physics.boundary == "mdbc":
                walls.append([pts, rho, kind, index, None])
    coords, fluid = np.concatenate(coords), np.concatenate(fluid)
    n_fluid = int(fluid.sum())
    offsets = None
    if case.physics.boundary == "mdbc":
        offsets = mirror_offsets(case, joined_particles(case, walls), 2 * smoothing_length(case))
    return BuildSummary(len(coords), n_fluid, lo, hi, centroids, floating, sizes), coords, fluid, offsets


def share(case, summary, wall_offsets, mine, axis):
    """(Particles, ids) of this rank: of each entry, the particles for whose coordinates along
    `axis` `mine` holds, with their mirror offsets from the census under mDBC."""
    parts, ids, walls = [], [], []
    first, first_wall = 0, 0
    for (pts, rho, kind, index, velocity), size in zip(particle_parts(case), summary.sizes):
        keep = mine(pts[:, axis])
        parts.append([pts[keep], rho[keep], kind, index, velocity])
        ids.append(first + np.flatnonzero(keep))
        if kind != FLUID and wall_offsets is not None:
            walls.append(wall_offsets[first_wall:first_wall + size][keep])
            first_wall += size
        first += size
    particles = joined_particles(case, parts)
    if wall_offsets is not None:
        fluid = int(np.count_nonzero(particles.kind == FLUID))
        particles.wall = np.concatenate([np.zeros((fluid, case.dim))] + walls)
    return particles, np.concatenate(ids)
