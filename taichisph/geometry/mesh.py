"""Triangle meshes from files (STL, OBJ, PLY, VTK/VTU, ... through meshio) and which points lie
inside them.

Inside is decided by the winding number of the surface around a point, counted along rays: a ray
from a point to infinity crosses the surface where it enters and leaves the solid, and the signed
count of the crossings (by the side the triangle's normal faces) is the winding number, 1 inside a
closed outward-oriented surface and 0 outside. Each point is counted along six rays (both ways
along x, y and z) and the six counts are averaged, so that a ray through a small hole in the mesh
gives one wrong count out of six and not a wrong answer: the robustness that the generalised winding
number (Jacobson, Kavan & Sorkine-Hornung 2013, "Robust inside-outside segmentation using
generalized winding numbers") gives, at the cost of a sort rather than a sum over all triangles
per point. Points that share a ray (the rows of a lattice) share its crossings, so sampling a
million triangles onto ten million lattice points is a few sorts of ten million numbers.

A ray that meets an edge or a vertex exactly is resolved by simulation of simplicity (Edelsbrunner
& Muecke 1990): the point is taken as moved by (eps, eps^2) in the ray's cross-section, and each
edge is evaluated from its lower-numbered vertex, so the two triangles beside an edge claim the
ray exactly once between them.
"""
from __future__ import annotations

import math
import os
import warnings

import numpy as np

from ..files import atomic_path


class MeshFileError(Exception):
    """A mesh file that cannot be used; `expected` says what was wanted (the caller names the key)."""

    def __init__(self, value, expected):
        super().__init__(expected)
        self.value, self.expected = value, expected


def read_triangles(path):
    """(vertices (V, 3) float64, triangles (T, 3) int64) of the surface cells in a mesh file:
    triangles as they are, quads and polygons split into fans. Vertices at the same coordinates are
    merged so that neighbouring triangles share their edges; triangles of zero area are dropped with
    a warning."""
    import meshio

    if not os.path.isfile(path):
        raise MeshFileError(path, "an existing mesh file (STL, OBJ, PLY, VTK, VTU, ...)")
    try:
        mesh = meshio.read(path)
    except Exception as err:  # meshio raises its own, numpy's and struct's errors for bad files
        raise MeshFileError(path, f"a mesh file meshio can read ({type(err).__name__}: {err})") from None
    points = np.asarray(mesh.points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise MeshFileError(path, "a mesh with 3D points")
    if points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    faces = []
    for block in mesh.cells:
        cells = np.asarray(block.data)
        if block.type in ("triangle", "quad", "polygon") and cells.ndim == 2 and cells.shape[1] >= 3:
            faces += [cells[:, [0, k, k + 1]] for k in range(1, cells.shape[1] - 1)]
    if not faces:
        raise MeshFileError(path, "a mesh with triangles (or quads); it has cells of types "
                                  + (", ".join(sorted({b.type for b in mesh.cells})) or "none"))
    triangles = np.concatenate(faces).astype(np.int64)
    vertices, merged = np.unique(points, axis=0, return_inverse=True)
    triangles = merged.reshape(-1)[triangles]
    area = np.linalg.norm(np.cross(vertices[triangles[:, 1]] - vertices[triangles[:, 0]],
                                   vertices[triangles[:, 2]] - vertices[triangles[:, 0]]), axis=1)
    scale = np.ptp(vertices, axis=0).max() if len(vertices) else 0.0
    degenerate = (area <= 1e-12 * scale * scale) | (triangles[:, 0] == triangles[:, 1]) \
        | (triangles[:, 1] == triangles[:, 2]) | (triangles[:, 0] == triangles[:, 2])
    if degenerate.all():
        raise MeshFileError(path, "a mesh with triangles of non-zero area")
    if degenerate.any():
        warnings.warn(f"{path}: {int(degenerate.sum())} triangles of zero area skipped", stacklevel=2)
    return vertices, triangles[~degenerate]


def write_stl(path, vertices, triangles, header):
    """A binary STL (80-byte header, then per triangle its normal, three vertices and a spare
    16-bit word), written whole or not at all."""
    facets = vertices[triangles]
    normals = np.cross(facets[:, 1] - facets[:, 0], facets[:, 2] - facets[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    record = np.zeros(len(triangles), dtype=[("normal", "<f4", (3,)), ("facet", "<f4", (3, 3)), ("attr", "<u2")])
    record["normal"], record["facet"] = normals, facets
    with atomic_path(os.fspath(path)) as tmp, open(tmp, "wb") as f:
        f.write(header.encode("ascii")[:80].ljust(80, b" "))
        f.write(np.uint32(len(triangles)).tobytes())
        f.write(record.tobytes())


def rotation_matrix(degrees):
    """Rotations about x, then y, then z by the given angles in degrees: R = Rz Ry Rx."""
    ax, ay, az = (math.radians(a) for a in degrees)
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    return rz @ ry @ rx


def transform(vertices, scale=1.0, rotate=(0.0, 0.0, 0.0), translate=(0.0, 0.0, 0.0)):
    """Scaled about the origin, then rotated (x, then y, then z, degrees), then translated."""
    return (scale * vertices) @ rotation_matrix(rotate).T + np.asarray(translate, dtype=np.float64)


def _directed_edges(triangles):
    return np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])


def open_edges(triangles):
    """The number of edges that an odd number of triangles share: 0 for a closed surface."""
    _, counts = np.unique(np.sort(_directed_edges(triangles), axis=1), axis=0, return_counts=True)
    return int(np.count_nonzero(counts % 2))


def signed_volume(vertices, triangles):
    """The volume a closed surface encloses, negative when its triangles face inwards."""
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def extrude(vertices, triangles, thickness):
    """A closed slab behind an open surface: the surface, a copy moved `thickness` against its
    vertex normals (area-weighted face normals, unit length), facing the other way, and walls joining
    the two along the surface's boundary edges. Its inside is what lies within about `thickness`
    behind the surface (on the side away from the normals)."""
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)                                     # area-weighted normals
    normal = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(normal, triangles[:, k], face)
    normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
    n = len(vertices)
    back = vertices - thickness * normal
    edges = _directed_edges(triangles)
    _, index, counts = np.unique(np.sort(edges, axis=1), axis=0, return_inverse=True, return_counts=True)
    rim = edges[counts[index.reshape(-1)] == 1]                        # a -> b as its triangle runs
    i, j = rim[:, 0], rim[:, 1]
    walls = np.concatenate([np.stack([i, i + n, j + n], 1), np.stack([i, j + n, j], 1)])
    return (np.concatenate([vertices, back]),
            np.concatenate([triangles, triangles[:, ::-1] + n, walls]))


def ranks_within(counts):
    """For runs of `counts` items laid end to end, each item's place within its run: the ranges
    0..counts[i]-1 concatenated."""
    counts = np.asarray(counts, dtype=np.int64)
    return np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)


def _crossings(vertices, triangles, axis, columns, cell):
    """Where rays along `axis` through `columns` ((C, 2) coordinates in the plane across the axis,
    the axes after it in cyclic order) cross the surface: (column index, coordinate along the axis,
    sign +1 where the triangle faces along the ray, -1 against it)."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    tri_uv = vertices[triangles][:, :, [u, v]]                  # (T, 3, 2)
    tri_min, tri_max = tri_uv.min(axis=1), tri_uv.max(axis=1)
    origin = columns.min(axis=0)
    lo = np.floor((tri_min - origin) / cell).astype(np.int64)
    hi = np.floor((tri_max - origin) / cell).astype(np.int64)
    col_cell = np.floor((columns - origin) / cell).astype(np.int64)
    inside = np.all((hi >= 0) & (lo <= col_cell.max(axis=0)), axis=1)
    tri_index = np.flatnonzero(inside)
    lo, hi = np.maximum(lo[inside], 0), np.minimum(hi[inside], col_cell.max(axis=0))
    width = col_cell[:, 1].max() + 1
    # every (triangle, cell) pair its bounding box covers
    nu, nv = hi[:, 0] - lo[:, 0] + 1, hi[:, 1] - lo[:, 1] + 1
    count = nu * nv
    pair_tri = np.repeat(tri_index, count)
    within = ranks_within(count)
    pair_cell = ((np.repeat(lo[:, 0], count) + within // np.repeat(nv, count)) * width
                 + np.repeat(lo[:, 1], count) + within % np.repeat(nv, count))
    # every column in each of those cells
    col_key = col_cell[:, 0] * width + col_cell[:, 1]
    order = np.argsort(col_key, kind="stable")
    sorted_keys = col_key[order]
    first, last = np.searchsorted(sorted_keys, pair_cell), np.searchsorted(sorted_keys, pair_cell, side="right")
    many = last - first
    cand_tri = np.repeat(pair_tri, many)
    cand_col = order[np.repeat(first, many) + ranks_within(many)]
    # most small triangles' boxes miss the ray of the cell they touch: drop those pairs cheaply
    ray = columns[cand_col]
    near = np.all((ray >= tri_min[cand_tri]) & (ray <= tri_max[cand_tri]), axis=1)
    cand_tri, cand_col = cand_tri[near], cand_col[near]
    return _hits(vertices, triangles[cand_tri], cand_col, ray[near], axis)


def _hits(vertices, tris, cols, points, axis):
    """The candidate (triangle, column) pairs whose ray passes through the triangle (simulation of
    simplicity at edges), as (column, coordinate along the axis, sign)."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    p = vertices[tris]                                          # (K, 3, 3)
    inside = np.ones(len(tris), bool)
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = d1[:, u] * d2[:, v] - d1[:, v] * d2[:, u]            # the normal's component along the axis
    for k in range(3):
        a, b = tris[:, k], tris[:, (k + 1) % 3]
        flip = a > b                                            # evaluate from the lower-numbered vertex
        start = np.where(flip, b, a)
        end = np.where(flip, a, b)
        s, e = vertices[start], vertices[end]
        du, dv = e[:, u] - s[:, u], e[:, v] - s[:, v]
        f = du * (points[:, 1] - s[:, v]) - dv * (points[:, 0] - s[:, u])
        tie = np.where(dv != 0, -dv, du)                        # the sign of f at p + (eps, eps^2)
        f = np.where(f != 0, np.sign(f), np.sign(tie)) * np.where(flip, -1.0, 1.0)
        inside &= f * np.sign(area) > 0
    inside &= area != 0
    p, points, area, cols = p[inside], points[inside], area[inside], cols[inside]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    along = p[:, 0, axis] - (normal[:, u] * (points[:, 0] - p[:, 0, u])
                             + normal[:, v] * (points[:, 1] - p[:, 0, v])) / area
    return cols, along, np.sign(area)


def _columns(u, v):
    """The distinct (u, v) pairs and each point's index into them (np.unique(axis=0) without its
    slow sort of records)."""
    order = np.lexsort((v, u))
    su, sv = u[order], v[order]
    new = np.ones(len(u), bool)
    new[1:] = (su[1:] != su[:-1]) | (sv[1:] != sv[:-1])
    index = np.empty(len(u), np.int64)
    index[order] = np.cumsum(new) - 1
    return np.column_stack([su[new], sv[new]]), index


def _counts_along(vertices, triangles, points, axis, cell):
    """For rays along `axis` through the points: the signed crossings below each point (a crossing
    at the point's own coordinate counts as below it) and on its whole line."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    columns, point_col = _columns(points[:, u], points[:, v])
    col, along, sign = _crossings(vertices, triangles, axis, columns, cell)
    # crossings and points in one order by (column, coordinate), a crossing before a point at the same
    keys_col = np.concatenate([col, point_col])
    keys_along = np.concatenate([along, points[:, axis]])
    is_point = np.concatenate([np.zeros(len(col), bool), np.ones(len(points), bool)])
    order = np.lexsort((is_point, keys_along, keys_col))
    running = np.cumsum(np.concatenate([sign, np.zeros(len(points))])[order])
    col_sorted = keys_col[order]
    starts = np.searchsorted(col_sorted, np.arange(len(columns)))
    before = np.concatenate([[0.0], running])[starts]           # the running sum before each column
    slot = np.flatnonzero(is_point[order])
    below, line = np.empty(len(points)), np.empty(len(points))
    which = order[slot] - len(col)
    below[which] = running[slot] - before[col_sorted[slot]]
    line[which] = np.bincount(col, weights=sign, minlength=len(columns))[col_sorted[slot]]
    return below, line


def winding_numbers(vertices, triangles, points, cell):
    """The winding number of the surface around each point, the mean of the counts along six rays
    (module docstring). `cell` is the size of the bins rays are matched to triangles in: about the
    spacing of the points' rows (dp for a lattice)."""
    points = np.asarray(points, dtype=np.float64)
    total = np.zeros(len(points))
    if not len(points):
        return total
    for axis in range(3):
        below, line = _counts_along(vertices, triangles, points, axis, cell)
        total += -below + (line - below)        # up the axis: -(crossings below); down it: those above
    return total / 6.0


def behind_sheet(vertices, triangles, points, cell):
    """Whether each point lies behind an open surface (on the side away from its normals), seen
    along the axis its mean normal is closest to: the ray from the point along that axis, towards
    the normals, leaves through the sheet's back. For a sea bed, a beach or a ramp: all below it."""
    points = np.asarray(points, dtype=np.float64)
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    mean = np.cross(b - a, c - a).sum(axis=0)
    axis = int(np.argmax(np.abs(mean)))
    if not len(points):
        return np.zeros(0, bool)
    below, line = _counts_along(vertices, triangles, points, axis, cell)
    return (line - below if mean[axis] > 0 else -below) > 0.5


def winding_on_lattice(vertices, triangles, axes):
    """winding_numbers at the nodes of a lattice, given by its coordinates along x, y and z
    (increasing): the points' rows are the lattice's lines, so each line's crossings are binned by
    the node above them and summed along it, with no sort. Returns an array indexed [z, y, x] (x
    fastest when flattened, the lattice order of the shapes)."""
    axes = [np.asarray(a, np.float64) for a in axes]
    total = np.zeros([len(a) for a in axes])                          # [x, y, z] here
    cell = min(float(np.min(np.diff(a))) if len(a) > 1 else 1.0 for a in axes)
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        gu, gv = np.meshgrid(axes[u], axes[v], indexing="ij")
        columns = np.column_stack([gu.ravel(), gv.ravel()])           # column index = i_u * n_v + i_v
        col, along, sign = _crossings(vertices, triangles, axis, columns, cell)
        n = len(axes[axis])
        node = np.searchsorted(axes[axis], along, side="left")      # the first node at or above it
        delta = np.bincount(col * (n + 1) + node, weights=sign, minlength=len(columns) * (n + 1))
        delta = delta.reshape(len(axes[u]), len(axes[v]), n + 1)
        below = np.cumsum(delta, axis=2)[:, :, :n]
        estimate = delta.sum(axis=2)[:, :, None] - 2 * below        # up the line plus down it
        total += estimate.transpose(np.argsort([u, v, axis]))
    return (total / 6.0).transpose(2, 1, 0)


# Feet whose ways from a point differ by less than this angle's cosine (some 25 degrees) lie on one
# face: neighbouring triangles of a curved surface, which a box entry would not offer apart
SAME_FACE = 0.9


def closest_points(vertices, triangles, points, radius, count=3, chunk=65536):
    """The `count` nearest distinct points of the surface to each of `points` ((N, 3)), nearest
    first, among the triangles within `radius` of it: (N, count, 3), the point itself where there
    are fewer. After the nearest, only feet straight across a triangle's plane count (the faces a
    box entry would offer), each in a way from the point that no nearer foot took (SAME_FACE): the
    feet on two faces of a box at once count twice, the foot on an edge shared by two triangles of
    one face, or on the next triangle of a sphere, once. A point tries the triangles binned on its
    cell (`_triangles_by_cell`), `chunk` points at a time to bound the pairs held."""
    points = np.asarray(points, dtype=np.float64)
    nearest = np.repeat(points[:, None, :], count, axis=1)
    if not len(points) or not len(triangles):
        return nearest
    corners = vertices[triangles]                                    # (T, 3, 3)
    origin = points.min(axis=0)
    point_cell = np.floor((points - origin) / radius).astype(np.int64)
    shape = point_cell.max(axis=0) + 1
    cell_keys, cell_tris = _triangles_by_cell(corners, origin, radius, shape)
    point_key = np.ravel_multi_index(tuple(point_cell.T), tuple(shape))
    first = np.searchsorted(cell_keys, point_key)
    many = np.searchsorted(cell_keys, point_key, side="right") - first
    for start in range(0, len(points), chunk):
        stop = min(start + chunk, len(points))
        owner = np.repeat(np.arange(start, stop), many[start:stop])
        tri = cell_tris[np.repeat(first[start:stop], many[start:stop]) + ranks_within(many[start:stop])]
        foot = closest_on_triangles(points[owner], corners[tri])
        owner, foot = _faces_met(points, owner, foot, corners[tri], radius)
        rank = ranks_within(np.bincount(owner - start, minlength=stop - start))
        use = rank < count
        nearest[owner[use], rank[use]] = foot[use]
    return nearest


def _triangles_by_cell(corners, origin, radius, shape):
    """(cell keys, sorted, and the triangle of each): every triangle in each cell of side `radius`
    (from `origin`, `shape` cells along each axis) that its bounding box grown by `radius` covers,
    so that a point need only try the triangles of its own cell."""
    lo = np.floor((corners.min(axis=1) - radius - origin) / radius).astype(np.int64)
    hi = np.floor((corners.max(axis=1) + radius - origin) / radius).astype(np.int64)
    reaches = np.all((hi >= 0) & (lo < shape), axis=1)
    lo, hi = np.maximum(lo[reaches], 0), np.minimum(hi[reaches], shape - 1)
    span = hi - lo + 1
    cells = span.prod(axis=1)
    within = ranks_within(cells)
    row = within // np.repeat(span[:, 0], cells)
    cell = np.repeat(lo, cells, axis=0) + np.column_stack([within % np.repeat(span[:, 0], cells),
                                                           row % np.repeat(span[:, 1], cells),
                                                           row // np.repeat(span[:, 1], cells)])
    keys = np.ravel_multi_index(tuple(cell.T), tuple(shape))
    order = np.argsort(keys, kind="stable")
    return keys[order], np.repeat(np.flatnonzero(reaches), cells)[order]


def _faces_met(points, owner, foot, corners, radius):
    """Of the feet `foot` of the points `owner` on the triangles `corners`, the faces each point
    meets, by point and nearest first (closest_points): (owner, foot), sorted."""
    gap = np.linalg.norm(foot - points[owner], axis=1)
    keep = gap <= radius
    owner, foot, gap, corners = owner[keep], foot[keep], gap[keep], corners[keep]
    grain, tie = 1e-9 * radius, 1e-5 * radius  # feet closer than grain are one; gaps closer than tie equal
    snapped = np.rint(foot / grain).astype(np.int64)
    # equally near feet (to a mesh file's float32 rounding) in a box entry's order of its faces:
    # by the axis and the sense of the way to them, -x, +x, -y, +y, -z, +z
    way = foot - points[owner]
    axis = np.argmax(np.abs(way), axis=1)
    sense = 2 * axis + (way[np.arange(len(way)), axis] > 0)
    order = np.lexsort((snapped[:, 2], snapped[:, 1], snapped[:, 0], sense, np.rint(gap / tie), owner))
    owner, foot, gap, snapped, corners = owner[order], foot[order], gap[order], snapped[order], corners[order]
    # after the nearest, only feet straight across their triangle's plane: the foot on the edge of a
    # triangle beside a nearer one of the same face is no face of its own; and each foot once
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
    slant = np.linalg.norm(np.cross(points[owner] - foot, normal), axis=1)
    first_of_point = np.ones(len(owner), bool)
    first_of_point[1:] = owner[1:] != owner[:-1]
    new = first_of_point.copy()
    new[1:] |= np.any(snapped[1:] != snapped[:-1], axis=1)
    keep = new & (first_of_point | (slant <= 1e-6 * gap + grain))
    owner, foot, gap = owner[keep], foot[keep], gap[keep]
    # then each face in a way from the point that no nearer face took
    way = (foot - points[owner]) / np.maximum(gap, 1e-300)[:, None]
    met = np.zeros(len(owner), bool)
    pending = np.arange(len(owner))
    while len(pending):
        lead = np.ones(len(pending), bool)
        lead[1:] = owner[pending][1:] != owner[pending][:-1]   # each point's nearest face still pending
        met[pending[lead]] = True
        taken = np.zeros((len(points), 3))
        taken[owner[pending[lead]]] = way[pending[lead]]
        rest = pending[~lead]
        pending = rest[np.einsum("ij,ij->i", way[rest], taken[owner[rest]]) < SAME_FACE]
    return owner[met], foot[met]


def closest_on_triangles(p, corners):
    """The point of each triangle (corners (K, 3, 3)) nearest to p (K, 3): the Voronoi regions of
    its vertices, edges and face, tried in turn (Ericson 2005, "Real-Time Collision Detection",
    section 5.1.5)."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    ab, ac = b - a, c - a

    def dot(u, v):
        return np.einsum("ij,ij->i", u, v)

    d1, d2 = dot(ab, p - a), dot(ac, p - a)
    d3, d4 = dot(ab, p - b), dot(ac, p - b)
    d5, d6 = dot(ab, p - c), dot(ac, p - c)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        on_ab = a + (d1 / (d1 - d3))[:, None] * ab
        on_ac = a + (d2 / (d2 - d6))[:, None] * ac
        on_bc = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6)))[:, None] * (c - b)
        total = va + vb + vc
        face = a + (vb / total)[:, None] * ab + (vc / total)[:, None] * ac
    regions = [(d1 <= 0) & (d2 <= 0), (d3 >= 0) & (d4 <= d3), (vc <= 0) & (d1 >= 0) & (d3 <= 0),
               (d6 >= 0) & (d5 <= d6), (vb <= 0) & (d2 >= 0) & (d6 <= 0),
               (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)]
    choices = [a, b, on_ab, c, on_ac, on_bc]
    out = face.copy()
    for region, choice in zip(reversed(regions), reversed(choices)):  # the first region that holds wins
        out[region] = choice[region]
    return out
