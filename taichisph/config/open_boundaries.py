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
from ..theory.waves import inlet_waves
from .schema import Box, CaseError, Choice, ListOf, Number, Raw, Section, Text, _join
from .series import existing_file, read_series

FLOWS = ("+x", "-x", "+y", "-y", "+z", "-z")
DENSITIES = ("hydrostatic", "extrapolated", "constant")

WAVES = Section({
    "height": Number(None, low=0, low_open=True, doc="the wave height H [m]"),
    "period": Number(None, low=0, low_open=True, doc="the wave period T [s]"),
    "order": Number(1, low=1, high=2, integer=True, doc="1: linear (Airy) theory; 2: Stokes' second order"),
    "ramp": Number(2.0, low=0, doc="periods over which the wave grows from still water, as a wavemaker's"),
    "current": Number(0.0, low=0, doc="a current along `flow` under the wave [m/s]: the mean flow, the volume "
                                      "flux over the still water depth (not ramped; give the water this "
                                      "velocity at the start, and the far end an outlet)"),
    "file": Text(None, doc="instead of a theory: a CSV of time, elevation and the speed at fractions of the "
                           "water column (docs/open_boundaries.md), relative to the case file"),
}, default=None, doc="an inlet's waves: a regular wave from theory, or the surface and velocities from a file")
OPEN_BOUNDARY = Section({
    "type": Choice(["inlet", "outlet"], doc="inlet: water enters through the zone; outlet: it leaves"),
    "name": Text(default=None, doc="the zone's name (in `check` and the logs)"),
    "box": Box(doc="the buffer zone; an inlet's is filled with particles at min + (i + 1/2) dp, its "
                   "thickness along the flow a whole number of dp and at least the kernel support 2h"),
    "flow": Choice(FLOWS, doc="the direction the water flows through the zone: into the domain at an "
                              "inlet, out of it at an outlet"),
    "velocity": Raw(None, values="a number, `{profile: [[height, speed], ...]}`, `{series: file.csv}` or "
                                 "`{waves: {...}}`",
                    then=Section({"waves": WAVES}, default=None),
                    doc="inlet: the speed along `flow` [m/s], one number, a profile over the vertical "
                        "coordinate (linear between the points, constant beyond them), or a series in time "
                        "(a CSV file of time, speed after a header line; linear between rows, held beyond "
                        "them), or waves (`{waves: {height, period, order, ramp, current}}` from theory, "
                        "`{waves: {file: waves.csv}}` from a wave model; docs/open_boundaries.md); outlet: none, a "
                        "buffer particle takes the water's velocity at its mirror image across the inner face"),
    "density": Choice(DENSITIES, "hydrostatic",
                      doc="the buffer particles' density: hydrostatic holds the surface at `elevation` (the "
                          "water's in front of the zone, its pressure raised or lowered by the surface's "
                          "distance from the elevation), extrapolated "
                          "takes the water's in front of the zone (at the mirror image across the inner "
                          "face; Tafuni et al. 2018: for flows driven by pressure, with no free surface), "
                          "constant is rho0 (zero pressure)"),
    "elevation": Number(None, doc="the still water surface at the zone [m], default the box's top: an inlet's "
                                  "buffer is water up to it, and `hydrostatic` holds it (with a wave's elevation "
                                  "on top at a wave inlet)"),
}, doc="an inlet or an outlet zone (docs/open_boundaries.md)")
WAVE_LEVELS = 21  # the fractions of the water column a theory's velocity is tabled at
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
        if zone.elevation is None:
            zone.elevation = zone.box.max[dim - 1]
        if zone.type == "inlet":
            if abs(thickness - zone.layers * dp) > 1e-6 * dp:
                raise CaseError(_join(path, "box"), vars(zone.box),
                                f"a thickness along {zone.flow} that is a whole number of dp ({thickness:g} m "
                                f"is {thickness / dp:.4f} dp)")
            bed = zone.box.min[dim - 1]
            if not bed + dp <= zone.elevation <= zone.box.max[dim - 1] + 1e-9:
                raise CaseError(_join(path, "elevation"), zone.elevation,
                                f"a still water surface in the inlet's box, from {bed + dp:g} (a dp above its "
                                f"bottom) to {zone.box.max[dim - 1]:g} (its top)")
            zone.speed = _speed(zone, _join(path, "velocity"), case, case_dir)
        elif zone.velocity is not None:
            raise CaseError(_join(path, "velocity"), zone.velocity,
                            "no velocity at an outlet (it comes from the water in front of it)")
        if thickness < support * (1 - 1e-9):
            raise CaseError(_join(path, "box"), vars(zone.box),
                            f"a thickness along {zone.flow} of at least the kernel support 2h = {support:.4g} m "
                            f"({math.ceil(support / dp - 1e-9)} dp), so the water near the face sees a full kernel")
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


def _speed(zone, path, case, case_dir):
    """An inlet's `velocity` as ('uniform', speed), ('profile', heights, speeds), ('series',
    times, speeds) or ('waves', times, elevations, speeds (rows, levels), levels)."""
    value = zone.velocity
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
    if isinstance(value, dict) and list(value) == ["waves"]:
        return _waves(zone, WAVES.check(value["waves"], _join(path, "waves"), None), _join(path, "waves"),
                      case, case_dir)
    raise CaseError(path, value, "a speed [m/s], {profile: [[height, speed], ...]}, {series: file.csv} or "
                                 "{waves: {...}} (an inlet needs one)")


def _waves(zone, spec, path, case, case_dir):
    """A wave inlet's ('waves', times, elevations, speeds, levels): from the theory of
    theory/waves.py, or from `file` (wave_table's layout). The flow is horizontal, and the box
    holds the crests."""
    dim = case.dim
    axis, _ = flow_axis(zone)
    if axis == dim - 1:
        raise CaseError(_join(zone.path, "flow"), zone.flow, "a horizontal flow at a wave inlet")
    depth = zone.elevation - zone.box.min[dim - 1]
    if case.physics.boundary != "mdbc":
        raise CaseError("physics.boundary", case.physics.boundary,
                        f"mdbc with a wave inlet ({zone.path}): a dynamic wall's density follows continuity "
                        "and is kept >= rho0, so the floor under a buffer that moves back and forth only gains "
                        "density, and the run fails within a few waves")
    if spec.file is not None:
        if spec.height is not None or spec.period is not None or spec.current:
            raise CaseError(path, {"file": spec.file, "height": spec.height, "period": spec.period,
                                   "current": spec.current},
                            "a file or a theory's height, period and current, not both (a file's speeds hold "
                            "its current)")
        times, eta, speeds, levels = wave_table(spec.file, _join(path, "file"), case_dir)
    else:
        for key in ("height", "period"):
            if getattr(spec, key) is None:
                raise CaseError(_join(path, key), None, "a value (or `file`: a wave model's table)")
        levels = np.linspace(0.0, 1.0, WAVE_LEVELS)
        times, eta, speeds = inlet_waves(spec.height, spec.period, depth, spec.order, spec.ramp, case.time.end, levels,
                                         current=spec.current)
    crest = zone.elevation + float(np.max(eta))
    if crest > zone.box.max[dim - 1] + 1e-9:
        raise CaseError(_join(zone.path, "box"), vars(zone.box),
                        f"a top at or above the highest crest, {crest:.4g} m (elevation + the largest eta)")
    if zone.elevation + float(np.min(eta)) <= zone.box.min[dim - 1] + case.dp:
        raise CaseError(path, spec.file or vars(spec), f"troughs above the bed (the water at the inlet is {depth:g} m deep)")
    return ("waves", times.tolist(), eta.tolist(), speeds.tolist(), [float(v) for v in levels])


def wave_table(file, path, case_dir):
    """(times, elevations, speeds (rows, levels), levels) of a wave inlet's CSV: a header line
    `time, elevation, u@s1, u@s2, ...`, s the fractions of the water column (0 the bed, 1 the
    surface, increasing) the speeds along the flow are given at, then one row per time."""
    with open(existing_file(file, path, case_dir)) as f:
        header = next((line for line in f if line.strip() and not line.lstrip().startswith("#")), None)
    names = [c.strip() for c in header.split(",")] if header else []
    try:
        levels = [float(n[2:]) for n in names[2:] if n.startswith("u@")]
    except ValueError:
        levels = []
    if (names[:2] != ["time", "elevation"] or len(levels) < 2 or len(levels) != len(names) - 2
            or any(b <= a for a, b in zip(levels, levels[1:])) or levels[0] < 0 or levels[-1] > 1):
        raise CaseError(path, file, "a header line `time, elevation, u@s, ...` with at least two fractions s of "
                                    f"the water column, increasing from 0 (the bed) to 1 (the surface); read {header!r}")
    times, values = read_series(file, path, case_dir, 1 + len(levels), "the elevation and the speeds")
    return times, values[:, 0], values[:, 1:], np.asarray(levels)
