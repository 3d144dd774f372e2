"""The case key `open_boundaries`: inlet and outlet zones where water enters and leaves the domain.

A zone is a box at the edge of the water (its buffer) and the direction the water flows through
it. An inlet's box is filled with buffer particles on the fluid lattice; they move at the
prescribed velocity, and each one that crosses the box's inner face (the one the flow points to)
becomes fluid while a new buffer particle starts behind it. An outlet takes the fluid that
crosses its inner face (the one the flow comes from) as buffer particles, which move with the
water's velocity in front of the face and are freed past the box's outer face. Every check names the key, the value and what
was expected, before any particle is made (sph/open_boundary.py does the work, docs/open_boundaries.md
tells users how).
"""
from __future__ import annotations

import math

import numpy as np

from ..geometry.buffers import flow_axis
from ..geometry.shapes import lattice
from .schema import Box, CaseError, Choice, ListOf, Number, Raw, Section, Text, _join
from .series import read_series

FLOWS = ("+x", "-x", "+y", "-y", "+z", "-z")
DENSITIES = ("hydrostatic", "extrapolated", "constant")

OPEN_BOUNDARY = Section({
    "type": Choice(["inlet", "outlet"], doc="inlet: water enters through the zone; outlet: it leaves"),
    "name": Text(default=None, doc="the zone's name (in `check` and the logs)"),
    "box": Box(doc="the buffer zone; an inlet's is filled with particles at min + (i + 1/2) dp, its "
                   "thickness along the flow a whole number of dp and at least the kernel support 2h"),
    "flow": Choice(FLOWS, doc="the direction the water flows through the zone: into the domain at an "
                              "inlet, out of it at an outlet"),
    "velocity": Raw(None, values="a number, `{profile: [[height, speed], ...]}` or `{series: file.csv}`",
                    doc="inlet: the speed along `flow` [m/s], one number, a profile over the vertical "
                        "coordinate (linear between the points, constant beyond them), or a series in time "
                        "(a CSV file of time, speed after a header line; linear between rows, held beyond "
                        "them); outlet: none, a "
                        "buffer particle takes the water's velocity at its mirror image across the inner face"),
    "density": Choice(DENSITIES, "hydrostatic",
                      doc="the buffer particles' density: hydrostatic holds the surface at `elevation` (the "
                          "water's in front of the zone, its pressure raised or lowered by the surface's "
                          "distance from the elevation), extrapolated "
                          "takes the water's in front of the zone (at the mirror image across the inner "
                          "face; Tafuni et al. 2018: for flows driven by pressure, with no free surface), "
                          "constant is rho0 (zero pressure)"),
    "elevation": Number(None, doc="hydrostatic: the water surface at the zone [m]; default the box's top"),
}, doc="an inlet or an outlet zone (docs/open_boundaries.md)")
OPEN_BOUNDARY_LIST = ListOf(OPEN_BOUNDARY, default=[], doc="zones where water enters or leaves the domain")


def check_open_boundaries(case, support, case_dir):
    """The zones against each other, the domain, the geometry and the solver; `support` is the
    kernel's 2h, `case_dir` where a speed series' file is found. Sets each zone's `path`, `layers`
    (an inlet's thickness in dp), `speed` (an inlet's) and `elevation`."""
    zones, dim, dp = case.open_boundaries, case.dim, case.dp
    lo, hi = case.domain.min, case.domain.max
    for k, zone in enumerate(zones):
        path = zone.path = f"open_boundaries[{k}]"
        axis, _ = flow_axis(zone)
        if axis >= dim:
            raise CaseError(_join(path, "flow"), zone.flow, f"a direction along an axis of a {dim}D case")
        if any(zone.box.min[a] < lo[a] - 1e-9 or zone.box.max[a] > hi[a] + 1e-9 for a in range(dim)):
            raise CaseError(_join(path, "box"), vars(zone.box), f"a box inside the domain {lo} - {hi}")
        if "xyz"[axis] in case.domain.periodic:
            raise CaseError(_join(path, "flow"), zone.flow, f"a flow along an axis that is not periodic "
                                                            f"(domain.periodic: {case.domain.periodic})")
        thickness = zone.box.max[axis] - zone.box.min[axis]
        zone.layers = int(round(thickness / dp))
        if zone.type == "inlet":
            if abs(thickness - zone.layers * dp) > 1e-6 * dp:
                raise CaseError(_join(path, "box"), vars(zone.box),
                                f"a thickness along {zone.flow} that is a whole number of dp ({thickness:g} m "
                                f"is {thickness / dp:.4f} dp)")
            zone.speed = _speed(zone.velocity, _join(path, "velocity"), case_dir)
        elif zone.velocity is not None:
            raise CaseError(_join(path, "velocity"), zone.velocity,
                            "no velocity at an outlet (it comes from the water in front of it)")
        if thickness < support * (1 - 1e-9):
            raise CaseError(_join(path, "box"), vars(zone.box),
                            f"a thickness along {zone.flow} of at least the kernel support 2h = {support:.4g} m "
                            f"({math.ceil(support / dp - 1e-9)} dp), so the water near the face sees a full kernel")
        if zone.elevation is None:
            zone.elevation = zone.box.max[dim - 1]
    for k, zone in enumerate(zones):
        for other in zones[:k]:
            if all(zone.box.min[a] < other.box.max[a] and other.box.min[a] < zone.box.max[a] for a in range(dim)):
                raise CaseError(_join(zone.path, "box"), vars(zone.box), f"a box that does not overlap "
                                                                         f"{other.path}'s")
        points = lattice(zone.box.min, zone.box.max, dp)
        for body in case.geometry:
            if body.role != "fluid" and np.any(body.shape.holds(points, dp)):
                raise CaseError(_join(zone.path, "box"), vars(zone.box),
                                f"a box clear of the walls ({body.path}'s {body.kind} lies in it)")
    inlets = [z for z in zones if z.type == "inlet"]
    if len({z.layers for z in inlets}) > 1:
        raise CaseError(_join(inlets[-1].path, "box"), vars(inlets[-1].box),
                        f"the same thickness as {inlets[0].path} ({inlets[0].layers} dp): every inlet's "
                        "buffer recycles its particles over the same number of layers")
    if zones and case.solver.neighbour_list != "cells":
        raise CaseError("solver.neighbour_list", case.solver.neighbour_list,
                        "cells with open_boundaries (the particles change every step)")


def _speed(value, path, case_dir):
    """An inlet's `velocity` as ('uniform', speed), ('profile', heights, speeds) or ('series',
    times, speeds)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
        if value <= 0:
            raise CaseError(path, value, "a speed > 0 along the zone's flow (into the domain)")
        return ("uniform", float(value))
    if isinstance(value, dict) and list(value) == ["profile"]:
        table = value["profile"]
        ok = (isinstance(table, list) and len(table) >= 2
              and all(isinstance(row, list) and len(row) == 2
                      and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in row)
                      for row in table))
        if not ok:
            raise CaseError(_join(path, "profile"), table, "a list of at least two [height, speed] pairs")
        heights = [float(r[0]) for r in table]
        speeds = [float(r[1]) for r in table]
        if any(b <= a for a, b in zip(heights, heights[1:])):
            raise CaseError(_join(path, "profile"), table, "heights in increasing order")
        if min(speeds) < 0:
            raise CaseError(_join(path, "profile"), table, "speeds >= 0 along the zone's flow")
        return ("profile", heights, speeds)
    if isinstance(value, dict) and list(value) == ["series"]:
        times, speeds = read_series(value["series"], _join(path, "series"), case_dir, 1, "the speed [m/s]")
        if speeds.min() < 0:
            raise CaseError(_join(path, "series"), value["series"], "speeds >= 0 along the zone's flow")
        return ("series", times.tolist(), speeds[:, 0].tolist())
    raise CaseError(path, value, "a speed [m/s], {profile: [[height, speed], ...]} or {series: file.csv} "
                                 "(an inlet needs one)")
