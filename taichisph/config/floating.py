"""The case keys of floating bodies: `geometry[].floating` and the body's mass, inertia and
constraints beside it (`density` or `mass`, `centre`, `inertia`, `constraints`).

A floating body is a rigid block of boundary particles that the water and gravity move
(bodies/floating.py). Its mass is `mass`, or `density` times the volume its particles stand for (a filled
box's own, dp^dim each otherwise); its centre of mass and inertia come from its particles unless
given. Every check names the key, the value and what was expected.
"""
from __future__ import annotations

import numpy as np

from .mesh import MeshEntry
from .schema import Axes, Box, CaseError, Number, OneOf, Raw, Section, Vector, _join

FLOATING = OneOf(
    {"box": Box(doc="a solid block, filled as a boundary box is"),
     "mesh": MeshEntry(doc="a solid from a closed surface, filled on the case's lattice domain.min + (i + 1/2) dp")},
    extra={"velocity": Vector(default=None, doc="initial velocity of its centre of mass [m/s]; default at rest"),
           "omega": Raw(None, values="a number in 2D, a list of 3 numbers in 3D",
                        doc="initial angular velocity [rad/s] (2D: counter-clockwise from x towards y); "
                            "default 0")},
    doc="a rigid body moved by the water and gravity (the dynamic boundary condition on its particles)")

CONSTRAINTS = Section({
    "translate": Axes(default=None, doc="the axes it may move along; default all"),
    "rotate": Raw(None, values="a list of axis names (`z` in 2D; `x`, `y`, `z` in 3D)",
                  doc="the axes it may turn about; default all (2D: z)"),
}, doc="keep a floating body on chosen axes")

# the keys beside `floating:` in a geometry entry (only a floating entry may hold them)
BODY_KEYS = {
    "density": Number(None, low=0, low_open=True, doc="floating: the body's density [kg/m^3]; its mass is "
                                                      "this times the volume its particles stand for (a "
                                                      "filled box's own, dp^dim each otherwise)"),
    "mass": Number(None, low=0, low_open=True, doc="floating: the body's mass [kg] (per metre of depth in "
                                                   "2D), instead of density"),
    "centre": Vector(None, doc="floating: its centre of mass [m]; default the centroid of its particles"),
    "inertia": Raw(None, values="a number in 2D, a 3x3 symmetric positive definite matrix in 3D",
                   doc="floating: its moment of inertia about the centre of mass [kg m^2]; default from "
                       "its particles"),
    "constraints": Raw(None, values="a mapping (below)", then=CONSTRAINTS,
                       doc="floating: the axes it may move along and turn about; default free"),
}


def check_floating(entry, body, path, ctx):
    """The body keys of geometry entry `entry` onto `body` (its checked shape), for a floating
    entry; any of them on another entry is an error."""
    dim = ctx["dim"]
    given = {k: getattr(entry, k) for k in BODY_KEYS if getattr(entry, k) is not None}
    if body.role != "floating":
        if given:
            key = next(iter(given))
            raise CaseError(_join(path, key), given[key],
                            f"no '{key}' on a {body.role} entry (floating bodies take it)")
        return
    if (entry.density is None) == (entry.mass is None):
        raise CaseError(_join(path, "density"), entry.density,
                        "exactly one of 'density' or 'mass' for a floating body")
    body.density, body.mass = entry.density, entry.mass
    body.centre = entry.centre
    body.inertia = _inertia(entry.inertia, _join(path, "inertia"), dim)
    body.omega = _omega(body.omega, _join(path, "floating.omega"), dim)
    constraints = (CONSTRAINTS.check(entry.constraints, _join(path, "constraints"), ctx)
                   if entry.constraints is not None else None)
    translate = constraints.translate if constraints and constraints.translate is not None else list("xyz"[:dim])
    body.translate = [1.0 if a in translate else 0.0 for a in "xyz"[:dim]]
    rotations = "z" if dim == 2 else "xyz"
    rotate = constraints.rotate if constraints and constraints.rotate is not None else list(rotations)
    rotate = [rotate] if isinstance(rotate, str) else rotate
    if not isinstance(rotate, list) or any(a not in rotations for a in rotate):
        raise CaseError(_join(path, "constraints.rotate"), rotate,
                        "a list of axis names from " + ", ".join(rotations) + f" (a {dim}D body turns about them)")
    body.rotate = [1.0 if a in rotate else 0.0 for a in rotations]


def _omega(value, path, dim):
    if value is None:
        return 0.0 if dim == 2 else [0.0, 0.0, 0.0]
    if dim == 2:
        return Number().check(value, path, {"dim": dim})
    return Vector().check(value, path, {"dim": 3})


def _inertia(value, path, dim):
    """None (from the particles), a positive number in 2D, or a symmetric positive definite 3x3."""
    if value is None:
        return None
    if dim == 2:
        return Number(low=0, low_open=True).check(value, path, {"dim": dim})
    matrix = np.asarray(value, dtype=object)
    ok = matrix.shape == (3, 3) and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                        for v in matrix.ravel())
    if ok:
        matrix = matrix.astype(float)
        ok = bool(np.all(np.isfinite(matrix)))
    if not ok:
        raise CaseError(path, value, "a 3x3 matrix of finite numbers (a list of 3 rows)")
    if not np.allclose(matrix, matrix.T, rtol=1e-9, atol=1e-12 * np.abs(matrix).max()):
        raise CaseError(path, value, "a symmetric matrix")
    if np.linalg.eigvalsh(matrix).min() <= 0:
        raise CaseError(path, value, "a positive definite matrix (every eigenvalue above 0)")
    return matrix.tolist()
