"""The shapes of geometry entries: each one says which points of the dp lattice it holds.

Every shape offers the same five things, so geometry/particles.py builds particles without knowing which
shape it has, and a new shape touches nothing but this module and the schema:
- `min`, `max`: its bounding box (a tank's is its interior, where the water goes);
- `fill(dp)`: the lattice points inside it (a fluid, or a solid block);
- `boundary_points(dp)`: the particles of a wall or structure made from it (`layers` thick, a
  number each shape is made with);
- `covers(points, dp)`: which fluid points it takes away (a solid; a tank takes none);
- `holds(points, dp)`: which points lie inside the solid it makes as a wall, its faces included (a
  tank's: beyond its closed sides), where another body's mirror node meets no water (geometry/walls.py);
- `wall_mirrors(points, reach)`: for each of its boundary points, the offsets to the point's mirror
  images across the faces the fluid meets, nearest face first ((N, K, dim)), where modified
  dynamic boundaries (sph/boundary/mdbc.py) read the fluid; a face farther than `reach` (the kernel's
  support) may be left out (a zero offset).

Lattices are square/cubic with spacing dp. A fluid box holds the points min + (i + 1/2) dp inside
it; a solid box, and a tank's walls along each side, rows that span the side evenly (even_rows), so
the particles' faces lie on the box faces whatever dp; a tank's walls are the layers outside its
interior box.
"""
from __future__ import annotations

import math

import numpy as np

from .mesh import behind_sheet, closest_points, extrude, ranks_within, winding_numbers, winding_on_lattice

PIECE_POINTS = 1 << 20  # lattice points a build makes at a time (fill_pieces)
# in dp: a point this near a box's or a tank's face counts as on it, hence held (`holds`), so that a
# mirror node computed onto a face does not fall on either side by rounding
ON_FACE = 1e-6


def lattice(lo, hi, dp):
    """Points lo + (i + 1/2) dp that lie inside [lo, hi] (a half-cell tolerance on the far side),
    x varying fastest, like the cell order."""
    return lattice_of(lattice_axes(lo, hi, dp))


def lattice_axes(lo, hi, dp):
    """The coordinates of `lattice(lo, hi, dp)` along each axis."""
    axes = []
    for a, b in zip(lo, hi):
        n = max(1, int(math.floor((b - a) / dp + 1e-6)))
        axes.append(a + (np.arange(n) + 0.5) * dp)
    return axes


def even_rows(lo, hi, dp):
    """The coordinates lo + (i + 1/2) s of n rows that span [lo, hi] evenly: n the whole number
    nearest (hi - lo) / dp (at least 1), s = dp where hi - lo is n dp, (hi - lo) / n otherwise
    (within dp / (2 n) of dp), so the outer rows stand s/2 inside lo and hi. For walls and solids,
    whose faces must lie on the shape's; a fluid keeps dp (its particles' mass is rho0 dp^dim)."""
    size = hi - lo
    n = max(1, int(math.floor(size / dp + 0.5)))
    step = dp if abs(size - n * dp) <= 1e-6 * dp else size / n
    return lo + (np.arange(n) + 0.5) * step


def fill_pieces(shape, dp, window=None):
    """`shape.fill(dp)` in consecutive pieces, in its order: a box's lattice a few planes of its
    slowest axis at a time (at most PIECE_POINTS points, one plane at least), so that a build need
    not hold a large block's lattice whole; other shapes whole. With `window` ((axis, keep), ...),
    only the points whose coordinates along each of those axes keep holds, in the same order (a
    rank's box): a box's lattice is cut before its points are made, another shape's points after."""
    if shape.kind != "box":
        yield windowed(shape.fill(dp), window)
        return
    axes = lattice_axes(shape.min, shape.max, dp)
    for axis, keep in window or ():
        axes[axis] = axes[axis][keep(axes[axis])]
    planes = max(1, PIECE_POINTS // max(1, math.prod(len(a) for a in axes[:-1])))
    for start in range(0, len(axes[-1]), planes):
        yield lattice_of(axes[:-1] + [axes[-1][start:start + planes]])


def windowed(points, window):
    """The points whose coordinates along each of the window's axes it keeps (all without a
    window)."""
    if not window:
        return points
    keep = np.ones(len(points), dtype=bool)
    for axis, kept in window or ():
        keep &= kept(points[:, axis])
    return points[keep]


def lattice_of(axes):
    """Every combination of the coordinates in `axes` (one array per axis), x varying fastest, as
    an (N, dim) array written in place: a build of millions of points holds no copy besides it."""
    shape = tuple(len(values) for values in reversed(axes))  # the last axis slowest
    points = np.empty(shape + (len(axes),))
    for a, values in enumerate(axes):
        view = [1] * len(axes)
        view[len(axes) - 1 - a] = len(values)
        points[..., a] = values.reshape(view)
    return points.reshape(-1, len(axes))


def ball_offsets(radius, dim):
    """The integer lattice offsets (dim,) within `radius` steps of the origin, the origin included."""
    span = int(math.ceil(radius))
    offsets = np.array(list(np.ndindex(*(2 * span + 1,) * dim))) - span
    return offsets[(offsets ** 2).sum(axis=1) <= radius * radius]


class BoxShape:
    """An axis-aligned block `{min, max}`: as a fluid, filled on its own dp lattice; as a solid, on
    rows that span each side evenly (`even_rows`), so that its faces are the box's whatever dp;
    with `layers`, hollow (its outer rows only; None: filled)."""

    kind = "box"

    def __init__(self, lo, hi, layers=None):
        self.min, self.max, self.layers = list(lo), list(hi), layers

    def fill(self, dp):
        return lattice(self.min, self.max, dp)

    def boundary_points(self, dp):
        axes = [even_rows(lo, hi, dp) for lo, hi in zip(self.min, self.max)]
        pts = lattice_of(axes)
        if self.layers:  # a hollow obstacle: the points within `layers` rows of a face
            index = lattice_of([np.arange(len(a)) for a in axes])
            depth = np.minimum(index, np.array([len(a) for a in axes]) - 1 - index).min(axis=1)
            pts = pts[depth < self.layers]
        return pts

    def wall_mirrors(self, points, reach):
        """Across each of the 2 dim faces, nearest first: a point inside a block meets the fluid
        through whichever face is free (geometry/walls.py leaves out faces that rest on other solids)."""
        points = np.asarray(points, dtype=np.float64)
        n, dim = points.shape
        offsets = np.zeros((n, 2 * dim, dim))
        for a in range(dim):
            offsets[:, 2 * a, a] = 2.0 * (self.min[a] - points[:, a])
            offsets[:, 2 * a + 1, a] = 2.0 * (self.max[a] - points[:, a])
        order = np.argsort(np.abs(offsets).sum(axis=2), axis=1, kind="stable")
        return np.take_along_axis(offsets, order[:, :, None], axis=1)

    def covers(self, points, dp):
        """Points inside the box or less than dp/2 outside it: a fluid point there would sit closer
        than dp/2 to the box's outer particles (a box whose faces are not on the fluid's lattice),
        and which side keeps such points would hang on rounding."""
        return self._within(points, 0.5 * dp * (1.0 - 1e-6))

    def holds(self, points, dp):
        """Points inside the box or on its faces."""
        return self._within(points, ON_FACE * dp)

    def _within(self, points, margin):
        lo, hi = np.asarray(self.min) - margin, np.asarray(self.max) + margin
        return np.all((points > lo) & (points < hi), axis=1)


class TankShape:
    """Walls around the box `{min, max}`, outside it, without the faces named in `open_faces`."""

    kind = "tank"

    def __init__(self, lo, hi, open_faces, layers):
        self.min, self.max, self.open, self.layers = list(lo), list(hi), list(open_faces), layers

    def fill(self, dp):
        raise ValueError("a tank is walls around a box, not a region to fill")

    def boundary_points(self, dp):
        """`layers` rows outside the interior box. Lower walls are aligned to min and upper walls to
        max (min - (k + 1/2) dp and max + (k + 1/2) dp), so a tank whose size is not a whole number
        of dp still gets every wall whole. Along a wall, the rows span the interior evenly
        (`even_rows`): rows dp apart from min would leave a hole up to 2 dp wide at max, where the
        fluid next to a wall and a corner sinks out of the tank under mDBC."""
        layers = self.layers
        lo, hi = self.min, self.max
        axes, outside = [], []
        for a in range(len(lo)):
            k = np.arange(layers) + 0.5
            lower = lo[a] - k * dp if f"{'xyz'[a]}min" not in self.open else np.zeros(0)
            upper = hi[a] + k * dp if f"{'xyz'[a]}max" not in self.open else np.zeros(0)
            inner = even_rows(lo[a], hi[a], dp)
            n = len(inner)
            axes.append(np.concatenate([lower[::-1], inner, upper]))
            outside.append(np.concatenate([np.ones(len(lower), bool), np.zeros(n, bool), np.ones(len(upper), bool)]))
        # One plane of the last (slowest) axis at a time: the box around the walls holds many times
        # their points (twenty at a 3D tank's 400 dp), and only the walls are ever held.
        plane = lattice_of(axes[:-1])
        plane_wall = np.any(lattice_of(outside[:-1]), axis=1)
        rows = []
        for value, out in zip(axes[-1], outside[-1]):
            chosen = plane if out else plane[plane_wall]
            rows.append(np.column_stack([chosen, np.full(len(chosen), value)]))
        return np.concatenate(rows)

    def covers(self, points, dp):
        """None: the walls are outside the interior, where the fluid goes."""
        return np.zeros(len(points), bool)

    def holds(self, points, dp):
        """Beyond a closed side of the interior box, or on it."""
        margin = ON_FACE * dp
        beyond = np.zeros(len(points), bool)
        for a in range(len(self.min)):
            if f"{'xyz'[a]}min" not in self.open:
                beyond |= points[:, a] < self.min[a] + margin
            if f"{'xyz'[a]}max" not in self.open:
                beyond |= points[:, a] > self.max[a] - margin
        return beyond

    def wall_mirrors(self, points, reach):
        """Across the interior box: twice the way to its nearest point (a corner's particles are
        mirrored through the corner)."""
        points = np.asarray(points, dtype=np.float64)
        nearest = np.clip(points, self.min, self.max)
        return 2.0 * (nearest - points)[:, None, :]



class MeshShape:
    """A triangle surface read from a file (geometry/mesh.py), on the lattice origin + (i + 1/2) dp of the
    whole case (origin: the domain's lower corner), so meshes, and boxes whose corners lie on that
    lattice, share one lattice and keep dp from each other. Inside is a winding number above 1/2.
    As a boundary, a closed surface makes the solid's shell (the lattice points inside within
    `layers` dp of a point outside it), or the whole solid with `solid`; an open one (a sheet) makes
    the `layers` dp behind it, on the side away from its normals (towards them with `flip`): the
    inside of the slab mesh.extrude closes it into."""

    kind = "mesh"

    def __init__(self, vertices, triangles, origin, layers, solid=False, file=None, closed=True, flip=False):
        self.vertices, self.triangles, self.file = vertices, triangles[:, ::-1] if flip else triangles, file
        self.origin = np.asarray(origin, dtype=np.float64)
        self.layers, self.solid, self.closed = layers, solid, closed
        self._slabs = {}
        self.min, self.max = vertices.min(axis=0).tolist(), vertices.max(axis=0).tolist()

    def _grid(self, dp, pad, surface=None):
        """The lattice over the bounding box of `surface` (default this mesh's) and `pad` nodes
        beyond it: its coordinates along x, y and z, and which of its nodes are inside, indexed
        [z, y, x]."""
        vertices, triangles = surface or (self.vertices, self.triangles)
        lo = np.floor((vertices.min(axis=0) - self.origin) / dp - 0.5).astype(np.int64) - pad
        hi = np.ceil((vertices.max(axis=0) - self.origin) / dp - 0.5).astype(np.int64) + pad
        axes = [self.origin[a] + (np.arange(lo[a], hi[a] + 1) + 0.5) * dp for a in range(3)]
        return axes, winding_on_lattice(vertices, triangles, axes) > 0.5

    @staticmethod
    def _points(axes, mask):
        """The coordinates of the nodes where mask [z, y, x] holds, x fastest."""
        z, y, x = np.nonzero(mask)
        return np.column_stack([axes[0][x], axes[1][y], axes[2][z]])

    def fill(self, dp):
        return self._points(*self._grid(dp, 0))

    def _slab(self, dp):
        """A sheet closed into the slab `layers` dp thick behind it (made once per dp)."""
        if dp not in self._slabs:
            self._slabs[dp] = extrude(self.vertices, self.triangles, self.layers * dp)
        return self._slabs[dp]

    def boundary_points(self, dp):
        layers = self.layers
        if self.solid:
            return self.fill(dp)
        if not self.closed:
            return self._points(*self._grid(dp, 0, self._slab(dp)))
        axes, inside = self._grid(dp, layers + 1)
        near_outside = np.zeros_like(inside)
        outside = ~inside
        for offset in ball_offsets(layers, 3):
            if offset.any():
                near_outside |= np.roll(outside, tuple(offset[::-1]), axis=(0, 1, 2))   # grid is [z, y, x]
        return self._points(axes, inside & near_outside)

    def covers(self, points, dp):
        """Points inside the solid; for a sheet, inside its slab or behind it (mesh.behind_sheet:
        water poured onto a beach keeps above it). Fluid on the same lattice keeps dp from the
        solid's particles."""
        sheet = not (self.closed or self.solid)
        vertices, triangles = self._slab(dp) if sheet else (self.vertices, self.triangles)
        covered = np.zeros(len(points), bool)
        near = np.all((points >= vertices.min(axis=0) - dp) & (points <= vertices.max(axis=0) + dp), axis=1)
        covered[near] = winding_numbers(vertices, triangles, points[near], dp) > 0.5
        if sheet:
            covered |= behind_sheet(self.vertices, self.triangles, points, dp)
        return covered

    def holds(self, points, dp):
        """The points it covers: inside the solid, or a sheet's slab and what lies behind it."""
        return self.covers(points, dp)

    def wall_mirrors(self, points, reach):
        """Across the surface, nearest first (N, 3, 3): twice the way from each point to the
        surface's three nearest distinct points within `reach` (on a triangle, an edge or a
        vertex), zero beyond it. A point inside a box made of triangles gets the mirrors a box
        entry gives across its nearest faces (geometry/walls.py then mirrors one equally near two faces
        through their edge). For a sheet, the sheet itself: its slab's back and sides meet no water."""
        points = np.asarray(points, dtype=np.float64)
        return 2.0 * (closest_points(self.vertices, self.triangles, points, reach) - points[:, None, :])


class TerrainShape:
    """The ground under a surface z = h(x) (2D) or h(x, y) (3D) given at the nodes of a grid
    (`axes`: the grid's coordinates along each horizontal axis, increasing; `heights`: h at the
    nodes, indexed [x] or [x, y]), linear (bilinear) between them; it exists over the grid's
    horizontal extent only. On the case's lattice like a mesh. As a boundary: the lattice points
    below the surface whose distance to it, normal to the surface, is within `layers` dp (a vertical
    depth of layers dp sqrt(1 + |grad h|^2)); with `solid`, all of the ground down to the domain's
    floor. Fluid below the surface is taken away (water poured onto a beach)."""

    kind = "terrain"

    def __init__(self, axes, heights, origin, layers, solid=False, file=None):
        self.axes = [np.asarray(a, np.float64) for a in axes]
        self.heights = np.asarray(heights, np.float64)
        self.origin = np.asarray(origin, np.float64)
        self.layers, self.solid, self.file = layers, solid, file
        self.min = [a[0] for a in self.axes] + [float(self.heights.min())]
        self.max = [a[-1] for a in self.axes] + [float(self.heights.max())]
        slopes = np.gradient(self.heights, *self.axes)
        self.slopes = slopes if isinstance(slopes, (list, tuple)) else [slopes]   # grad h at the nodes
        self.stretch = np.sqrt(1.0 + sum(g * g for g in self.slopes))   # 1 / cos(slope) at the nodes

    def _at(self, values, horizontal):
        """`values` (given at the grid's nodes) at the points' horizontal coordinates, (bi)linear;
        and whether each point is over the grid."""
        over = np.all([(horizontal[:, a] >= ax[0]) & (horizontal[:, a] <= ax[-1])
                       for a, ax in enumerate(self.axes)], axis=0)
        weights, corners = [], []
        for a, ax in enumerate(self.axes):
            x = np.clip(horizontal[:, a], ax[0], ax[-1])
            k = np.clip(np.searchsorted(ax, x, side="right") - 1, 0, len(ax) - 2)
            weights.append((x - ax[k]) / (ax[k + 1] - ax[k]))
            corners.append((k, k + 1))
        result = np.zeros(len(horizontal))
        for pick in np.ndindex(*(2,) * len(self.axes)):
            w = np.prod([weights[a] if p else 1.0 - weights[a] for a, p in enumerate(pick)], axis=0)
            result += w * values[tuple(corners[a][p] for a, p in enumerate(pick))]
        return result, over

    def _columns(self, dp):
        """The lattice's vertical lines over the grid: their horizontal coordinates."""
        axes = []
        for a, ax in enumerate(self.axes):
            lo = math.ceil((ax[0] - self.origin[a]) / dp - 0.5)
            hi = math.floor((ax[-1] - self.origin[a]) / dp - 0.5)
            axes.append(self.origin[a] + (np.arange(lo, hi + 1) + 0.5) * dp)
        return lattice_of(axes)

    def fill(self, dp):
        return self.boundary_points(dp, solid=True)

    def boundary_points(self, dp, solid=None):
        solid = self.solid if solid is None else solid
        columns = self._columns(dp)
        surface, _ = self._at(self.heights, columns)
        z0 = self.origin[-1]
        top = np.ceil((surface - z0) / dp - 0.5).astype(np.int64) - 1     # the highest node below h
        if solid:
            bottom = np.zeros(len(columns), np.int64)
        else:
            depth = self.layers * dp * self._at(self.stretch, columns)[0]
            bottom = np.maximum(np.ceil((surface - depth - z0) / dp - 0.5).astype(np.int64), 0)
        count = np.maximum(top - bottom + 1, 0)
        k = np.repeat(bottom, count) + ranks_within(count)
        points = np.column_stack([np.repeat(columns, count, axis=0), z0 + (k + 0.5) * dp])
        return points[np.lexsort(points.T)]    # x fastest, then y, then z: the lattice order

    def covers(self, points, dp):
        surface, over = self._at(self.heights, points[:, :-1])
        return over & (points[:, -1] < surface)

    def holds(self, points, dp):
        """The ground it covers."""
        return self.covers(points, dp)

    def wall_mirrors(self, points, reach):
        """Across the surface, one face (N, 1, dim): twice the way from each point along the normal
        n = (-grad h, 1) to the surface's tangent plane over it, 2 (h - z) n / |n|^2, with h and
        grad h (from the nodes, like the heights) at the point's own column."""
        points = np.asarray(points, dtype=np.float64)
        horizontal = points[:, :-1]
        surface, _ = self._at(self.heights, horizontal)
        normal = np.column_stack([-self._at(g, horizontal)[0] for g in self.slopes] + [np.ones(len(points))])
        depth = (surface - points[:, -1]) / (normal ** 2).sum(axis=1)
        return (2.0 * depth[:, None] * normal)[:, None, :]


def make_shape(body, origin, default_layers):
    """The shape object of a checked geometry entry (its `kind` and the namespace the schema made);
    `origin`: the lattice origin of shapes that have no corner of their own (the domain's min);
    `default_layers`: the wall thickness where the entry gives none (a box is filled then)."""
    layers = getattr(body, "layers", None)
    solid = body.role == "floating" or getattr(body, "solid", False)   # a floating body is filled
    if body.kind == "tank":
        return TankShape(body.shape.min, body.shape.max, body.open, layers or default_layers)
    if body.kind == "terrain":
        return TerrainShape(body.shape.axes, body.shape.heights, origin, layers or default_layers, solid=solid,
                            file=body.shape.file)
    if body.kind == "mesh":
        return MeshShape(body.shape.vertices, body.shape.triangles, origin, layers or default_layers, solid=solid,
                         file=body.shape.file, closed=body.shape.open_edges == 0, flip=getattr(body, "flip", False))
    return BoxShape(body.shape.min, body.shape.max, None if body.role == "floating" else layers)
