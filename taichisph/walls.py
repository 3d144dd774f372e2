"""Where each wall particle reads the fluid under modified dynamic boundaries (pure numpy).

Modified dynamic boundaries (English, Domínguez, Vacondio, Crespo, Stansby, Lind, Chiapolino &
Gómez-Gesteira 2022, "Modified dynamic boundary conditions (mDBC) for general-purpose smoothed
particle hydrodynamics (SPH): application to tank sloshing, dam break and fish pass problems",
Computational Particle Mechanics 9) give a wall particle the density that the fluid has at its
ghost node, the particle's mirror image across the wall face, extrapolated back to the particle
(sph/mdbc.py); here it is the mirror node ("ghost" names a copy of another rank's particle).
The wall face lies dp/2 beyond the outermost layer of particles, where a shape's faces are
(shapes.py): a box's faces, a tank's interior box; a terrain's or a mesh's face is its surface
itself, which the lattice cuts anywhere (its outer particles stand between 0 and dp behind it, the
water's first row as far in front). A floating body's offsets turn with it (floating.py), as a
rotating moving body's do (motion.py).

A shape offers the mirrors across each of its faces (`wall_mirrors`), nearest first; a particle
takes the nearest face that is free: one whose mirror image does not fall inside a solid (a paddle
resting on the floor meets no water through its bottom face, nor the floor under it through its
top). A mirror lies inside a solid when a boundary particle of another body sits within
SOLID_RADIUS dp of it: a free face's mirror is at least dp from every other body's particle, since
those stand dp/2 or more behind its face and the mirror dp/2 or more in front of it, while a point
inside a solid's lattice is at most sqrt(dim)/2 dp (below 0.9 dp in 3D) from its nearest particle.
A body's own particles are left out of the test: a mirror across one of its faces lies outside it,
and its outer particles may stand closer than dp/2 to that face (a solid box's rows span it evenly,
a little less than dp apart; a terrain's or a mesh's surface cuts the lattice anywhere). Faces are
chosen once, at the start: a body that later moves against another keeps its faces. Along a
periodic axis the solids repeat (`periodic_images`), so a body that spans the domain there has no
faces at its ends.
Particles with no free face within the kernel support get no mirror node (offset 0): they keep
dynamic boundaries.
"""
from __future__ import annotations

import copy

import numpy as np

BLOCK = 65536  # wall particles whose mirrors are worked out at once (the arrays per particle are many)
SOLID_RADIUS = 0.9  # in dp: a mirror image closer than this to a boundary particle is inside a solid
# in dp: faces nearer to a particle than this to one another are equally near (a mesh file's float32
# vertices place a face some 1e-7 of its coordinates off; a lattice's faces differ by dp/2 or none)
TIE = 1e-4
IMAGE = -2  # the label of a body's periodic copies, which no body's own test leaves out


def mirror_offsets(case, particles, reach):
    """(N, dim) mirror node - particle position for every particle of `particles` (0 where it has
    none); `reach`: the kernel support 2h, beyond which a face's fluid cannot reach the particle."""
    from .bodies import FLOATING_ROLE
    from .geometry import FLUID

    dp = case.dp
    offsets = np.zeros_like(particles.pos, dtype=np.float64)
    walls = particles.kind != FLUID
    solids = _PointSet(*periodic_images(case, particles.pos[walls], particles.body[walls]), dp)
    for index, body in enumerate(case.geometry):
        if body.role not in ("boundary", FLOATING_ROLE):
            continue
        mine = np.flatnonzero(particles.body == index)
        for start in range(0, len(mine), BLOCK):  # each particle's offset is its own: a block at a time
            block = mine[start:start + BLOCK]
            mirrors = body.shape.wall_mirrors(particles.pos[block], reach)
            offsets[block] = _nearest_free(particles.pos[block], mirrors, solids.without(index), SOLID_RADIUS * dp,
                                           reach, TIE * dp)
    return offsets


def periodic_images(case, points, labels):
    """`points` and their copies one domain length away along each periodic axis, with their
    `labels` (the copies' IMAGE): across a periodic end a body goes on, as another body would (a
    plate spanning a periodic channel has no face at its ends)."""
    for axis in (a for a in range(case.dim) if "xyz"[a] in case.domain.periodic):
        shift = np.zeros(case.dim)
        shift[axis] = case.domain.max[axis] - case.domain.min[axis]
        points = np.concatenate([points, points - shift, points + shift])
        labels = np.concatenate([labels, np.full(2 * len(labels), IMAGE)])
    return points, labels


def _nearest_free(pos, mirrors, solids, radius, reach, tie):
    """Each particle's offset to its mirror across the nearest free face (0 if none is within
    `reach`). Where free faces are equally near (a particle on a convex corner's diagonal) the
    offsets add up, the mirror through the corner, which keeps a symmetric body's nodes symmetric;
    if that image is not free, or they cancel (opposite faces), the first of them in the shape's
    order stands."""
    face_distance = 0.5 * np.linalg.norm(mirrors, axis=2)
    free = (face_distance > 0) & (face_distance < reach)
    for k in range(mirrors.shape[1]):
        if free[:, k].any():
            free[free[:, k], k] = ~solids.any_within(pos[free[:, k]] + mirrors[free[:, k], k], radius)
    distance = np.where(free, face_distance, np.inf)
    tied = free & (distance <= distance.min(axis=1, initial=np.inf)[:, None] + tie)
    offsets = (mirrors * tied[:, :, None]).sum(axis=1)
    corner = tied.sum(axis=1) > 1
    if corner.any():
        way = 0.5 * np.linalg.norm(offsets[corner], axis=1)
        usable = (way > 0) & (way < reach)  # 0: opposite faces (the middle row of a thin plate)
        usable[usable] = ~solids.any_within(pos[corner][usable] + offsets[corner][usable], radius)
        first = np.argmax(tied[corner], axis=1)
        single = mirrors[np.flatnonzero(corner), first]
        offsets[corner] = np.where(usable[:, None], offsets[corner], single)
    return offsets


class _PointSet:
    """Points hashed on cells of side `size`, for "is any of them within r <= size of q" queries;
    each point has a label (its body), and `without(label)` asks the same of the others only."""

    def __init__(self, points, labels, size):
        self.points, self.size = np.asarray(points, dtype=np.float64), size
        self.labels, self.skipped = np.asarray(labels), -1
        self.dim = self.points.shape[1]
        cells = np.floor(self.points / size).astype(np.int64)
        self.lo = cells.min(axis=0) - 2 if len(cells) else np.zeros(self.dim, np.int64)
        self.shape = (cells.max(axis=0) + 2 - self.lo + 1) if len(cells) else np.ones(self.dim, np.int64)
        keys = self._keys(cells)
        self.order = np.argsort(keys, kind="stable")
        self.keys = keys[self.order]

    def without(self, label):
        """The same set with the points labelled `label` left out of the queries."""
        other = copy.copy(self)
        other.skipped = label
        return other

    def _keys(self, cells):
        c = np.clip(cells - self.lo, 0, self.shape - 1)
        return np.ravel_multi_index(tuple(c.T), tuple(self.shape))

    def any_within(self, queries, radius):
        queries = np.asarray(queries, dtype=np.float64)
        found = np.zeros(len(queries), bool)
        if not len(self.keys):
            return found
        base = np.floor(queries / self.size).astype(np.int64)
        inside = np.all((base >= self.lo + 1) & (base <= self.lo + self.shape - 2), axis=1)
        for step in np.ndindex(*(3,) * self.dim):
            keys = self._keys(base + np.asarray(step) - 1)
            left = np.searchsorted(self.keys, keys, side="left")
            right = np.searchsorted(self.keys, keys, side="right")
            for k in range(int((right - left).max(initial=0))):
                has = inside & (left + k < right)
                j = self.order[np.minimum(left + k, len(self.order) - 1)]
                d2 = ((self.points[j] - queries) ** 2).sum(axis=1)
                found |= has & (d2 < radius * radius) & (self.labels[j] != self.skipped)
        return found
