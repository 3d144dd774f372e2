"""Validation of floating bodies in 2D: a box's draft in still water (placed and dropped) and a
neutral box that stays put, a box's heave decay in open water against linear potential theory,
and a free box in regular waves."""
import math

import numpy as np

from ...theory import waves
from .. import radiation
from ..measures import heave_measures
from ..spec import Run, Spec, body_table, gauge_table

# the 0.3 m x 0.2 m box of density 500 of the floating cases in 0.4 m of water: half-width, draft, depth
LIGHT_BOX = (0.15, 0.1, 0.4)


def still_level(case, sim):
    """The still-water level of a tank (geometry entry 0) holding the run's water and floating
    bodies: the water's area and the bodies' displaced area M / rho0 over the tank's width."""
    tank = case.geometry[0].shape
    displaced = sum(props[0] for props in sim.solver.floating.properties.values()) / case.physics.rho0
    return (sim.solver.n_fluid0 * case.dp ** 2 + displaced) / (tank.max[0] - tank.min[0])


def still_run(dp, start, end=None):
    """The light box let go at its draft ("placed", to 1.5 s) or 2.5 cm higher ("dropped", to 4 s)."""
    lift = 0.025 if start == "dropped" else 0.0  # a whole number of dp: no gap under the box
    end = end or (4.0 if start == "dropped" else 1.5)
    return Run(f"{start}_dp{dp:g}", {"dp": dp, "time.end": end,
                                     "geometry.2.floating.box": {"min": [0.3, 0.3 + lift], "max": [0.6, 0.5 + lift]}},
               {"start": start})


def still_measure(report, run, case, sim):
    start, draft = run.params["start"], LIGHT_BOX[1]
    sim.run()
    rows = body_table(case)
    t = rows["time"]
    level = still_level(case, sim)
    late = t >= case.time.end - 0.5
    drafts = level - (rows["light_y"] - draft)  # the still-water level less the bottom of the box
    measured = float(drafts[late].mean())
    res = f"{start}, dp = {case.dp:g}"
    report.row(f"draft [m], {res}", measured, draft, abs(measured / draft - 1), key="draft")
    if start == "placed":
        report.row(f"draft, largest departure over the run [m], {res}", float(drafts[np.argmax(np.abs(drafts - draft))]),
                   draft, float(np.abs(drafts / draft - 1).max()), key="placed draft")
        rise = float(np.abs(rows["neutral_y"] - 0.15).max())
        report.row(f"rise of the neutral box [m], dp = {case.dp:g}", rise, None, rise / draft, key="neutral rise")
        for body, x in (("light", 0.45), ("neutral", 1.05)):
            drift = float(np.abs(rows[f"{body}_x"] - x).max())
            report.row(f"sideways drift of the {body} box [m], dp = {case.dp:g}", drift, None, drift / draft,
                       key="drift")
            roll = float(np.abs(rows[f"{body}_angle"]).max())
            report.row(f"roll of the {body} box [rad], dp = {case.dp:g}", roll, None, roll, key="roll")
    report.curve(res, t, rows["light_y"] - level)


FLOATING_STILL2D = Spec(
    name="floating_still2d", title="Floating boxes in still water (cases/validation/floating_still2d.yaml)",
    definition="draft: the still-water level (the water's volume and the displaced volume M / rho0 over the "
               "tank's width) less the bottom of the density-500 box, mean over the last 0.5 s, against "
               "Archimedes' 0.1 m; placed: let go at that draft (and its largest departure from it over the run); "
               "dropped: let go 2.5 cm higher, after it has heaved for 4 s; rise: the largest displacement of the "
               "density-1000 box held under water, and drift: the largest sideways displacement of either box, "
               "each over the light box's draft; roll: the largest angle of either box [rad] (the heave itself: "
               "heave_decay2d, in open water)",
    case="validation/floating_still2d.yaml", measure=still_measure,
    begin=lambda report, tier: report.panel("t [s]", "centre of the light box - still-water level [m]", "heave"),
    tiers={"test": [still_run(0.025, "placed", end=1.0)],
           "quick": [still_run(0.025, start) for start in ("placed", "dropped")],
           "full": [still_run(dp, start) for dp in (0.025, 0.0125, 0.00625) for start in ("placed", "dropped")]},
    # the placed box holds its draft to 2 % and the neutral one rises less than 1 mm (1 % of the draft);
    # neither drifts 1 mm nor rolls 1e-3 rad (the light box is stable: beam 0.3 m, metacentric height
    # 0.025 m); what moves them at all is the dynamic boundary's gap between water and body (a fraction
    # of dp). The dropped box's mean draft to 2 % too.
    tolerance={"draft": 0.02, "placed draft": 0.02, "neutral rise": 0.01, "drift": 0.01, "roll": 1e-3})


HEAVE_SPELLING = {"dbc": "DBC", "mdbc": "mDBC", "mdbc_high": "mDBC, let go twice as high"}
HEAVE_HIGH = {"geometry.2.floating.box": {"min": [-0.15, 0.35], "max": [0.15, 0.55]}}  # 4.8 cm above


def heave_runs(dps):
    return [Run(f"{boundary}_dp{dp:g}", {"dp": dp, "physics.boundary": boundary[:4],
                                         **(HEAVE_HIGH if boundary == "mdbc_high" else {})},
                {"label": HEAVE_SPELLING[boundary]}) for dp in dps for boundary in HEAVE_SPELLING]


def heave_begin(report, tier):
    report.panel("t [s]", "centre of the box - still-water level [m]", "heave after release")
    report.memo["theories"] = {}


def heave_measure(report, run, case, sim):
    sim.run()
    rows = body_table(case)
    t, x = rows["time"], rows["box_y"] - still_level(case, sim)
    theory_t = np.arange(0.0, t[-1], 0.002)
    theory = radiation.heave_decay(theory_t, x[0], *LIGHT_BOX)  # linear: the same decay at any height
    measured, expected = heave_measures(t, x), heave_measures(theory_t, theory)
    label = f"{run.params['label']}, dp = {case.dp:g}"
    for key, name in (("period", "period [s]"), ("second", "second swing / first"), ("third", "third swing / second")):
        report.row(f"{name}, {label}", measured[key], expected[key], abs(measured[key] / expected[key] - 1))
    report.curve(f"taichisph, {label}", t, x)
    report.memo["theories"][f"linear potential theory, let go {100 * x[0]:.1f} cm above"] = (theory_t, theory)


def heave_end(report):
    for label, (theory_t, theory) in report.memo["theories"].items():
        report.curve(label, theory_t, theory, "--")


HEAVE_DECAY2D = Spec(
    name="heave_decay2d", title="A box's heave decay in open water (cases/validation/heave_decay2d.yaml)",
    definition="the box let go from rest 2.4 cm above its floating position; period: the time of its first "
               "crest after release; swings: release to first trough, to first crest, to second trough, "
               "each against the one before (the decay per half period); with dynamic boundaries (DBC) and "
               "modified ones (mDBC) on the tank and the box, and with mDBC let go 4.8 cm above (release / draft "
               "0.48, the heave amplitude of floating_box2d's box in its waves); against linear potential theory "
               "(taichisph/validation/radiation.py: added mass and damping by matched eigenfunctions, Cummins' "
               "equation in time) from the same height above the still-water level, which leaves out the "
               "water's viscosity, the flow's separation at the box's corners and the motion's "
               "nonlinearity (release height / draft = 0.24 and 0.48)",
    case="validation/heave_decay2d.yaml", measure=heave_measure, begin=heave_begin, end=heave_end,
    tiers={"quick": heave_runs((0.025,)), "full": heave_runs((0.025, 0.0125))})


BOX_WAVE = (1.2, 0.1)  # cases/floating_box2d.yaml's paddle: period [s], target height [m]
BOX_WINDOW = (5.0, 8.0)  # full waves at the box, before its reflection comes back from the paddle


def empty_flume(raw):
    """cases/floating_box2d.yaml without its box, with a height gauge where the box's centre would be
    (the incident wave, as a laboratory calibrates it)."""
    box = next(entry for entry in raw["geometry"] if "floating" in entry)["floating"]["box"]
    return {**raw, "geometry": [entry for entry in raw["geometry"] if "floating" not in entry],
            "gauges": [{"type": "height", "name": "H_box", "at": [0.5 * (box["min"][0] + box["max"][0])]}]}


def box_runs(dps, boundaries=("dbc", "mdbc"), height=BOX_WAVE[1]):
    """At each dp, for each wall model: the flume without the box, then with it; the paddle's
    waves `height` high."""
    runs = []
    small = height != BOX_WAVE[1]
    for dp in dps:
        for boundary in boundaries:
            common = {"dp": dp, "time.end": BOX_WINDOW[1], "physics.boundary": boundary,
                      **({"geometry.2.motion.wave_height": height} if small else {})}
            label = {"label": f"{'mDBC' if boundary == 'mdbc' else 'DBC'}, " + (f"H = {height:g} m, " if small else "")
                     + f"dp = {dp:g}", "height": height}
            folder = f"{boundary}_H{height:g}_dp{dp:g}" if small else f"{boundary}_dp{dp:g}"
            runs += [Run(f"empty_{folder}", common, {**label, "empty": True}, edit=empty_flume),
                     Run(folder, common, {**label, "empty": False})]
    return runs


def box_measure(report, run, case, sim):
    period, target = BOX_WAVE[0], run.params["height"]
    omega = 2 * math.pi / period
    label = run.params["label"]
    sim.run()
    if run.params["empty"]:
        data = gauge_table(case)
        w = data["time"] >= BOX_WINDOW[0]
        t, eta = data["time"][w], data["H_box"][w] - case.physics.hswl
        height = float(waves.wave_heights(t, eta).mean())
        incident = float(waves.harmonic_amplitudes(t, eta, omega, 3)[0])
        report.row(f"incident wave height at the box [m], {label}", height, target, abs(height / target - 1))
        report.row(f"incident first-harmonic height [m], {label}", 2 * incident, target,
                   abs(2 * incident / target - 1))
        report.memo["incident"] = incident  # the box's run, next, responds to it
        return
    rows = body_table(case)
    w = rows["time"] >= BOX_WINDOW[0]
    t = rows["time"][w]
    first = lambda x: float(waves.harmonic_amplitudes(t, x, omega, 3)[0])  # noqa: E731
    heave, expected = first(rows["box_y"][w]), radiation.heave_response(omega, *LIGHT_BOX) * report.memo["incident"]
    report.row(f"heave amplitude [m], {label}", heave, expected, abs(heave / expected - 1), key="heave")
    surge = rows["box_x"][w] - np.polyval(np.polyfit(t, rows["box_x"][w], 1), t)
    report.row(f"surge amplitude [m], {label}", first(surge))
    report.row(f"surge drift at the end [m], {label}", float(rows["box_x"][-1] - rows["box_x"][0]))
    report.row(f"roll amplitude [rad], {label}", first(rows["box_angle"][w]))
    for column, motion in (("box_y", "heave"), ("box_x", "surge"), ("box_angle", "roll")):
        report.curve(f"{motion}, {label}", rows["time"], rows[column] - rows[column][0])


FLOATING_BOX2D = Spec(
    name="floating_box2d", title="A free box in regular waves (cases/floating_box2d.yaml, the set-up of Ren et al. 2015)",
    definition=f"over t = {BOX_WINDOW[0]:g} - {BOX_WINDOW[1]:g} s (full waves at the box, before its reflection "
               "returns from the paddle); incident wave: the same flume without the box, with the same "
               "boundaries, at the box's centre (x = 2.49 m): the mean height of its whole waves (zero "
               "up-crossings) and twice its first harmonic's amplitude (least squares with the second and "
               "third); the box's heave, surge (less its drift, a straight line) and roll: their first "
               "harmonic's amplitude, the heave against linear potential theory's response to the incident "
               "first harmonic (taichisph/validation/radiation.py: added mass, damping and, by Haskind's "
               "relation, the exciting force of the box at its draft; "
               f"{radiation.heave_response(2 * math.pi / BOX_WAVE[0], *LIGHT_BOX):.3f} of the wave's amplitude at "
               f"T = {BOX_WAVE[0]:g} s), which leaves out the wave's steepness (H / L = 0.05) and the box's large "
               "motion; drift: the surge displacement at the end; with dynamic (DBC) and modified (mDBC) "
               "boundaries; no measurement shipped (Ren et al. 2015, \"Nonlinear simulations of wave-induced "
               "motions of a freely floating body using WCSPH method\", Applied Ocean Research 50, plot theirs)",
    case="floating_box2d.yaml", measure=box_measure,
    begin=lambda report, tier: report.panel("t [s]", "[m] or [rad]", "the box's motion"),
    tiers={"quick": box_runs((0.02,)), "full": box_runs((0.02, 0.01))})


SMALL_WAVE = 0.04  # m: H / L = 0.021 at T = 1.2 s, where linear theory holds


FLOATING_BOX_SMALL2D = Spec(
    name="floating_box_small2d",
    title=f"The free box in small waves (cases/floating_box2d.yaml, H = {SMALL_WAVE:g} m, H / L = 0.02)",
    definition=FLOATING_BOX2D.definition.replace("(H / L = 0.05)", "(H / L = 0.021)").replace(
        "with dynamic (DBC) and modified (mDBC) boundaries", "with modified boundaries (mDBC)"),
    case="floating_box2d.yaml", measure=box_measure, begin=FLOATING_BOX2D.begin,
    # reported, not judged: the bar (the heave within 10 % of linear theory's response) needs
    # H / dp >= 2 and 8 s of two runs, more than the test suite's budget holds
    tiers={"quick": box_runs((0.02,), ("mdbc",), SMALL_WAVE), "full": box_runs((0.02, 0.01), ("mdbc",), SMALL_WAVE)})
