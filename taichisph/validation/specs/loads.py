"""Validation of the exact loads in still water (cases/validation/static_loads2d.yaml, 3d): the
thrust on a tank's wall, a submerged box's buoyancy as its force gauge reads it, as the pressure
sensors on its faces integrate to, and as a floating body held in place feels it, and a free box's
Archimedes draft, placed and dropped; under both wall models."""
import numpy as np

from ...geometry.particles import smoothing_length
from ..spec import Run, Spec, body_table, gauge_table

SHORT_LENGTH = 1.2  # m: the 3D test tier's tank, 0.24 m (6 dp) past the held box
LIFT = 0.04  # m: the dropped box's height above its draft (a whole number of dp at 0.04 and finer)
SENSOR_SPACING = 0.04  # m: one face sensor at the middle of every SENSOR_SPACING along the box's faces


def with_face_sensors(raw):
    """`raw` with pressure sensors on the bottom and top faces of its entry named "box" (over a
    grid in 3D): B<k> under it, T<k> on top."""
    box = next(e for e in raw["geometry"] if e.get("name") == "box")["boundary"]["box"]
    lo, hi = np.asarray(box["min"], float), np.asarray(box["max"], float)
    dim = len(lo)
    axes = [np.arange(lo[a] + SENSOR_SPACING / 2, hi[a], SENSOR_SPACING) for a in range(dim - 1)]
    points = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    up = [0.0] * (dim - 1) + [1.0]
    sensors = []
    for k, p in enumerate(points):
        plan = [float(x) for x in p]
        sensors.append({"type": "pressure", "name": f"B{k}", "at": plan + [float(lo[-1])], "wall_normal": [-u for u in up]})
        sensors.append({"type": "pressure", "name": f"T{k}", "at": plan + [float(hi[-1])], "wall_normal": up})
    return {**raw, "gauges": raw["gauges"] + sensors}


def loads_runs(dps, starts=("placed", "dropped")):
    """At each dp, under each wall model: the light box placed at its draft (to 1 s) and dropped
    (to 3 s, for its heave to die away); the face sensors in every run."""
    return [Run(f"{boundary}_{start}_dp{dp:g}",
                {"dp": dp, "physics.boundary": boundary, "time.end": 1.0 if start == "placed" else 3.0},
                {"boundary": boundary, "start": start}, edit=lift_light_box if start == "dropped" else with_face_sensors)
            for dp in dps for boundary in ("dbc", "mdbc") for start in starts]


def lift_light_box(raw):
    """The light box let go LIFT above its draft (and the face sensors, as in every run)."""
    def lifted(e):
        box = e["floating"]["box"]
        moved = {"min": box["min"][:-1] + [box["min"][-1] + LIFT], "max": box["max"][:-1] + [box["max"][-1] + LIFT]}
        return {**e, "floating": {**e["floating"], "box": moved}}
    geometry = [lifted(e) if e.get("name") == "light" else e for e in raw["geometry"]]
    return with_face_sensors({**raw, "geometry": geometry})


def short_tank(raw):
    """The 3D test tier's case: the tank and its water to x = SHORT_LENGTH, without the light box
    (at dp 0.04 its 0.12 m draft is 3 dp, shorter than the support, and not judged), with the face
    sensors: some 30 % fewer particles than the whole tank."""
    shapes = {"tank": ("boundary", "tank"), "water": ("fluid", "box")}  # entry name -> (role, shape)

    def cut(e):
        if e.get("name") not in shapes:
            return e
        role, kind = shapes[e["name"]]
        shape = e[role][kind]
        return {**e, role: {**e[role], kind: {**shape, "max": [SHORT_LENGTH] + shape["max"][1:]}}}
    tank_end = next(e for e in raw["geometry"] if e.get("name") == "tank")["boundary"]["tank"]["max"][0]
    domain = {**raw["domain"], "max": [raw["domain"]["max"][0] - tank_end + SHORT_LENGTH] + raw["domain"]["max"][1:]}
    geometry = [cut(e) for e in raw["geometry"] if e.get("name") != "light"]
    return with_face_sensors({**raw, "geometry": geometry, "domain": domain})


def extent(shape):
    return np.asarray(shape.max, float) - np.asarray(shape.min, float)


def loads_measure(report, run, case, sim):
    sim.run()
    dim, dp = case.dim, case.dp
    shapes = {g.name: g.shape for g in case.geometry}
    index = {g.name: k for k, g in enumerate(case.geometry)}
    plan = extent(shapes["tank"])[:-1]  # the water's plan
    area, width = float(np.prod(plan)), float(np.prod(plan[1:]))  # width: across the wall (1 in 2D)
    volume = float(np.prod(extent(shapes["box"])))
    has_light = "light" in index  # the 3D test tier's short tank has none
    light = sim.solver.floating.properties[index["light"]][0] / case.physics.rho0 if has_light else 0.0  # M / rho0
    depth = (sim.solver.n_fluid0 * dp ** dim + 2 * volume + light) / area  # the fixed and the held box too
    data, bodies = gauge_table(case), body_table(case)
    late, late_bodies = data["time"] >= case.time.end - 0.5, bodies["time"] >= case.time.end - 0.5
    up = "xyz"[dim - 1]
    label = f"{'mDBC' if run.params['boundary'] == 'mdbc' else 'DBC'}, {run.params['start']}, dp = {dp:g}"
    rho_g = case.physics.rho0 * abs(case.physics.gravity[-1])
    thrust, expected = float(data["F_wall_x"][late].mean()), -rho_g * depth ** 2 / 2 * width
    report.row(f"thrust on the wall [N], {label}", thrust, expected, abs(thrust / expected - 1), key="thrust")
    buoyancy, weight = float(data[f"F_box_{up}"][late].mean()), rho_g * volume
    report.row(f"buoyancy of the fixed box [N], {label}", buoyancy, weight, abs(buoyancy / weight - 1), key="buoyancy")
    held = float(bodies[f"held_F{up}"][late_bodies].mean())
    report.row(f"load the held floating box feels [N], {label}", held, buoyancy, abs(held / buoyancy - 1), key="held")
    n = sum(1 for g in case.gauges if g.name.startswith("B"))
    cell = float(np.prod(extent(shapes["box"])[:-1])) / n  # each sensor's share of a face
    faces = sum(float(data[f"B{k}"][late].mean() - data[f"T{k}"][late].mean()) for k in range(n)) * cell
    mdbc = run.params["boundary"] == "mdbc"
    report.row(f"the face sensors' pressure integrated over the box [N], {label}", faces, buoyancy,
               abs(faces / buoyancy - 1), key="face integral" if mdbc else None)
    t = data["time"]
    report.curve(f"thrust, {label}", t, data["F_wall_x"] / expected, panel=0)
    report.curve(f"buoyancy, {label}", t, data[f"F_box_{up}"] / weight, "--", panel=0)
    if has_light:
        draft_expected = light / float(np.prod(extent(shapes["light"])[:-1]))
        half = extent(shapes["light"])[-1] / 2
        draft = float((depth - (bodies[f"light_{up}"][late_bodies] - half)).mean())  # the level less the bottom face
        spans = draft_expected >= 2 * smoothing_length(case)  # the water under the box clear of the surface's reach
        report.row(f"draft of the light box [m], {label}", draft, draft_expected, abs(draft / draft_expected - 1),
                   key="draft" if spans else None)
        report.curve(label, bodies["time"], (depth - (bodies[f"light_{up}"] - half)) / draft_expected, panel=1)
    report.row(f"water excluded, {label}", float(sim.excluded), 0.0, sim.excluded / sim.solver.n_fluid0,
               key="excluded")


DEFINITION = ("mean over the last 0.5 s of each run; depth: the water's volume, with the fixed and held boxes' "
              "volumes and the light box's M / rho0, over the tank's plan; thrust: the force on the wall body "
              "(x < 0, its corner under the floor's face included) against rho0 g d^2 / 2 per unit width; "
              "buoyancy: the fixed box's force gauge against rho0 g V; held: the load a floating box locked in place "
              "reports (bodies.csv), against the force gauge of the same box fixed; face integral: the sensors on "
              "the fixed box's bottom and top faces (one per 4 cm) integrated, against its force gauge (judged "
              "under mDBC only: under DBC a sensor reads the water 1.5 h off the face); draft: the level less the "
              "light box's bottom face, against Archimedes' M / (rho0 A), judged where the draft spans the kernel's "
              "support 2h (in 3D at dp 0.04 the 0.12 m draft is 3 dp, 2h 3.46 dp); placed: let go at that draft; dropped: "
              f"let go {100 * LIFT:g} cm higher; excluded: fluid particles lost through a wall, of the water's")


def loads_begin(report, tier):
    report.panel("t [s]", "load / exact", "the wall's thrust and the fixed box's buoyancy", ylim=(0.9, 1.1))
    report.panel("t [s]", "draft / Archimedes'", "the light box's draft", ylim=(0.8, 1.2))


STATIC_LOADS2D = Spec(
    name="static_loads2d", title="Loads in still water, 2D (cases/validation/static_loads2d.yaml)",
    definition=DEFINITION, case="validation/static_loads2d.yaml", measure=loads_measure, begin=loads_begin,
    tiers={"test": loads_runs((0.04,), ("placed",)), "quick": loads_runs((0.04, 0.02)),
           "full": loads_runs((0.02, 0.01))},
    # 2 %: the bar for the loads an engineer sizes a structure by; none of the water may leave
    tolerance={"thrust": 0.02, "buoyancy": 0.02, "held": 0.02, "face integral": 0.02, "draft": 0.02,
               "excluded": 0.001})


STATIC_LOADS3D = Spec(
    name="static_loads3d", title="Loads in still water, 3D (cases/validation/static_loads3d.yaml)",
    definition=DEFINITION.replace("rho0 g d^2 / 2 per unit width", "rho0 g d^2 W / 2 over its width W"),
    case="validation/static_loads3d.yaml", measure=loads_measure, begin=loads_begin,
    # the test tier runs mDBC only, in the short tank (short_tank): its 3D mirror nodes and 4 x 4
    # systems are 3D's own, while DBC's pair terms are those static_loads2d tests in 2D (in 3D at
    # dp 0.04 they hold within 0.6 %, docs/loads.md; the quick tier judges them)
    # and to 0.6 s, the last 0.5 s measured (over 0.1-0.6 s the thrust is 1.54 % high and the face
    # integral 1.04 %, the start's settling in the window; over 0.3-0.8 s 1.67 % and within 0.35 %,
    # over 0.5-1.0 s the thrust 1.78 %: it creeps up some 0.1 % in 0.2 s; buoyancy and held within
    # 0.35 % over each)
    tiers={"test": [Run("mdbc_placed_dp0.04_short", {"dp": 0.04, "physics.boundary": "mdbc", "time.end": 0.6},
                        {"boundary": "mdbc", "start": "placed"}, edit=short_tank)],
           "quick": loads_runs((0.04,)),
           "full": loads_runs((0.04, 0.02))},
    tolerance=STATIC_LOADS2D.tolerance)
