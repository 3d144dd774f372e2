"""Case files: YAML in, a validated, defaulted `Case` out, with no Taichi involved.

Every check names the key path, the value and what was expected, and all of them run before
any particle is made or any kernel is compiled. The schema below is the reference for what a
case file may hold; `taichisph check case.yaml` runs it alone.
"""
from __future__ import annotations

import copy
import math
import os
import re

import yaml

from .floating import BODY_KEYS, FLOATING, check_floating
from .mesh import MeshEntry, TerrainEntry, check_closed
from .models import DIFFUSION, VISCOSITY, WALLS
from .motion import DAMPING_LIST, MOTION, check_motions, check_wavemaker_depth
from .open_boundaries import OPEN_BOUNDARY_LIST, check_open_boundaries
from ..geometry.particles import default_layers, smoothing_length
from ..geometry.shapes import make_shape
from .schema import (Axes, Box, CaseError, Choice, Faces, Flag, Grid, ListOf, Number, OneOf, Raw, Section, Text, Vector, _join)

FRAME_FIELDS = ("speed", "pressure", "vorticity")  # what can colour the frames (output/frames.py)

# ---------------------------------------------------------------------------- the schema
def _default_gravity(ctx):
    """[0, -9.81] in 2D, [0, 0, -9.81] in 3D"""
    return [0.0] * (ctx["dim"] - 1) + [-9.81]


FLUID = OneOf({"box": Box(doc="the lattice points min + (i + 1/2) dp inside the box"),
               "mesh": MeshEntry(doc="the inside of a closed surface, on the case's lattice "
                                     "domain.min + (i + 1/2) dp")},
              extra={"velocity": Vector(default=None, doc="initial velocity [m/s]; default at rest")},
              doc="water: particles on the dp lattice, at hydrostatic density below the top of the box")
BOUNDARY = OneOf(
    {"box": Box(doc="a solid block (an obstacle), filled with rows that span each side evenly (dp apart where "
                    "the side is a whole number of dp), so its faces are the box's"),
     "tank": Box(doc="walls around this box, outside it: the box is the inside of the tank (each wall's rows "
                     "span its side evenly, dp apart where the side is a whole number of dp, within dp/(2n) of "
                     "dp otherwise, n rows)"),
     "mesh": MeshEntry(doc="a solid from a closed surface: its shell of `layers` particles inside the "
                           "surface (or all of it with `solid`), on the case's lattice domain.min + (i + 1/2) dp"),
     "terrain": TerrainEntry(doc="the ground under a surface of heights on a grid: `layers` particles below "
                                 "it (normal to it), or down to the domain's floor with `solid`; water below it "
                                 "is taken away")},
    extra={"open": Faces(default=[], doc="tank faces left without a wall"),
           "layers": Number(None, low=1, integer=True,
                            doc="wall thickness in particles; default enough to cover 2h, which is also the "
                                "least under physics.boundary mdbc; a box with layers is hollow (its outer "
                                "layers only)"),
           "solid": Flag(False, doc="mesh, terrain: the whole solid, not its shell"),
           "flip": Flag(False, doc="an open mesh (a sheet): its layers on the side its normals face, "
                                   "not behind it")},
    doc="dynamic boundary particles: they hold the water; fixed, or moved by a prescribed `motion`")
GEOMETRY_ENTRY = Section({
    "fluid": Raw(default=None, values="a fluid shape (below)", then=FLUID, doc="this entry makes water"),
    "boundary": Raw(default=None, values="a boundary shape (below)", then=BOUNDARY,
                    doc="this entry makes a wall or a structure"),
    "floating": Raw(default=None, values="a floating shape (below)", then=FLOATING,
                    doc="this entry makes a rigid body that the water moves (with `density` or `mass`)"),
    "name": Text(default=None, doc="the body's name, for force gauges and outputs"),
    "motion": Raw(default=None, values="a motion, or a list of motions run one after another (below)",
                  then=MOTION, doc="a boundary body that moves as prescribed; default fixed"),
    **BODY_KEYS,
}, doc="each entry holds one of `fluid`, `boundary` or `floating`; fluid inside a solid is removed")
ROLES = ("fluid", "boundary", "floating")  # the keys of a geometry entry that make its particles
GAUGE = Section({
    "type": Choice(["front", "pressure", "velocity", "height", "force"],
                   doc="front: largest x of the fluid; pressure, velocity: kernel-interpolated (Shepard) "
                       "at a point; height: the free surface (fluid fraction 0.5) along a vertical line; "
                       "force: the fluid's force on a boundary body"),
    "name": Text(doc="the column name in gauges.csv (vector gauges add _x, _y, _z)"),
    "at": Raw(default=None, values="a list of dim numbers; for height, dim - 1 (the line's x, or x and y)",
              doc="where a pressure, velocity or height gauge measures"),
    "wall_normal": Raw(default=None, values="a list of dim numbers",
                       doc="a sensor on a wall: `at` lies on the wall face; this normal points into the "
                           "fluid (pressure and velocity gauges). Under DBC the probe sits 1.5 h along it; "
                           "under mDBC a pressure sensor reads the face itself"),
    "body": Text(default=None, doc="the name of the boundary body a force gauge measures"),
    "measure": Choice(["surface", "volume"], default="surface",
                      doc="what a height gauge reads: surface, the highest point where the fluid fraction "
                          "passes 0.5 (as DualSPHysics' swl gauges: a film one particle thick reads as dry); "
                          "volume, the water's volume per unit area above the line's foot, the fluid fraction "
                          "integrated along the line (a film of any thickness reads its thickness)"),
}, doc="measurements written to gauges.csv every time.gauge_every")

SCHEMA = Section({
    "name": Text(default=None, doc="the case's name; default the file name without .yaml"),
    "dim": Raw(values="`2`, `3`", doc="the number of space dimensions; every vector has dim entries"),
    "dp": Number(low=0, low_open=True, doc="initial particle spacing [m]"),
    "domain": Section({
        "min": Vector(doc="lower corner [m]"),
        "max": Vector(doc="upper corner [m]"),
        "periodic": Axes(default=[], doc="axes along which the domain wraps around (length a whole "
                                         "number of dp, at least 3 kernel supports)"),
    }, doc="the region the fluid may occupy: a fluid particle leaving it is excluded"),
    "physics": Section({
        "gravity": Vector(default=_default_gravity, doc="[m/s^2]"),
        "rho0": Number(1000.0, low=0, low_open=True, doc="reference density [kg/m^3]"),
        "gamma": Number(7.0, low=1, doc="exponent of the Tait equation of state"),
        "coefsound": Number(20.0, low=0, low_open=True,
                            doc="c0 = coefsound sqrt(g H), H the still-water height"),
        "speed_of_sound": Number(None, low=0, low_open=True, doc="c0 [m/s] directly; default from coefsound"),
        "hswl": Number(None, low=0, low_open=True,
                       doc="still-water height H [m] for c0; default the fluid's vertical extent"),
        "coefh": Number(1.0, low=0.5, high=3.0, doc="h = coefh sqrt(dim) dp (kernel support 2h)"),
        "boundary": WALLS,
        "wall_velocity": Choice(["body", "no_slip", "free_slip"], "body",
                                doc="under mDBC, the velocity a wall particle shows the fluid: its body's, or "
                                    "from the fluid at its mirror node: no_slip (2 v_body - v_node: the water at "
                                    "the face moves with the wall) or free_slip (the node's velocity along the "
                                    "face, its normal part mirrored: no shear, no flow through the wall)"),
        "kernel": Choice(["wendland", "cubic"], "wendland",
                         doc="Wendland C2 (1995) or the cubic B-spline with Monaghan's (2000) tensile correction"),
        "viscosity": VISCOSITY,
        "density_diffusion": DIFFUSION,
    }, default={}, doc="the formulation; docs/formulation.md gives each equation"),
    "solver": Section({
        "integrator": Choice(["symplectic", "verlet"], "symplectic", doc="time integration"),
        "verlet_euler_every": Number(40, low=1, integer=True,
                                     doc="with verlet: an Euler step every so many steps"),
        "cfl": Number(0.2, low=0, high=1, low_open=True, doc="CFL number of the variable time step"),
        "dt": Number(None, low=0, low_open=True, doc="fixed time step [s]; default variable (CFL)"),
        "cell": Choice(["h", "2h"], "h", doc="neighbour-list cell size (h cells: fewer candidate pairs)"),
        "cell_order": Choice(["x", "id"], "x", doc="order inside a cell: by x then id (faster), or by id"),
        "pairs": Choice(["gather", "symmetric"], "gather",
                        doc="each particle gathers its pairs (bit-reproducible), or each pair once with atomics"),
        "neighbour_list": Choice(["cells", "verlet"], "cells",
                                 doc="walk the cell rows every step, or Verlet lists kept over steps"),
        "verlet": Section({
            "skin": Number(0.1, low=0, high=1, low_open=True, doc="list radius 2h (1 + skin)"),
            "rebuild_every": Number(0, low=0, integer=True,
                                    doc="rebuild every so many steps (classic); 0: when a particle "
                                        "has moved half the skin (improved)"),
        }, default={}, doc="Verlet lists (neighbour_list: verlet)"),
        "layout": Choice(["packed", "separate"], "packed",
                         doc="particle data in memory: (position, density) and (velocity, mass) "
                             "interleaved, or one array each"),
        "arch": Choice(["auto", "cpu", "cuda"], "auto",
                       doc="auto: CUDA when a CUDA device answers, else the CPU"),
        "threads": Number(0, low=0, integer=True, doc="CPU threads; 0 = all cores"),
        "block_dim": Number(0, low=0, high=1024, integer=True,
                            doc="CUDA threads per block of the interaction loops; 0 = Taichi's choice"),
        "precision": Choice(["f32", "f64"], "f32", doc="floating-point precision of the particle data"),
        "shifting": Section({
            "coef": Number(0.0, high=0, doc="A in dr = A h |v| dt grad C (Lind et al. 2012; "
                                           "DualSPHysics uses -2); 0: off"),
            "free_surface": Number(0.0, low=0, doc="no shifting where div r is below this "
                                                  "(1.5 in 2D, 2.75 in 3D); 0: no free surface"),
        }, default={}, doc="particle shifting"),
        "max_particles": Number(None, low=1, integer=True,
                                doc="particle slots with open_boundaries; default the initial particles and "
                                    "1.25 times what the inlets bring in by time.end (none leaving), at most "
                                    "what the domain holds"),
        "max_excluded": Number(0.05, low=0, high=1, doc="fraction of the fluid that may be excluded "
                                                       "before the run stops as unstable"),
    }, default={}, doc="numerical settings"),
    "time": Section({
        "end": Number(low=0, low_open=True, doc="simulated time to stop at [s]"),
        "output_every": Number(None, low=0, low_open=True,
                               doc="simulated time between outputs (VTK, HDF5, frames) [s]; default end/50"),
        "gauge_every": Number(None, low=0, low_open=True,
                              doc="simulated time between gauge rows [s]; default output_every"),
    }, doc="simulated time"),
    "geometry": ListOf(GEOMETRY_ENTRY, min_items=1, doc="the bodies of the case, fluid and boundary"),
    "gauges": ListOf(GAUGE, default=[], doc="measurements"),
    "damping": DAMPING_LIST,
    "open_boundaries": OPEN_BOUNDARY_LIST,
    "parallel": Section({
        "grid": Grid("auto", doc="boxes per axis of a multi-process run, their product the ranks "
                                 "([4, 2, 1]: 4 along x, 2 along y); auto: the grid whose cuts have "
                                 "the least area over the domain, each box at least the halo across"),
        "axis": Choice(["auto", "x", "y", "z"], "auto",
                       doc="cut the domain into slabs along this axis instead of a grid (with grid auto)"),
        "balance": Choice(["time", "count", "none"], "time",
                          doc="move the faces along each cut axis to equal PI time, equal particle counts, "
                              "or never"),
        "balance_every": Number(200, low=1, integer=True, doc="steps between rebalances"),
        "capacity": Number(2.0, low=1.0, doc="particle slots per rank, as a multiple of the most "
                                             "particles a rank holds at the start, its own and its "
                                             "ghosts (capped at twice all particles); past 85 % of "
                                             "them a rank makes the faces move to even out the particles"),
    }, default={}, doc="multi-process runs (MPI ranks)"),
    "output": Section({
        "dir": Text(default=None, doc="output folder; default out/<name>"),
        "vtk": Flag(True, doc="VTK files and a .pvd series (ParaView)"),
        "hdf5": Flag(True, doc="one HDF5 file of every output time (h5py)"),
        "frames": Flag(True, doc="PNG frames"),
        "frame_width": Number(800, low=64, high=8192, integer=True, doc="frame width in pixels"),
        "bodies": Flag(None, doc="bodies.csv: every boundary body's centre, velocity, rotation, force "
                                 "and torque at each gauge time; default on when a body moves"),
        "frame_field": Choice(FRAME_FIELDS, "speed",
                              doc="what colours the fluid in the frames (vorticity: the component "
                                  "normal to the view, on a blue-red scale)"),
        "frame_range": Raw(None, values="[low, high]",
                           doc="the frames' colour scale; default speed 0 to sqrt(2 g H), pressure 0 to "
                               "rho0 g H, vorticity -4 to 4 sqrt(2 g H) / H (H the still-water height)"),
        "plots": Flag(False, doc="at the end, figures of gauges.csv and bodies.csv in <dir>/plots "
                                 "(`taichisph plot`; needs matplotlib)"),
        "progress_every": Number(2.0, low=0, doc="seconds of wall time between progress lines; 0: none"),
        "checkpoint_every": Number(600.0, low=0, doc="seconds of wall time between checkpoints; 0: off"),
    }, default={}, doc="what a run writes"),
})

MAX_PARTICLES = 2 ** 31 - 1  # lattice nodes over the domain: particle slots are 32-bit (sph/verlet_lists.py)


# ---------------------------------------------------------------------------- loading
def apply_overrides(raw, overrides):
    """Set dotted keys ('physics.rho0', 'geometry.0.name') in a nested dict, in place; a list's
    index may also be written as the errors name it ('geometry[0].name')."""
    for dotted, value in (overrides or {}).items():
        keys = re.sub(r"\[(\d+)\]", r".\1", str(dotted)).split(".")
        node = raw
        for i, key in enumerate(keys):
            last = i == len(keys) - 1
            where = ".".join(keys[: i + 1])
            if isinstance(node, list):
                if not key.isdigit() or int(key) >= len(node):
                    raise CaseError(where, key, f"an index below {len(node)} into the list")
                key = int(key)
            elif not isinstance(node, dict):
                raise CaseError(".".join(keys[:i]), node, "a mapping to set a key in (override " + dotted + ")")
            if last:
                node[key] = value
            else:
                if isinstance(node, dict) and node.get(key) is None:
                    node[key] = {}
                node = node[key]
    return raw


def parse_override(text):
    """'key=value' from a command line; the value is read as YAML (numbers, lists, true/false)."""
    if "=" not in text:
        raise CaseError(text, text, "an override of the form key=value")
    key, value = text.split("=", 1)
    parsed = yaml.safe_load(value)
    if isinstance(parsed, str):  # YAML 1.1 reads 1e-3 (no dot) as text
        try:
            parsed = float(parsed)
        except ValueError:
            pass
    return key.strip(), parsed


def load_case(path, overrides=None):
    """Read a case file, apply `overrides` (dotted keys), validate it and return a `Case`."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"case file not found: {path}")
    with open(path) as f:
        try:
            raw = yaml.safe_load(f)
        except yaml.YAMLError as err:
            raise CaseError("<file>", path, f"valid YAML ({err})") from None
    if isinstance(raw, dict):
        raw.setdefault("name", os.path.splitext(os.path.basename(path))[0])
    return case_from_dict(raw, overrides, source=os.fspath(path))


def case_from_dict(raw, overrides=None, source="<dict>"):
    if not isinstance(raw, dict):
        raise CaseError("", raw, "a mapping of case keys")
    raw = apply_overrides(copy.deepcopy(raw), overrides)
    dim = raw.get("dim")
    if dim not in (2, 3) or isinstance(dim, bool):
        raise CaseError("dim", dim, "2 or 3")
    ctx = {"dim": dim, "case_dir": os.path.dirname(os.path.abspath(source)) if os.path.isfile(source) else "."}
    case = SCHEMA.check(raw, "", ctx)
    case.dim = dim
    ctx["origin"], ctx["default_layers"] = case.domain.min, default_layers(case)
    case.name = case.name or "case"
    case.source = source
    case.raw = raw
    case.geometry = [_check_geometry(entry, f"geometry[{i}]", ctx)
                     for i, entry in enumerate(case.geometry)]
    _check_gauges(case, ctx)
    _check_consistency(case)
    check_open_boundaries(case, 2 * smoothing_length(case), ctx["case_dir"])
    return case


def _check_geometry(entry, path, ctx):
    kinds = [k for k in ROLES if getattr(entry, k) is not None]
    if len(kinds) != 1:
        raise CaseError(path, {k: v for k, v in vars(entry).items() if v is not None},
                        "exactly one of the keys 'fluid', 'boundary' or 'floating'")
    kind = kinds[0]
    body = GEOMETRY_ENTRY.fields[kind].then.check(getattr(entry, kind), _join(path, kind), ctx)
    body.role, body.path = kind, path
    if getattr(body, "solid", False) and body.kind not in ("mesh", "terrain"):
        raise CaseError(_join(path, f"{kind}.solid"), True,
                        "solid only on a mesh or a terrain (a box is filled unless it has layers)")
    if getattr(body, "solid", False) and body.layers:
        raise CaseError(_join(path, f"{kind}.layers"), body.layers, f"no layers on a solid {body.kind} (it is filled)")
    if body.kind == "mesh":
        check_closed(body, path)
    if getattr(body, "flip", False) and (body.kind != "mesh" or not body.shape.open_edges or body.solid):
        raise CaseError(_join(path, f"{kind}.flip"), True, "flip only on an open mesh (a sheet) that is not solid")
    body.shape = make_shape(body, ctx["origin"], ctx["default_layers"])
    body.name = entry.name
    body.motion = []
    check_floating(entry, body, path, ctx)
    if entry.motion is not None:
        if kind != "boundary":
            raise CaseError(_join(path, "motion"), entry.motion,
                            f"no motion on a {kind} entry (boundary bodies move as prescribed)")
        body.motion = check_motions(entry.motion, _join(path, "motion"), ctx, ctx["case_dir"])
    if kind == "fluid" and body.kind == "tank":
        raise CaseError(_join(path, "fluid"), "tank", "a box (a tank is a boundary shape)")
    return body


def _check_gauges(case, ctx):
    seen = set()
    for i, gauge in enumerate(case.gauges):
        path = f"gauges[{i}]"
        if gauge.name in seen:
            raise CaseError(_join(path, "name"), gauge.name, "a gauge name not used before")
        seen.add(gauge.name)
        needs_point = gauge.type in ("pressure", "velocity", "height")
        if needs_point:
            offset = 1 if gauge.type == "height" else 0
            if gauge.at is None:
                raise CaseError(_join(path, "at"), None, f"a point for a {gauge.type} gauge")
            gauge.at = Vector(offset=offset).check(gauge.at, _join(path, "at"), ctx)
        elif gauge.at is not None:
            raise CaseError(_join(path, "at"), gauge.at, f"no 'at' for a {gauge.type} gauge")
        if gauge.wall_normal is not None:
            _check_wall_normal(gauge, _join(path, "wall_normal"), ctx)
        if gauge.measure != "surface" and gauge.type != "height":
            raise CaseError(_join(path, "measure"), gauge.measure, f"no 'measure' for a {gauge.type} gauge")
        if gauge.type == "force":
            bodies = sorted(g.name for g in case.geometry if g.name and g.role != "fluid")
            if gauge.body is None or gauge.body not in bodies:
                raise CaseError(_join(path, "body"), gauge.body,
                                "the name of a boundary or floating body: " + (", ".join(bodies) or "(none named)"))
        elif gauge.body is not None:
            raise CaseError(_join(path, "body"), gauge.body, f"no 'body' for a {gauge.type} gauge")


def _check_wall_normal(gauge, path, ctx):
    """A sensor on a wall: `at` on the wall face, `wall_normal` pointing into the fluid."""
    if gauge.type not in ("pressure", "velocity"):
        raise CaseError(path, gauge.wall_normal, f"no 'wall_normal' for a {gauge.type} gauge")
    normal = Vector().check(gauge.wall_normal, path, ctx)
    length = math.sqrt(sum(v * v for v in normal))
    if length == 0:
        raise CaseError(path, gauge.wall_normal, "a non-zero vector pointing from the wall into the fluid")
    gauge.wall_normal = [v / length for v in normal]


def _check_inside_domain(body, lo, hi):
    """A geometry entry's shape against the domain: the fluid and a floating body wholly inside
    (the run stops when a floating body leaves it), a boundary at least touching it (walls may
    stand outside the fluid's domain, and the ground extend past the part of it modelled)."""
    dim = len(lo)
    if body.role == "boundary":
        if any(body.shape.max[a] < lo[a] or body.shape.min[a] > hi[a] for a in range(dim)):
            key, value = ((f"boundary.{body.kind}.file", body.shape.file) if body.kind in ("mesh", "terrain")
                          else (f"boundary.{body.kind}", {"min": body.shape.min, "max": body.shape.max}))
            raise CaseError(_join(body.path, key), value,
                            f"a {body.kind} that reaches into the domain {lo} - {hi} (its bounding box is "
                            f"{body.shape.min} - {body.shape.max})")
        return
    if any(body.shape.min[a] < lo[a] or body.shape.max[a] > hi[a] for a in range(dim)):
        what = "mesh whose bounding box lies" if body.kind == "mesh" else body.kind
        raise CaseError(_join(body.path, f"{body.role}.{body.kind}"), {"min": body.shape.min, "max": body.shape.max},
                        f"a {body.role} {what} inside the domain {lo} - {hi}")


def _check_wall_layers(case):
    """Under walls that read the fluid at mirror nodes (mDBC) a wall thinner than the kernel's
    support 2h lets water through where it strikes: the water at the face finds no wall particles
    over the far part of its kernel, so nothing pushes it back there (the 3D dam break on a column
    with two layers lost 5 % of its water in 1 s at dp 0.02). Refuse it, naming the layers needed."""
    needed = default_layers(case)
    for body in case.geometry:
        layers = getattr(body, "layers", None)
        if layers is not None and layers < needed:
            support = 2 * smoothing_length(case)
            raise CaseError(_join(body.path, f"{body.role}.layers"), layers,
                            f"at least {needed} under physics.boundary {case.physics.boundary}: a wall must cover "
                            f"the kernel's support 2h = {support:.4g} m = {support / case.dp:.3g} dp behind its face "
                            "(or leave layers out for that default)")


def _check_consistency(case):
    readers = WALLS.those("mirror_nodes")
    case.physics.mirror_nodes = case.physics.boundary in readers  # derived: the geometry places them
    if case.physics.wall_velocity != "body" and not case.physics.mirror_nodes:
        raise CaseError("physics.wall_velocity", case.physics.wall_velocity,
                        f"body unless physics.boundary is {' or '.join(readers)} (the velocity comes from the "
                        "mirror nodes)")
    if case.physics.mirror_nodes:
        _check_wall_layers(case)
    lo, hi = case.domain.min, case.domain.max
    for axis, (l, h) in enumerate(zip(lo, hi)):
        if h <= l:
            raise CaseError("domain.max", hi, f"max > min on every axis (axis {axis}: {h} <= {l})")
    for name in case.domain.periodic:
        a = "xyz".index(name)
        cells = (hi[a] - lo[a]) / case.dp
        if abs(cells - round(cells)) > 1e-6 * cells:
            raise CaseError("domain.periodic", case.domain.periodic,
                            f"periodic axes whose length is a whole number of dp ({name}: "
                            f"{hi[a] - lo[a]:g} m is {cells:.4f} dp)")
        support = 2 * case.physics.coefh * math.sqrt(case.dim) * case.dp
        if hi[a] - lo[a] < 3 * support:
            raise CaseError("domain.periodic", case.domain.periodic,
                            f"periodic axes at least 3 kernel supports long ({name}: {hi[a] - lo[a]:g} m "
                            f"< {3 * support:g} m)")
    for body in case.geometry:
        _check_inside_domain(body, lo, hi)
    if case.parallel.axis != "auto" and "xyz".index(case.parallel.axis) >= case.dim:
        raise CaseError("parallel.axis", case.parallel.axis, f"auto or an axis of a {case.dim}D case")
    if case.parallel.axis != "auto" and case.parallel.grid != "auto":
        raise CaseError("parallel.axis", case.parallel.axis, f"auto when parallel.grid is given "
                        f"({case.parallel.grid})")
    moving = [b for b in case.geometry if b.motion]
    fluids = [b for b in case.geometry if b.role == "fluid"]
    for body in moving:
        check_wavemaker_depth(body, fluids, case.dp)
    absorbing = [m for b in moving for m in b.motion if m.absorb]
    if len(absorbing) > 1:
        raise CaseError(_join(absorbing[1].path, "absorb"), True, "one absorbing piston per case (the first is "
                                                                  f"{absorbing[0].path})")
    scale = case.output.frame_range
    if scale is not None and not (isinstance(scale, list) and len(scale) == 2
                                  and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in scale)
                                  and scale[0] < scale[1]):
        raise CaseError("output.frame_range", scale, "[low, high] with low < high")
    for k, zone in enumerate(case.damping):
        if zone.to == getattr(zone, "from"):
            raise CaseError(f"damping[{k}].to", zone.to, "a point other than 'from'")
    if not any(b.role == "fluid" for b in case.geometry):
        raise CaseError("geometry", "no fluid", "at least one fluid entry")
    g = math.sqrt(sum(x * x for x in case.physics.gravity))
    if case.physics.speed_of_sound is None and g == 0:
        raise CaseError("physics.speed_of_sound", None, "a value when gravity is zero (c0 = coefsound*sqrt(g H) is 0)")
    estimate = math.prod((h - l) / case.dp for l, h in zip(lo, hi))  # no dp ** dim: it can overflow
    if estimate > MAX_PARTICLES:
        raise CaseError("dp", case.dp, f"a spacing that gives fewer than {MAX_PARTICLES:.0e} particles "
                                       f"in the domain (this gives about {estimate:.2e})")
    t = case.time
    t.output_every = t.output_every or t.end / 50
    t.gauge_every = t.gauge_every or t.output_every
    case.output.dir = case.output.dir or os.path.join("out", case.name)
