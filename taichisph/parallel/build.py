"""A rank's share of the initial particles, built without holding every particle at once.

A multi-process run makes each rank's particles in two passes over the pieces of the build
(geometry.particle_parts: each solid whole, a fluid block a few lattice planes at a time). The
census keeps what the boxes and the bodies need of all of them: each particle's coordinates
along the cut axes and whether it is fluid (the faces are balanced on them), the extent (the cell grid), each body's
centroid and a floating body's positions (its mass properties), and with mDBC every wall
particle's mirror offset (the widest sets the halo; walls are a surface, a small share in 3D).
The share then makes the particles of this rank's box only (a fluid block's lattice cut to the
box along each cut axis before its points are made; a solid made whole and cut), with the ids
one process gives them: a particle's id is its place in the build's order, which is the
census's, so 1 rank and R ranks hold the same particles with the same ids and mirror offsets,
bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.roles import FLOATING_ROLE
from ..geometry.particles import FLUID, joined_particles, particle_parts, smoothing_length
from ..geometry.walls import mirror_offsets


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

    @classmethod
    def of(cls, case, particles):
        """The summary of a set of all the particles (one process)."""
        bodies = [k for k, b in enumerate(case.geometry) if b.role != "fluid"]
        return cls(particles.n, particles.n_fluid, particles.pos.min(axis=0), particles.pos.max(axis=0),
                   {k: _centroid(case, particles.pos[particles.body == k]) for k in bodies},
                   {k: particles.pos[particles.body == k] for k in bodies
                    if case.geometry[k].role == FLOATING_ROLE})


def _centroid(case, pos):
    return pos.mean(axis=0) if len(pos) else np.zeros(case.dim)


class Census:
    """The first pass: the summary, every particle's coordinates along `axes` (`coords`, N x
    len(axes): the grid's cut axes) and whether it is fluid (`fluid`), and under mDBC every wall
    particle's mirror offset (`wall_offsets`, else None)."""

    def __init__(self, case, axes):
        self.case, self.axes = case, list(axes)
        points, fluid, walls = [], [], []
        lo, hi = np.full(case.dim, np.inf), np.full(case.dim, -np.inf)
        centroids, floating = {}, {}
        mirrors = case.physics.mirror_nodes
        for pts, rho, kind, index, _ in particle_parts(case):
            points.append(pts[:, self.axes])
            fluid.append(np.full(len(pts), kind == FLUID))
            if len(pts):
                lo, hi = np.minimum(lo, pts.min(axis=0)), np.maximum(hi, pts.max(axis=0))
            if kind != FLUID:
                centroids[index] = _centroid(case, pts)
                if case.geometry[index].role == FLOATING_ROLE:
                    floating[index] = pts
                if mirrors:
                    walls.append([pts, rho, kind, index, None])
        self.coords = np.concatenate(points).reshape(-1, len(self.axes))
        self.fluid = np.concatenate(fluid)
        self.wall_offsets = (mirror_offsets(case, joined_particles(case, walls), 2 * smoothing_length(case))
                             if mirrors else None)
        self.summary = BuildSummary(len(self.coords), int(self.fluid.sum()), lo, hi, centroids, floating)

    def share(self, plan, rank):
        """(Particles, ids) of one rank: the particles in its box of `plan` (plan.py, cut along
        the census's axes), with their mirror offsets under mDBC. The ids are their places in the
        census; the census's coordinates and flags are let go before the particles are made (the
        faces are placed by then)."""
        case, offsets = self.case, self.wall_offsets
        window = tuple((a, lambda coords, a=a: plan.owns_along(a, coords, rank)) for a in plan.cut_axes)
        keep = np.ones(len(self.coords), dtype=bool)
        for (axis, mine), column in zip(window, self.coords.T):
            keep &= mine(column)
        walls_kept = keep[~self.fluid]  # the census's walls, in its order (inlets' buffers come after them)
        self.coords = self.fluid = None
        parts = [list(part) for part in particle_parts(case, window=window)]
        particles = joined_particles(case, parts)
        if offsets is not None:
            particles.wall = np.zeros((particles.n, case.dim))
            particles.wall[particles.kind != FLUID] = offsets[walls_kept]
        return particles, np.flatnonzero(keep)
