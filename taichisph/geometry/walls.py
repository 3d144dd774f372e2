"""Where each wall particle reads the fluid under modified dynamic boundaries (pure numpy).

Modified dynamic boundaries (English, Domínguez, Vacondio, Crespo, Stansby, Lind, Chiapolino &
Gómez-Gesteira 2022, "Modified dynamic boundary conditions (mDBC) for general-purpose smoothed
particle hydrodynamics (SPH): application to tank sloshing, dam break and fish pass problems",
Computational Particle Mechanics 9) give a wall particle the density that the fluid has at its
ghost node, the particle's mirror image across the wall face, extrapolated back to the particle
(sph/boundary/mdbc.py); here it is the mirror node ("ghost" names a copy of another rank's particle).
The wall face lies dp/2 beyond the outermost layer of particles, where a shape's faces are
(geometry/shapes.py): a box's faces, a tank's interior box; a terrain's or a mesh's face is its surface
itself, which the lattice cuts anywhere (its outer particles stand between 0 and dp behind it, the
water's first row as far in front). A floating body's offsets turn with it (bodies/floating.py), as a
rotating moving body's do (bodies/motion.py).

A shape offers the mirrors across each of its faces (`wall_mirrors`), nearest first; a particle
takes the nearest face that is free: one whose mirror image does not fall inside another body's
solid (`holds`, geometry/shapes.py, its faces included: a paddle resting on the floor meets no water
through its bottom face, nor the floor under it through its top). The test is the shapes' own, not
the distance to the other body's particles: the floor's row just in front of a box on it stands
anywhere between 0 and dp from the box's face, as near to its particles as a point inside it may
be, and its mirror is in the water that strikes the box. A body's own shape is left out of the
test (a mirror across one of its faces lies outside it). Faces are chosen once, at the start: a
body that later moves against another keeps its faces. Along a periodic axis the solids repeat
(`Solids`), so a body that spans the domain there has no faces at its ends.
A particle whose faces within the kernel support are all blocked (the floor's rows under a box,
the nearest of them within dp of the water at the box's foot) takes its nearest face's mirror all
the same: the node lies in the other solid and reads the water round that solid's edge where any
is within reach, and gives rho0 elsewhere. Under dynamic boundaries such a row's density would
only climb as the water comes at it, and its pressure would push the water off the other solid's
foot (docs/spheric2.md, "The floor at the box's foot"). Particles with no face within the support
get no mirror node (offset 0) and keep dynamic boundaries: no water comes within their reach.
"""
from __future__ import annotations

import numpy as np

BLOCK = 65536  # wall particles whose mirrors are worked out at once (the arrays per particle are many)
# in dp: faces nearer to a particle than this to one another are equally near (a mesh file's float32
# vertices place a face some 1e-7 of its coordinates off; a lattice's faces differ by dp/2 or none)
TIE = 1e-4


def mirror_offsets(case, particles, reach):
    """(N, dim) mirror node - particle position for every particle of `particles` (0 where it has
    none); `reach`: the kernel support 2h, beyond which a face's fluid cannot reach the particle."""
    from .roles import FLOATING_ROLE

    dp = case.dp
    offsets = np.zeros_like(particles.pos, dtype=np.float64)
    solids = Solids(case, [index for index, body in enumerate(case.geometry)
                           if body.role in ("boundary", FLOATING_ROLE)])
    for index in solids.bodies:
        mine = np.flatnonzero(particles.body == index)
        for start in range(0, len(mine), BLOCK):  # each particle's offset is its own: a block at a time
            block = mine[start:start + BLOCK]
            mirrors = case.geometry[index].shape.wall_mirrors(particles.pos[block], reach)
            offsets[block] = _nearest_free(particles.pos[block], mirrors, solids.besides(index), reach, TIE * dp)
    return offsets


def _nearest_free(pos, mirrors, inside, reach, tie):
    """Each particle's offset to its mirror across the nearest free face within `reach`, or, where
    every face within reach is blocked, across the nearest of those (0 if none is within reach).
    Where the chosen faces are equally near (a particle on a convex corner's diagonal) the offsets
    add up, the mirror through the corner, which keeps a symmetric body's nodes symmetric; if that
    image is not free, or they cancel (opposite faces), the first of them in the shape's order
    stands."""
    face_distance = 0.5 * np.linalg.norm(mirrors, axis=2)
    near = (face_distance > 0) & (face_distance < reach)
    free = near.copy()
    for k in range(mirrors.shape[1]):
        if free[:, k].any():
            free[free[:, k], k] = ~inside(pos[free[:, k]] + mirrors[free[:, k], k])
    blocked = ~free.any(axis=1)
    free[blocked] = near[blocked]
    distance = np.where(free, face_distance, np.inf)
    tied = free & (distance <= distance.min(axis=1, initial=np.inf)[:, None] + tie)
    offsets = (mirrors * tied[:, :, None]).sum(axis=1)
    corner = tied.sum(axis=1) > 1
    if corner.any():
        way = 0.5 * np.linalg.norm(offsets[corner], axis=1)
        usable = (way > 0) & (way < reach)  # 0: opposite faces (the middle row of a thin plate)
        usable[usable] = ~inside(pos[corner][usable] + offsets[corner][usable])
        first = np.argmax(tied[corner], axis=1)
        single = mirrors[np.flatnonzero(corner), first]
        offsets[corner] = np.where(usable[:, None], offsets[corner], single)
    return offsets


class Solids:
    """The solids of the case's `bodies` (geometry indices) as their shapes made them at the start,
    repeated along each periodic axis one domain length either way."""

    def __init__(self, case, bodies):
        self.case, self.bodies = case, list(bodies)
        shifts = [np.zeros(case.dim)]
        for axis in (a for a in range(case.dim) if "xyz"[a] in case.domain.periodic):
            step = np.zeros(case.dim)
            step[axis] = case.domain.max[axis] - case.domain.min[axis]
            shifts = [s + k * step for s in shifts for k in (0, -1, 1)]
        self.shifts = shifts  # the first is no shift

    def besides(self, index):
        """Whether each of the points lies inside a solid other than body `index`'s own, or inside
        one of its periodic copies (a plate spanning a periodic channel goes on across its ends)."""
        def inside(points):
            held = np.zeros(len(points), bool)
            for body in self.bodies:
                shape = self.case.geometry[body].shape
                for shift in self.shifts[1:] if body == index else self.shifts:
                    held |= shape.holds(points + shift, self.case.dp)
            return held
        return inside
