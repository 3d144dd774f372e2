"""The initial particles of the inlet zones (config/open_boundaries.py), as numpy arrays.

An inlet's buffer holds the lattice points min + (i + 1/2) dp of its box up to its still water
surface, as a fluid box does. Its
particles are made layer by layer along the flow, the layer at the inner face first, every inlet's
layer l before any layer l + 1, and the lateral points (the columns) in lattice order within a layer.
So the i-th buffer particle of the case, counting all inlets' columns C, sits in layer i // C and
column i % C; a particle that crosses into the water is replaced in its column `layers` dp behind
it by one whose id is `layers` C larger (sph/open_boundary.py), and ids stay unique with no
counter shared between threads or ranks.
"""
import numpy as np

from .shapes import lattice


def inlets(case):
    """[(zone index, zone)] of the case's inlets."""
    return [(k, z) for k, z in enumerate(case.open_boundaries) if z.type == "inlet"]


def zone_body(case, k):
    """The body index the particles of zone k carry (after the geometry entries')."""
    return len(case.geometry) + k


def flow_axis(zone):
    """(axis, sign) of a zone's `flow`: '+x' is (0, 1.0)."""
    return "xyz".index(zone.flow[1]), 1.0 if zone.flow[0] == "+" else -1.0


def inward_normal(zone, dim):
    """The unit normal of the zone's inner face pointing into the water (an inlet's flow, an
    outlet's against it)."""
    axis, sign = flow_axis(zone)
    normal = np.zeros(dim)
    normal[axis] = sign if zone.type == "inlet" else -sign
    return normal


def zone_thickness(zone):
    """The zone's box along its flow: a buffer particle's mirror image lies up to twice that away."""
    axis, _ = flow_axis(zone)
    return zone.box.max[axis] - zone.box.min[axis]


def inner_face(zone):
    """The coordinate along the flow axis of the zone's face towards the water."""
    axis, _ = flow_axis(zone)
    lo, hi = zone.box.min[axis], zone.box.max[axis]
    return hi if inward_normal(zone, len(zone.box.min))[axis] > 0 else lo


def layered_points(zone, dp):
    """The inlet's lattice as (layers, columns, dim), layer 0 at the inner face: its box's points
    up to its still water surface, `elevation`."""
    top = list(zone.box.max)
    top[-1] = min(top[-1], zone.elevation)
    points = lattice(zone.box.min, top, dp)
    normal = inward_normal(zone, points.shape[1])
    depth = -points @ normal  # larger behind the inner face
    order = np.lexsort((np.arange(len(points)), depth))
    layers = zone.layers
    return points[order].reshape(layers, len(points) // layers, points.shape[1])


def inlet_columns(case):
    """C: the columns of every inlet together."""
    return sum(layered_points(z, case.dp).shape[1] for _, z in inlets(case))


def inlet_parts(case):
    """(points, zone index, zone) of every inlet's layers in the order the module's docstring gives."""
    grids = [(k, z, layered_points(z, case.dp)) for k, z in inlets(case)]
    layers = grids[0][2].shape[0] if grids else 0
    for layer in range(layers):
        for k, zone, grid in grids:
            yield grid[layer], k, zone


def in_inlet(case, points):
    """Which points lie inside an inlet's box (a fluid box's points there give way to its buffer)."""
    inside = np.zeros(len(points), bool)
    for _, zone in inlets(case):
        lo, hi = np.asarray(zone.box.min), np.asarray(zone.box.max)
        inside |= np.all((points > lo) & (points < hi), axis=1)
    return inside
