"""Validation of dam breaks: the 2D surge front and residual column of Martin & Moyce (1952), the
wall pressure of Lobovsky et al. (2014), and the 3D dam break on a column (Yeh & Petroff)."""
import math

import numpy as np

from .. import references as ref
from ..measures import LOBOVSKY_SMOOTHING, first_time, pressure_measures, running_mean
from ..spec import Run, Spec, gauge_table

G = 9.81


def without_obstacle(raw):
    """cases/dambreak2d.yaml without its obstacle, with a front gauge and a height gauge at x = 0.1 L."""
    return {**raw, "geometry": [g for g in raw["geometry"] if g.get("name") != "obstacle"],
            "gauges": [{"type": "front", "name": "front"}, {"type": "height", "name": "H0", "at": [0.1]}]}


def dambreak2d_run(dp, integrator=None):
    overrides = {"dp": dp, "time.gauge_every": 0.005, **({"solver.integrator": integrator} if integrator else {})}
    return Run(integrator or f"dp{dp:g}", overrides, {"label": f"dp = L/{1 / dp:.0f}" + (
        f", {integrator}" if integrator else "")}, edit=without_obstacle)


def dambreak2d_begin(report, tier):
    report.panel("T = t sqrt(2g/L)", "Z = x/L", "surge front")
    report.memo["heights"] = []


def dambreak2d_measure(report, run, case, sim):
    label = run.params["label"]
    sim.run(until=3.05 / math.sqrt(2 * G))
    data = gauge_table(case)
    error, shift = ref.front_error(data["time"], data["front"])
    report.row(f"front, {label} (shift dT = {shift:.2f})", float(data["front"][-1]), None, error, key="front")
    report.curve(label, data["time"] * math.sqrt(2 * G), data["front"], panel=0)
    mm_height = ref.read_csv("mm1952_n2eq2_height_table.csv")
    early = mm_height["tau"] <= 1.5
    tau = data["time"] * math.sqrt(G)
    height = np.interp(mm_height["tau"][early], tau, data["H0"]) / 2.0
    height_error = np.abs(height / mm_height["Hs"][early] - 1)
    worst = np.argmax(height_error)
    report.row(f"residual height at tau = {mm_height['tau'][early][worst]:.2f}, {label}", float(height[worst]),
               float(mm_height["Hs"][early][worst]), float(height_error.max()), key="height")
    report.memo["heights"].append((label, tau, data["H0"] / 2.0))


def dambreak2d_end(report):
    mm = ref.read_csv("mm1952_n2eq2_front_table.csv")
    ko = ref.read_csv("ko1996_front_exp_digitised_pysph.csv")
    report.curve("Martin & Moyce 1952", mm["T"], mm["Z"], "ks", panel=0)
    report.curve("Koshizuka & Oka 1996", ko["T"], ko["Z"], "k^", panel=0)
    report.panel("tau = t sqrt(g/L)", "H = height / 2L", "residual column height")
    for label, tau, height in report.memo["heights"]:
        report.curve(label, tau, height)
    mm_height = ref.read_csv("mm1952_n2eq2_height_table.csv")
    report.curve("Martin & Moyce 1952", mm_height["tau"], mm_height["Hs"], "ks")


DAMBREAK2D = Spec(
    name="dambreak2d", title="2D dam break, n^2 = 2, against Martin & Moyce (1952)",
    definition="front error = largest |Z - Z_MM| / Z_MM over 1 <= T <= 3 at the best gate shift dT in [0, 0.2], "
               "Z = x_front/L, T = t sqrt(2g/L); height error = largest |H - H_MM| / H_MM over tau <= 1.5, "
               "H = height at x = 0.1 L over 2L, tau = t sqrt(g/L); the obstacle of cases/dambreak2d.yaml removed",
    case="dambreak2d.yaml", measure=dambreak2d_measure, begin=dambreak2d_begin, end=dambreak2d_end,
    tiers={"test": [dambreak2d_run(0.04, "symplectic"), dambreak2d_run(0.04, "verlet")],
           "quick": [dambreak2d_run(dp) for dp in (0.08, 0.04, 0.02)],
           "full": [dambreak2d_run(dp) for dp in (0.02, 0.01, 0.005)]},
    # the front within 5 %: the spread of the experiments themselves (Martin & Moyce's two column sizes
    # differ by about 5 %, two digitisations of Koshizuka & Oka by 8 % at T = 3; the gate's lift makes the
    # record lag a column at rest by up to dT = 0.2, taichisph/data/README.md); the residual height
    # within 10 %, at the coarse L/25 too
    tolerance={"front": 0.05, "height": 0.10})


LOBOVSKY_HEIGHT = 0.3  # m: the column's height H
LOBOVSKY_WALLS = (("DBC", "dbc", {"physics.boundary": "dbc"}),  # (label, run folder, overrides)
                  ("mDBC", "mdbc", {"physics.boundary": "mdbc"}),
                  ("mDBC free-slip", "mdbc_free_slip",
                   {"physics.boundary": "mdbc", "physics.wall_velocity": "free_slip"}))


def lobovsky2d_measure(report, run, case, sim):
    spelling, first = run.params["label"], run.params["first"]
    sim.run()
    data = gauge_table(case)
    t_star = data["time"] * math.sqrt(G / LOBOVSKY_HEIGHT)
    for index, gauge in enumerate(g for g in case.gauges if g.type == "pressure"):
        sensor = gauge.name[1:]
        z_mm = gauge.at[1] * 1000
        p_star = data[gauge.name] / (case.physics.rho0 * G * LOBOVSKY_HEIGHT)
        smooth = running_mean(t_star, p_star, LOBOVSKY_SMOOTHING)
        name = f"sensor {sensor} (z = {z_mm:g} mm), {spelling}"
        sim_measures = pressure_measures(t_star, p_star, smooth)
        data_file = f"lobovsky2014_H300_sensor{sensor}_digitised_pysph.csv"
        exp = ref.read_csv(data_file) if data_file in ref.data_files() else None
        if first:  # one panel per sensor, made with the first run
            top = 1.3 * max(smooth.max(), exp["Pstar"].max() if exp is not None else 0)
            report.panel("T* = t sqrt(g/H)", "P* = p/(rho g H)", f"sensor {sensor}, z = {z_mm:g} mm "
                         f"(running mean dT* = {LOBOVSKY_SMOOTHING})", ylim=(-0.2 * top, top))
            if exp is not None:
                report.curve("Lobovsky et al. 2014", exp["Tstar"], exp["Pstar"], "k.")
        report.curve(f"taichisph, {spelling}, dp = {case.dp * 1000:g} mm", t_star, smooth, panel=index)
        if exp is None:
            for what, value in zip(("impact T*", "peak P*", "mean P*"), sim_measures):
                report.row(f"{name}: {what}", value)
            continue
        exp_measures = pressure_measures(exp["Tstar"], exp["Pstar"], exp["Pstar"])
        for what, value, expected in zip(("impact T*", "peak P*", "mean P*"), sim_measures, exp_measures):
            report.row(f"{name}: {what}", value, expected, abs(value - expected) / expected)


def lobovsky2d_runs(resolution):
    return [Run(folder, {**physics, **resolution}, {"label": label, "first": n == 0})
            for n, (label, folder, physics) in enumerate(LOBOVSKY_WALLS)]


LOBOVSKY2D = Spec(
    name="lobovsky2d", title="2D dam break, H = 300 mm, wall pressure against Lobovsky et al. (2014)",
    definition="T* = t sqrt(g/H), P* = p/(rho0 g H). impact: first T* with P* >= 0.2 (error |dT*|/T*_exp); "
               f"peak: largest P* after a running mean over dT* = {LOBOVSKY_SMOOTHING} (the digitised data "
               "resolve no finer; the raw SPH peak is acoustic noise); mean: P* averaged over 3 <= T* <= 5, "
               "the run-up after the impact. Sensor 2 (z = 15 mm) has no shipped data. With dynamic "
               "boundaries (DBC) the sensors read the fluid 1.5 h off the wall; with modified ones (mDBC, the "
               "walls showing the water their own velocity, or free-slip ones) the wall face itself "
               "(taichisph/measure/gauges.py).",
    case="validation/lobovsky2d.yaml", measure=lobovsky2d_measure,
    tiers={"quick": lobovsky2d_runs({"dp": 0.01}), "full": lobovsky2d_runs({})})


def yeh_petroff3d_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    t, force, u = data["time"], data["F_structure_x"], data["U1_x"]
    report.row("impact time [s]", first_time(t, force, 0.05 * force.max()))
    report.row("peak force F_x [N]", float(force.max()))
    report.row("time of peak force [s]", float(t[np.argmax(force)]))
    report.row("arrival of the front at the velocity gauge [s]", first_time(t, np.abs(u), 0.1))
    report.row("peak velocity u_x [m/s]", float(u.max()))
    report.panel("t [s]", "F_x [N]", f"net force on the column, dp = {case.dp:g} m")
    report.curve("taichisph", t, force)
    report.panel("t [s]", "u_x [m/s]", "velocity at (0.814, 0.305, 0.026) m")
    report.curve("taichisph", t, u)


YEH_PETROFF3D = Spec(
    name="yeh_petroff3d", title="3D dam break on a column (Yeh & Petroff; cases/dambreak3d.yaml)",
    definition="The measurements are not shipped: the model's own figures. impact: first t where F_x "
               "exceeds 5 % of its peak; arrival: first t where |u_x| at (0.814, 0.305, 0.026) m "
               "exceeds 0.1 m/s.",
    case="dambreak3d.yaml", measure=yeh_petroff3d_measure,
    tiers={"quick": [Run("", {"dp": 0.03, "time.end": 0.8})], "full": [Run("")]})
