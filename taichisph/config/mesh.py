"""The case keys of shapes from files: `{mesh: {file, transform}}` in a fluid, boundary or
floating entry, and `{terrain: {file, origin, spacing}}` in a boundary entry. The file is read,
placed and checked here, before any work starts, and every failure names the key and the file."""
from __future__ import annotations

import os
import warnings

import numpy as np
from types import SimpleNamespace

from ..geometry.mesh import MeshFileError, open_edges, read_triangles, signed_volume, transform
from .schema import CaseError, Number, Raw, Section, Spec, Text, Vector, _join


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


def check_mesh_file(path, key):
    """read_triangles, with a failure as a CaseError that names the case key."""
    try:
        return read_triangles(path)
    except MeshFileError as err:
        raise CaseError(key, err.value, err.expected) from None


class MeshEntry(Section):
    """`{file: ..., transform: {...}}`: a surface of triangles (or quads), read and placed."""

    def __init__(self, doc=""):
        super().__init__({"file": Text(doc="STL, OBJ, PLY, VTK, VTU or another format meshio reads; "
                                           "relative to the case file"),
                          "transform": TRANSFORM}, doc=doc)

    def describe(self):
        return "`{file: ..., transform: {scale, rotate, translate}}`, a closed surface (3D)"

    def check(self, value, path, ctx):
        section = super().check(value, path, ctx)
        if ctx["dim"] != 3:
            raise CaseError(path, value, "a 3D case (a mesh is a surface in 3D)")
        file = section.file if os.path.isabs(section.file) else os.path.join(ctx["case_dir"], section.file)
        vertices, triangles = check_mesh_file(file, _join(path, "file"))
        t = section.transform
        vertices = transform(vertices, t.scale, t.rotate, t.translate)
        holes = open_edges(triangles)
        if not holes and signed_volume(vertices, triangles) < 0:
            triangles = triangles[:, ::-1]       # faces turned inwards (some CAD exports): outwards
        return SimpleNamespace(file=section.file, vertices=vertices, triangles=triangles, open_edges=holes)


def check_closed(body, path):
    """A fluid or floating mesh must be closed (its inside is what it fills). A boundary mesh may be
    open: a sheet, whose layers lie behind it; a `solid` one with holes is filled all the same (the
    winding number tolerates small ones), with a warning."""
    holes = body.shape.open_edges
    if not holes:
        return
    key = _join(path, f"{body.role}.mesh.file")
    if body.role == "boundary":
        if body.solid:
            warnings.warn(f"{key}: {body.shape.file} is not closed ({holes} edges belong to one triangle only); "
                          "its inside is taken by winding numbers, which small holes do not change", stacklevel=2)
        return
    raise CaseError(key, body.shape.file, f"a closed surface for a {body.role} body ({holes} of its edges "
                                          "belong to one triangle only)")


class TerrainEntry(Section):
    """`{file: ..., origin: [...], spacing: [...]}`: ground heights on a grid."""

    def __init__(self, doc=""):
        super().__init__({
            "file": Text(doc="a CSV of x, z (2D) or x, y, z (3D) rows covering a grid (any order, a header "
                             "line allowed), or an .npy array of heights (2D: [x]; 3D: [y, x], rows along y) "
                             "with `origin` and `spacing`; relative to the case file"),
            "origin": Raw(None, values="a list of dim - 1 numbers", doc=".npy: the first node's x (and y) [m]"),
            "spacing": Raw(None, values="a list of dim - 1 numbers > 0", doc=".npy: the nodes' spacing [m]")},
            doc=doc)

    def describe(self):
        return "`{file: ..., origin: [...], spacing: [...]}`, heights on a grid"

    def check(self, value, path, ctx):
        section = super().check(value, path, ctx)
        key, horizontal = _join(path, "file"), ctx["dim"] - 1
        file = section.file if os.path.isabs(section.file) else os.path.join(ctx["case_dir"], section.file)
        if not os.path.isfile(file):
            raise CaseError(key, section.file, "an existing terrain file (.csv or .npy)")
        if file.endswith(".npy"):
            axes, heights = _npy_grid(file, section, path, ctx)
        else:
            if section.origin is not None or section.spacing is not None:
                raise CaseError(_join(path, "origin" if section.origin is not None else "spacing"),
                                section.origin if section.origin is not None else section.spacing,
                                "no origin or spacing for a CSV terrain (its rows give x, y)")
            axes, heights = _csv_grid(file, key, section.file, horizontal)
        if not np.all(np.isfinite(heights)):
            raise CaseError(key, section.file, "finite heights at every grid node")
        return SimpleNamespace(file=section.file, axes=axes, heights=heights)


def _csv_grid(file, key, name, horizontal):
    rows = []
    with open(file) as f:
        for number, line in enumerate(f):
            cells = [c.strip() for c in line.replace(";", ",").split(",") if c.strip()]
            if not cells:
                continue
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                if rows or number > 0:
                    raise CaseError(key, name, f"numbers on every row after a header (line {number + 1}: "
                                               f"{line.strip()[:40]!r})") from None
    data = np.array(rows) if rows and len({len(r) for r in rows}) == 1 else None
    if data is None or data.ndim != 2 or data.shape[1] != horizontal + 1:
        raise CaseError(key, name, f"rows of {horizontal + 1} numbers ({'x, y, z' if horizontal == 2 else 'x, z'})")
    axes = [np.unique(data[:, a]) for a in range(horizontal)]
    if any(len(a) < 2 for a in axes):
        raise CaseError(key, name, "a grid at least 2 nodes wide along each horizontal axis")
    index = tuple(np.searchsorted(a, data[:, k]) for k, a in enumerate(axes))
    heights = np.full([len(a) for a in axes], np.nan)
    heights[index] = data[:, -1]
    seen = np.zeros(heights.shape, int)
    np.add.at(seen, index, 1)
    if np.any(seen != 1):
        raise CaseError(key, name, f"one row per node of a grid ({np.count_nonzero(seen == 0)} of its "
                                   f"{seen.size} nodes missing, {np.count_nonzero(seen > 1)} given twice)")
    return axes, heights


def _npy_grid(file, section, path, ctx):
    horizontal = ctx["dim"] - 1
    try:
        heights = np.load(file, allow_pickle=False)
    except Exception as err:   # a truncated or foreign file: numpy says why
        raise CaseError(_join(path, "file"), section.file, f"an .npy array numpy can read ({err})") from None
    if heights.ndim != horizontal or min(heights.shape) < 2 or not np.issubdtype(heights.dtype, np.number):
        raise CaseError(_join(path, "file"), section.file,
                        f"an array of heights with {horizontal} axes, each at least 2 long (it has shape {heights.shape})")
    vector = {"dim": horizontal + 1}
    origin = Vector(offset=1).check(section.origin, _join(path, "origin"), vector) if section.origin is not None else None
    spacing = Vector(offset=1).check(section.spacing, _join(path, "spacing"), vector) if section.spacing is not None else None
    if origin is None or spacing is None:
        missing = "origin" if origin is None else "spacing"
        raise CaseError(_join(path, missing), None, f"a list of {horizontal} numbers for an .npy terrain")
    if min(spacing) <= 0:
        raise CaseError(_join(path, "spacing"), section.spacing, "spacings > 0")
    heights = heights.astype(np.float64)
    if horizontal == 2:
        heights = heights.T                      # rows along y in the file; [x, y] here
    axes = [origin[a] + spacing[a] * np.arange(heights.shape[a]) for a in range(horizontal)]
    return axes, heights
