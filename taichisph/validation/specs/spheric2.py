"""Validation against SPHERIC test 2 (Kleefsman et al. 2005): the 3D dam break with a box (arrivals,
heights, the box's pressures and load), its column released in a 2D section of the tank, and the
convergence study of its front with dp."""
import numpy as np

from ..measures import (SPHERIC2_ARRIVALS, SPHERIC2_DRAWDOWN, SPHERIC2_FACE, SPHERIC2_IMPULSE, SPHERIC2_LOAD_WINDOW,
                        pressure_impulse, record_means, spheric2_arrivals, spheric2_experiment, spheric2_measures)
from ..spec import Run, Spec, gauge_table

MDBC = {"physics.boundary": "mdbc", "physics.wall_velocity": "free_slip", "geometry.1.boundary.layers": 4}
STUDY = {  # label -> (folder, the settings the convergence study compares, as overrides of the case)
    "DBC, alpha 0.1": ("dbc_alpha0.1", {"physics.boundary": "dbc", "physics.wall_velocity": "body",
                                        "physics.viscosity.alpha": 0.1, "geometry.1.boundary.layers": 2}),
    "mDBC free-slip, alpha 0.01 (the case)": ("mdbc4_free_slip_alpha0.01", {**MDBC, "physics.viscosity.alpha": 0.01}),
    "mDBC free-slip, laminar + SPS": ("mdbc4_free_slip_sps", {**MDBC, "physics.viscosity.type": "laminar_sps"}),
}
STUDY_DPS = (0.05, 0.04, 0.03, 0.02)
STUDY_END = 1.0  # s: the front has reached every gauge, and the heights' window 0.3-1.0 s is whole
GAUGES_FILE = "spheric2_gauges.csv"

DEFINITION = ("Against the experiment (taichisph/data/kleefsman2005_spheric2.csv, MARIN's record as "
              "SPHERIC distributes it, its 1 kHz samples in 5 ms means; the run's gauges, sampled at "
              "1 kHz, are averaged over the same bins before every measure). arrival: first t where H "
              "exceeds 0.02 m; impact: first t where P exceeds 2 kPa; by volume: the same from the water's "
              "volume per unit area over the gauge's line (H1_volume-H4_volume, which see a film one particle "
              "thick); drawdown: first t where the reservoir's water at H4 (x = 2.638 m) stands 3 cm "
              "below its first sample, a clock far from the front; height: the largest "
              "|H - H_measured| over t = 0.3-1.0 s, over the column's depth 0.55 m (the issue's "
              "criterion: 10 %); P1-P4 (the sensors on the face towards the water) averaged over "
              "{0:g}-{1:g} s, and the force's mean over the same window against the record's P1-P4 "
              "averaged and spread over that face, {2:g} x {3:g} m (the water round the box's back "
              "and top adds to the run's force); pressure impulse: the integral of P over the {4:g} s from its first "
              "sample above {5:g} kPa, the impact's load on a structure whatever how sharp its peak (Cooker & "
              "Peregrine 1995).").format(*SPHERIC2_LOAD_WINDOW, *SPHERIC2_FACE, SPHERIC2_IMPULSE[1],
                                         SPHERIC2_IMPULSE[0] / 1000)


def arrival_rows(report, m, measured, label=""):
    """The arrival, impact and drawdown rows of one run's measures `m` (spheric2_arrivals; those
    it has) against the record's `measured`, each row's name ending in `label`."""
    for name, _ in SPHERIC2_ARRIVALS:
        for key, how in ((f"{name} arrival", ""), (f"{name} arrival (volume)", ", by volume")):
            if key in m:
                expected = measured[f"{name} arrival"]
                report.row(f"{name}: {'arrival' if name[0] == 'H' else 'impact'}{how} [s]{label}", m[key], expected,
                           None if m[key] is None else abs(m[key] / expected - 1))
    drawdown_rows(report, m, measured, label)


def drawdown_rows(report, m, measured, label=""):
    """The drawdown rows of one run's measures `m` (spheric2_arrivals) against the record's."""
    name = SPHERIC2_DRAWDOWN[0]
    reference = measured[f"{name} drawdown"]
    for key, how in ((f"{name} drawdown", ""), (f"{name} drawdown (volume)", ", by volume")):
        if key in m:
            error = None if m[key] is None else abs(m[key] / reference - 1)
            report.row(f"{name}: drawdown{how} [s]{label}", m[key], reference, error)


def spheric2_measure(report, run, case, sim):
    experiment, measured = spheric2_experiment()
    sim.run()
    data = record_means(gauge_table(case), experiment["t"])
    t = data["t"]
    m = spheric2_measures(t, data, experiment)
    arrival_rows(report, m, measured)
    for name in ("H2", "H3", "H4"):
        report.row(f"{name}: height, largest difference over 0.3-1.0 s / 0.55 m", None, None, m[f"{name} height"])
    force = data["F_box_x"]  # the water comes from +x: the force on the box points to -x
    strongest = int(np.argmax(np.abs(force)))
    report.row(f"strongest force on the box F_x [N] (at t = {t[strongest]:.2f} s)", float(force[strongest]))
    (start, end), (width, height) = SPHERIC2_LOAD_WINDOW, SPHERIC2_FACE
    w, we = (t >= start) & (t < end), (experiment["t"] >= start) & (experiment["t"] < end)
    sensors = {name: float(experiment[name][we].mean()) for name in ("P1", "P2", "P3", "P4")}  # the record's
    front = np.mean(list(sensors.values()))
    if w.any():
        load, expected = float(force[w].mean()), -front * width * height
        report.row(f"force on the box F_x, mean over {start:g}-{end:g} s [N]", load, expected,
                   abs(load / expected - 1))
    for name in ("P1", "P2", "P3", "P4"):
        p, q = data[name], experiment[name]
        when = f"at t = {t[np.argmax(p)]:.3f} s; measured at {experiment['t'][np.argmax(q)]:.3f} s"
        report.row(f"{name}: peak P, 5 ms mean [kPa] ({when})", float(p.max()) / 1000, float(q.max()) / 1000,
                   abs(p.max() / q.max() - 1))
        impulse, expected = pressure_impulse(t, p), pressure_impulse(experiment["t"], q)
        report.row(f"{name}: pressure impulse over the impact's first {SPHERIC2_IMPULSE[1]:g} s [Pa s]", impulse,
                   expected, None if impulse is None else abs(impulse / expected - 1))
        if w.any():  # the load the face bears after the impact, sensor by sensor
            report.row(f"{name}: mean P over {start:g}-{end:g} s [kPa]", float(p[w].mean()) / 1000,
                       sensors[name] / 1000, abs(p[w].mean() / sensors[name] - 1))
    span = experiment["t"] <= t[-1]  # the record over the run's time
    for name in ("H1", "H2", "H3", "H4"):
        report.panel("t [s]", "H [m]", f"water height at {name}, dp = {case.dp:g} m")
        report.curve("experiment", experiment["t"][span], experiment[name][span], "k-")
        report.curve("taichisph", t, data[name])
    for name in ("P1", "P3"):
        report.panel("t [s]", "P [kPa]", f"pressure at {name} on the box")
        report.curve("experiment", experiment["t"][span], experiment[name][span] / 1000, "k-")
        report.curve("taichisph", t, data[name] / 1000)


SPHERIC2 = Spec(
    name="spheric2", title="SPHERIC test 2: 3D dam break with a box (Kleefsman et al. 2005)",
    definition=DEFINITION + f" The gauges are in {GAUGES_FILE} (time, H1-H4 [m], P1-P8 [Pa], force on the box [N]).",
    case="validation/spheric2_kleefsman.yaml", measure=spheric2_measure,
    tiers={"quick": [Run("", {"dp": 0.05, "time.end": 2.0})], "full": [Run("")]},
    keeps={GAUGES_FILE: "gauges.csv"})


def section_begin(report, tier):
    experiment, _ = spheric2_experiment()
    span = experiment["t"] <= 0.45  # the case's end
    for name, where in (("H3", "x = 1.488 m"), ("H4", "x = 2.638 m, in the reservoir")):
        report.panel("t [s]", "H [m]", f"water height at {name} ({where})")
        report.curve("experiment", experiment["t"][span], experiment[name][span], "k-")


def section_measure(report, run, case, sim):
    experiment, measured = spheric2_experiment()
    sim.run()
    data = record_means(gauge_table(case), experiment["t"])
    arrival_rows(report, spheric2_arrivals(data["t"], data), measured, f", dp {case.dp:g}")
    report.curve(f"dp {case.dp:g}", data["t"], data["H3"], panel=0)
    report.curve(f"dp {case.dp:g}", data["t"], data["H4"], panel=1)


SPHERIC2_SECTION2D = Spec(
    name="spheric2_section2d", title="SPHERIC test 2 in section: the converged front of an instantaneous release "
                                     "(cases/validation/spheric2_section2d.yaml)",
    definition=DEFINITION.split(" height:")[0].rstrip(";") + ". Where two resolutions agree, the difference from "
               "the record is the instantaneous release's own, not the resolution's",
    case="validation/spheric2_section2d.yaml", measure=section_measure, begin=section_begin,
    tiers={"quick": [Run(f"dp{dp:g}", {"dp": dp}) for dp in (0.02, 0.01)],
           "full": [Run(f"dp{dp:g}", {"dp": dp}) for dp in (0.01, 0.005)]})


def study_runs(dps):
    return [Run(f"{folder}_dp{dp:g}", {**overrides, "dp": dp, "time.end": STUDY_END}, {"label": label})
            for label, (folder, overrides) in STUDY.items() for dp in dps]


def study_begin(report, tier):
    experiment, _ = spheric2_experiment()
    report.panel("dp [m]", "lag [s]", "arrival after the experiment's")
    span = experiment["t"] <= STUDY_END
    for name in ("H3", "H2", "H4"):
        report.panel("t [s]", "H [m]", f"water height at {name}, finest dp")
        report.curve("experiment", experiment["t"][span], experiment[name][span], "k-")
    report.memo["lags"] = {}  # (setting, gauge) -> [(dp, lag)]
    report.memo["finest"] = {}  # setting -> (dp, its run's 5 ms means)


def study_measure(report, run, case, sim):
    experiment, measured = spheric2_experiment()
    label, dp = run.params["label"], case.dp
    sim.run()
    data = record_means(gauge_table(case), experiment["t"])
    m = spheric2_measures(data["t"], data, experiment)
    for name, _ in SPHERIC2_ARRIVALS:
        for key, how in ((f"{name} arrival", ""), (f"{name} arrival (volume)", " by volume")):
            if key not in m:
                continue
            expected = measured[f"{name} arrival"]
            lag = np.nan if m[key] is None else m[key] - expected
            report.memo["lags"].setdefault((label, name + how), []).append((dp, lag))
            report.row(f"{name} {'arrival' if name[0] == 'H' else 'impact'}{how} [s], {label}, dp {dp:g}",
                       m[key], expected, None if m[key] is None else abs(m[key] / expected - 1))
    drawdown_rows(report, m, measured, f", {label}, dp {dp:g}")
    for name in ("H2", "H3", "H4"):
        report.row(f"{name} height, largest difference / 0.55 m, {label}, dp {dp:g}", None, None,
                   m[f"{name} height"])
    report.memo["finest"][label] = (dp, data)


def study_end(report):
    dps = sorted({r.case.dp for r in report.records}, reverse=True)
    for (label, name), lags in report.memo["lags"].items():
        if name in ("H3", "H2", "P1", "H3 by volume") and len(lags) == len(dps):
            style = ("o-", "s--", "^:")[list(STUDY).index(label)]
            report.curve(f"{name}, {label}", np.array(dps), np.array([lag for _, lag in lags]), style, panel=0)
    for label, (dp, data) in report.memo["finest"].items():
        for panel, name in enumerate(("H3", "H2", "H4"), start=1):
            report.curve(f"{label}, dp {dp:g}", data["t"], data[name], panel=panel)


SPHERIC2_STUDY = Spec(
    name="spheric2_study", title="SPHERIC test 2: convergence of the front and the heights with dp",
    definition=DEFINITION + " lag: the arrival's delay after the experiment's.",
    case="validation/spheric2_kleefsman.yaml", measure=study_measure, begin=study_begin, end=study_end,
    tiers={"quick": study_runs(STUDY_DPS[:-1]), "full": study_runs(STUDY_DPS)})
