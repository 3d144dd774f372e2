"""The case key of a shape from a mesh file: `{mesh: {file, transform}}` in a fluid, boundary or
floating entry. The file is read, transformed and checked here, before any work starts, and every
failure names the key and the file."""
from __future__ import annotations

import os
import warnings
from types import SimpleNamespace

from .mesh import check_mesh_file, open_edges, transform
from .schema import CaseError, Number, Section, Spec, Text, _join


class Triple(Spec):
    """Three finite numbers (a mesh lives in 3D whatever else the case says)."""

    def describe(self):
        return "a list of 3 numbers"

    def check(self, value, path, ctx):
        if (not isinstance(value, (list, tuple)) or len(value) != 3
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)):
            raise CaseError(path, value, "a list of 3 numbers")
        return [float(v) for v in value]


TRANSFORM = Section({
    "scale": Number(1.0, low=0, low_open=True, doc="a factor about the origin (millimetres to metres: 0.001)"),
    "rotate": Triple([0.0, 0.0, 0.0], doc="degrees about x, then y, then z (about the origin, after scaling)"),
    "translate": Triple([0.0, 0.0, 0.0], doc="a shift [m], last"),
}, default={}, doc="placing the mesh: scale, then rotate, then translate; metres after it")


class MeshEntry(Spec):
    """`{file: ..., transform: {...}}`: a surface of triangles (or quads), read and placed."""

    FIELDS = {"file": Text(doc="STL, OBJ, PLY, VTK, VTU or another format meshio reads; relative to "
                               "the case file"),
              "transform": TRANSFORM}

    def describe(self):
        return "`{file: ..., transform: {scale, rotate, translate}}`, a closed surface (3D)"

    def check(self, value, path, ctx):
        section = Section(self.FIELDS).check(value, path, ctx)
        if ctx["dim"] != 3:
            raise CaseError(path, value, "a 3D case (a mesh is a surface in 3D)")
        file = section.file if os.path.isabs(section.file) else os.path.join(ctx["case_dir"], section.file)
        vertices, triangles = check_mesh_file(file, _join(path, "file"))
        t = section.transform
        vertices = transform(vertices, t.scale, t.rotate, t.translate)
        return SimpleNamespace(file=section.file, vertices=vertices, triangles=triangles,
                               open_edges=open_edges(triangles))


def check_closed(body, path):
    """A fluid or floating mesh must be closed (its inside is what it fills); a boundary mesh with
    holes is sampled all the same (the winding number tolerates small ones), with a warning."""
    holes = body.shape.open_edges
    if not holes:
        return
    key = _join(path, f"{body.role}.mesh.file")
    if body.role == "boundary":
        warnings.warn(f"{key}: {body.shape.file} is not closed ({holes} edges belong to one triangle only); "
                      "its inside is taken by winding numbers, which small holes do not change", stacklevel=2)
        return
    raise CaseError(key, body.shape.file, f"a closed surface for a {body.role} body ({holes} of its edges "
                                          "belong to one triangle only)")
