"""Validation runs: the physics against exact solutions and experiments, as a report folder with a
Markdown table of error measures (each with its definition) and a PNG plot per case. Each case's
section is kept in <case>.md, so README.md gathers the newest run of every case run into the
folder (running one case updates its section only).

    python tools/validate.py --quick                 # all cases, coarse: some hours on 2 cores
    python tools/validate.py dambreak2d poiseuille   # chosen cases, full resolution (long)
    python tools/validate.py --quick --out report/   # where the report goes (default out/validation)
    python tools/validate.py --quick --docs          # the report as docs/validation.md
    python tools/validate.py --resume wave_flume2d   # go on with interrupted runs (checkpoints)

Plots need matplotlib (`pip install -e ".[validate]"`); without it the tables are still written.
Cases: hydrostatic, poiseuille, taylor_green, dambreak2d (front and residual height at three
resolutions), lobovsky2d (wall pressure), yeh_petroff3d (force on a column, velocity; no data
shipped), spheric2 (Kleefsman et al. 2005: arrivals, heights and box pressures against the
experiment; `spheric2 --study`: the same at dp 0.05-0.02 for three settings), spheric2_section2d
(its column released in the tank's 2D section: the converged arrivals and the reservoir's drawdown),
wave_flume2d (a piston's and a flap's waves: period, height at one and two wavelengths, reflection),
irregular_flume2d (a JONSWAP sea from a piston against linear theory at the gauges),
floating_still2d (a floating box's draft, placed and after a drop; a neutral box stays put),
heave_decay2d (a box's heave decay in open water against linear potential theory),
floating_box2d (a free box in waves: heave, surge, drift and roll), standing_wave (the method's own
damping of a gravity wave, against the smoothing length and dp).
The measurements come with the package (taichisph/data/, each file naming its source).
The full runs take days on 2 cores (spheric2 about half a day); --quick some hours, the wave flumes
(15 to 60 minutes each on 2 cores) the most.
"""
import argparse
import itertools
import math
import os
import shutil
import sys
import textwrap
import time

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import taichisph as ts  # noqa: E402
from taichisph.validation import references as ref  # noqa: E402
from taichisph.config.case import case_from_dict  # noqa: E402
from taichisph.output import checkpoint  # noqa: E402
from taichisph.validation.measures import (  # noqa: E402
    FLUME_D, FLUME_H, FLUME_T, LOBOVSKY_SMOOTHING, SPHERIC2_ARRIVALS, SPHERIC2_DRAWDOWN, SPHERIC2_FACE,
    SPHERIC2_LOAD_WINDOW, first_harmonic, first_time, flume_measures, heave_measures, pressure_measures,
    record_means, running_mean, spheric2_arrivals, spheric2_experiment, spheric2_measures)

CASES = os.path.join(ROOT, "cases")
QUIET = {"solver.arch": "auto", "output.progress_every": 0, "output.vtk": False, "output.hdf5": False,
         "output.frames": False}


class Result:
    """One case's table rows (measure, simulated, reference, error) and its plot panels."""

    def __init__(self, name, title, definition):
        self.name, self.title, self.definition = name, title, definition
        self.rows, self.panels = [], []  # panels: (title, xlabel, ylabel, ylim, [(label, x, y, style)])
        self.resolutions = []  # "dp = ... m, N particles" of each run the case made

    def ran(self, case, sim):
        self.resolutions.append(f"dp = {case.dp:g} m, {sim.solver.n_initial:,} particles")

    def row(self, measure, simulated, reference=None, error=None):
        self.rows.append((measure, simulated, reference, error))

    def panel(self, xlabel, ylabel, title=None, ylim=None):
        """Open a panel (the next curves go to it); returns its index, for curve(panel=)."""
        self.panels.append((title, xlabel, ylabel, ylim, []))
        return len(self.panels) - 1

    def curve(self, label, x, y, style="-", panel=-1):
        self.panels[panel][4].append((label, x, y, style))


RESUME = False  # --resume: a run continues from the newest checkpoint in its folder, if it has one


def run_case(path, out, overrides):
    case = ts.load_case(path, overrides={**QUIET, "output.dir": out, **overrides})
    resume = RESUME and bool(checkpoint.candidates(out))
    return case, ts.Simulation(case, overwrite=True, resume=resume)


def gauges(case):
    return np.genfromtxt(os.path.join(case.output.dir, "gauges.csv"), delimiter=",", names=True)


def bodies(case):
    return np.genfromtxt(os.path.join(case.output.dir, "bodies.csv"), delimiter=",", names=True)


def hydrostatic(quick, out):
    r = Result("hydrostatic", "Hydrostatic tank (cases/still_water.yaml)",
               "error = |mean P over t >= 0.5 s - rho0 g depth| / (rho0 g depth)")
    r.panel("t [s]", "P [Pa]")
    case, sim = run_case(os.path.join(CASES, "still_water.yaml"), out,
                         {"time.end": 1.0} if quick else {"dp": 0.01, "time.end": 2.0})
    r.ran(case, sim)
    sim.run()
    data = gauges(case)
    late = data["time"] >= 0.5
    for g in case.gauges:
        if g.type == "pressure":
            depth = 0.5 - g.at[1]
            expected = 1000 * 9.81 * depth
            mean = float(data[g.name.replace(".", "")][late].mean())
            r.row(f"P at depth {depth:.2f} m [Pa]", mean, expected, abs(mean - expected) / expected)
            r.curve(f"depth {depth:.2f} m", data["time"], data[g.name.replace(".", "")])
            r.curve(None, data["time"], np.full(len(data), expected), "k:")
    return r


def poiseuille(quick, out):
    nu, force, width = 1e-6, 2e-4, 1e-3
    r = Result("poiseuille", "Transient Poiseuille flow (cases/validation/poiseuille.yaml)",
               "error = max over particles |u - u_series| / u_max,steady; with dynamic boundaries (DBC) the "
               "walls at the first wall-particle rows (width L + dp), with modified ones and no-slip wall "
               "velocities (mDBC no-slip) at the plates' faces (width L)")
    r.panel("u [um/s]", "y [mm]")
    walls = (("DBC", {}, 0.5),  # (label, overrides, where the wall lies beyond the plate's face, in dp)
             ("mDBC no-slip", {"physics.boundary": "mdbc", "physics.wall_velocity": "no_slip"}, 0.0))
    for label, physics, outside in walls:
        resolution = {} if quick else {"dp": 2.5e-5}
        case, sim = run_case(os.path.join(CASES, "validation", "poiseuille.yaml"),
                             os.path.join(out, label.replace(" ", "_")), {**physics, **resolution})
        r.ran(case, sim)
        w = width + 2 * outside * case.dp
        u_max = force * w ** 2 / (8 * nu)
        for t in (0.0225, 0.045, 0.1125, 0.225, 1.0):
            sim.run(until=t)
            p = sim.particles()
            fluid = p["kind"] == 0
            y = p["pos"][fluid, 1] + outside * case.dp
            u = p["vel"][fluid, 0]
            exact = ref.poiseuille_velocity(y, sim.time, w, nu, force)
            r.row(f"u(y) at t = {sim.time:.4f} s, {label}", float(u.max()), float(exact.max()),
                  float(np.abs(u - exact).max() / u_max))
            yy = np.linspace(0, w, 100)  # the series solution for this wall, dashed for mDBC's
            r.curve(None, ref.poiseuille_velocity(yy, sim.time, w, nu, force) * 1e6, (yy - outside * case.dp) * 1e3,
                    "k-" if label == "DBC" else "k--")
            order = np.argsort(y)
            r.curve(f"t = {t:g} s, {label}" if t == 1.0 else None, u[order] * 1e6, p["pos"][fluid, 1][order] * 1e3,
                    "o" if label == "DBC" else "x")
    return r


def taylor_green(quick, out):
    r = Result("taylor_green", "Taylor-Green vortex, Re = 100 (cases/validation/taylor_green.yaml)",
               "error = abs(max speed - exp(-8 pi^2 t / Re)) / exp(-8 pi^2 t / Re)")
    case, sim = run_case(os.path.join(CASES, "validation", "taylor_green.yaml"), out,
                         {"time.end": 0.5} if quick else {"dp": 0.01})
    r.ran(case, sim)
    sim.set_fluid(velocity=ref.taylor_green_velocity, pressure=ref.taylor_green_pressure)
    times, speeds = [0.0], [1.0]
    for t in np.arange(0.1, case.time.end + 1e-9, 0.1):
        sim.run(until=t)
        times.append(sim.time)
        speeds.append(float(np.linalg.norm(sim.particles()["vel"], axis=1).max()))
        exact = math.exp(-8 * math.pi ** 2 * sim.time / 100)
        r.row(f"max speed at t = {sim.time:.2f} s", speeds[-1], exact, abs(speeds[-1] - exact) / exact)
    tt = np.linspace(0, case.time.end, 100)
    r.panel("t [s]", "max|u| [m/s]")
    r.curve("taichisph", np.array(times), np.array(speeds), "o")
    r.curve("exp(-8 pi^2 t/Re)", tt, np.exp(-8 * math.pi ** 2 * tt / 100), "k-")
    return r


def dambreak2d(quick, out):
    r = Result("dambreak2d", "2D dam break, n^2 = 2, against Martin & Moyce (1952)",
               "front error = largest |Z - Z_MM| / Z_MM over 1 <= T <= 3 at the best gate shift dT in [0, 0.2], "
               "Z = x_front/L, T = t sqrt(2g/L); height error = largest |H - H_MM| / H_MM over tau <= 1.5, "
               "H = height at x = 0.1 L over 2L, tau = t sqrt(g/L); the obstacle of cases/dambreak2d.yaml removed")
    raw = yaml.safe_load(open(os.path.join(CASES, "dambreak2d.yaml")))
    raw["geometry"] = [g for g in raw["geometry"] if g.get("name") != "obstacle"]
    raw["gauges"] = [{"type": "front", "name": "front"}, {"type": "height", "name": "H0", "at": [0.1]}]
    mm_height = ref.read_csv("mm1952_n2eq2_height_table.csv")
    early = mm_height["tau"] <= 1.5
    r.panel("T = t sqrt(2g/L)", "Z = x/L", "surge front")
    heights = []
    for dp in ((0.08, 0.04, 0.02) if quick else (0.02, 0.01, 0.005)):
        case = case_from_dict(raw, {**QUIET, "dp": dp, "time.gauge_every": 0.005,
                                    "output.dir": os.path.join(out, f"dp{dp:g}")})
        sim = ts.Simulation(case, overwrite=True)
        r.ran(case, sim)
        sim.run(until=3.05 / math.sqrt(2 * 9.81))
        data = gauges(case)
        error, shift = ref.front_error(data["time"], data["front"])
        r.row(f"front, dp = L/{1 / dp:.0f} (shift dT = {shift:.2f})", float(data["front"][-1]), None, error)
        r.curve(f"dp = L/{1 / dp:.0f}", data["time"] * math.sqrt(2 * 9.81), data["front"])
        tau = data["time"] * math.sqrt(9.81)
        height = np.interp(mm_height["tau"][early], tau, data["H0"]) / 2.0
        height_error = np.abs(height / mm_height["Hs"][early] - 1)
        r.row(f"residual height at tau = {mm_height['tau'][early][np.argmax(height_error)]:.2f}, dp = L/{1 / dp:.0f}",
              float(height[np.argmax(height_error)]), float(mm_height["Hs"][early][np.argmax(height_error)]),
              float(height_error.max()))
        heights.append((f"dp = L/{1 / dp:.0f}", tau, data["H0"] / 2.0))
    mm = ref.read_csv("mm1952_n2eq2_front_table.csv")
    ko = ref.read_csv("ko1996_front_exp_digitised_pysph.csv")
    r.curve("Martin & Moyce 1952", mm["T"], mm["Z"], "ks")
    r.curve("Koshizuka & Oka 1996", ko["T"], ko["Z"], "k^")
    r.panel("tau = t sqrt(g/L)", "H = height / 2L", "residual column height")
    for label, tau, height in heights:
        r.curve(label, tau, height)
    r.curve("Martin & Moyce 1952", mm_height["tau"], mm_height["Hs"], "ks")
    return r


LOBOVSKY_WALLS = (("DBC", "dbc", {"physics.boundary": "dbc"}),  # (label, run folder, overrides)
                  ("mDBC", "mdbc", {"physics.boundary": "mdbc"}),
                  ("mDBC free-slip", "mdbc_free_slip",
                   {"physics.boundary": "mdbc", "physics.wall_velocity": "free_slip"}))


def lobovsky2d(quick, out):
    r = Result("lobovsky2d", "2D dam break, H = 300 mm, wall pressure against Lobovsky et al. (2014)",
               "T* = t sqrt(g/H), P* = p/(rho0 g H). impact: first T* with P* >= 0.2 (error |dT*|/T*_exp); "
               f"peak: largest P* after a running mean over dT* = {LOBOVSKY_SMOOTHING} (the digitised data "
               "resolve no finer; the raw SPH peak is acoustic noise); mean: P* averaged over 3 <= T* <= 5, "
               "the run-up after the impact. Sensor 2 (z = 15 mm) has no shipped data. With dynamic "
               "boundaries (DBC) the sensors read the fluid 1.5 h off the wall; with modified ones (mDBC, the "
               "walls showing the water their own velocity, or free-slip ones) the wall face itself "
               "(taichisph/measure/gauges.py).")
    height, g = 0.3, 9.81
    for run, (spelling, folder, physics) in enumerate(LOBOVSKY_WALLS):
        case, sim = run_case(os.path.join(CASES, "validation", "lobovsky2d.yaml"), os.path.join(out, folder),
                             {**physics, **({"dp": 0.01} if quick else {})})
        r.ran(case, sim)
        sim.run()
        data = gauges(case)
        t_star = data["time"] * math.sqrt(g / height)
        for index, gauge in enumerate(g for g in case.gauges if g.type == "pressure"):
            sensor = gauge.name[1:]
            z_mm = gauge.at[1] * 1000
            p_star = data[gauge.name] / (case.physics.rho0 * g * height)
            smooth = running_mean(t_star, p_star, LOBOVSKY_SMOOTHING)
            name = f"sensor {sensor} (z = {z_mm:g} mm), {spelling}"
            sim_measures = pressure_measures(t_star, p_star, smooth)
            data_file = f"lobovsky2014_H300_sensor{sensor}_digitised_pysph.csv"
            exp = ref.read_csv(data_file) if data_file in ref.data_files() else None
            if run == 0:  # one panel per sensor, made with the first run
                top = 1.3 * max(smooth.max(), exp["Pstar"].max() if exp is not None else 0)
                r.panel("T* = t sqrt(g/H)", "P* = p/(rho g H)", f"sensor {sensor}, z = {z_mm:g} mm "
                        "(running mean dT* = " f"{LOBOVSKY_SMOOTHING})", ylim=(-0.2 * top, top))
                if exp is not None:
                    r.curve("Lobovsky et al. 2014", exp["Tstar"], exp["Pstar"], "k.")
            r.curve(f"taichisph, {spelling}, dp = {case.dp * 1000:g} mm", t_star, smooth, panel=index)
            if exp is None:
                for what, value in zip(("impact T*", "peak P*", "mean P*"), sim_measures):
                    r.row(f"{name}: {what}", value)
                continue
            exp_measures = pressure_measures(exp["Tstar"], exp["Pstar"], exp["Pstar"])
            for what, value, expected in zip(("impact T*", "peak P*", "mean P*"), sim_measures, exp_measures):
                r.row(f"{name}: {what}", value, expected, abs(value - expected) / expected)
    return r


def yeh_petroff3d(quick, out):
    r = Result("yeh_petroff3d", "3D dam break on a column (Yeh & Petroff; cases/dambreak3d.yaml)",
               "The measurements are not shipped: the model's own figures. impact: first t where F_x "
               "exceeds 5 % of its peak; arrival: first t where |u_x| at (0.814, 0.305, 0.026) m "
               "exceeds 0.1 m/s.")
    case, sim = run_case(os.path.join(CASES, "dambreak3d.yaml"), out,
                         {"dp": 0.03, "time.end": 0.8} if quick else {})
    r.ran(case, sim)
    sim.run()
    data = gauges(case)
    t, force, u = data["time"], data["F_structure_x"], data["U1_x"]
    r.row("impact time [s]", first_time(t, force, 0.05 * force.max()))
    r.row("peak force F_x [N]", float(force.max()))
    r.row("time of peak force [s]", float(t[np.argmax(force)]))
    r.row("arrival of the front at the velocity gauge [s]", first_time(t, np.abs(u), 0.1))
    r.row("peak velocity u_x [m/s]", float(u.max()))
    r.panel("t [s]", "F_x [N]", f"net force on the column, dp = {case.dp:g} m")
    r.curve("taichisph", t, force)
    r.panel("t [s]", "u_x [m/s]", "velocity at (0.814, 0.305, 0.026) m")
    r.curve("taichisph", t, u)
    return r


SPHERIC2_MDBC = {"physics.boundary": "mdbc", "physics.wall_velocity": "free_slip", "geometry.1.boundary.layers": 4}
SPHERIC2_STUDY = {  # label -> (the settings the convergence study compares, as overrides of the case)
    "DBC, alpha 0.1": ("dbc_alpha0.1", {"physics.boundary": "dbc", "physics.wall_velocity": "body",
                                        "physics.viscosity.alpha": 0.1, "geometry.1.boundary.layers": 2}),
    "mDBC free-slip, alpha 0.01 (the case)": ("mdbc4_free_slip_alpha0.01",
                                              {**SPHERIC2_MDBC, "physics.viscosity.alpha": 0.01}),
    "mDBC free-slip, laminar + SPS": ("mdbc4_free_slip_sps",
                                      {**SPHERIC2_MDBC, "physics.viscosity.type": "laminar_sps"}),
}
SPHERIC2_DPS = (0.05, 0.04, 0.03, 0.02)
SPHERIC2_END = 1.0  # s: the front has reached every gauge, and the heights' window 0.3-1.0 s is whole


SPHERIC2_DEFINITION = ("Against the experiment (taichisph/data/kleefsman2005_spheric2.csv, MARIN's record as "
                       "SPHERIC distributes it, its 1 kHz samples in 5 ms means; the run's gauges, sampled at "
                       "1 kHz, are averaged over the same bins before every measure). arrival: first t where H "
                       "exceeds 0.02 m; impact: "
                       "first t where P exceeds 2 kPa; by volume: the same from the water's volume per unit "
                       "area over the gauge's line (H1_volume-H4_volume, which see a film one particle "
                       "thick); drawdown: first t where the reservoir's water at H4 (x = 2.638 m) stands 3 cm "
                       "below its first sample, a clock far from the front; height: the largest "
                       "|H - H_measured| over t = 0.3-1.0 s, over the column's depth 0.55 m (the issue's "
                       "criterion: 10 %); P1-P4 (the sensors on the face towards the water) averaged over "
                       "{0:g}-{1:g} s, and the force's mean over the same window against the record's P1-P4 "
                       "averaged and spread over that face, {2:g} x {3:g} m (the water round the box's back "
                       "and top adds to the run's force). The gauges are in "
                       "spheric2_gauges.csv (time, H1-H4 [m], P1-P8 [Pa], force on the box [N]).").format(
                           *SPHERIC2_LOAD_WINDOW, *SPHERIC2_FACE)


def spheric2(quick, out):
    r = Result("spheric2", "SPHERIC test 2: 3D dam break with a box (Kleefsman et al. 2005)", SPHERIC2_DEFINITION)
    experiment, measured = spheric2_experiment()
    case, sim = run_case(os.path.join(CASES, "validation", "spheric2_kleefsman.yaml"), out,
                         {"dp": 0.05, "time.end": 2.0} if quick else {})
    r.ran(case, sim)
    sim.run()
    data = record_means(gauges(case), experiment["t"])
    t = data["t"]
    report_dir = os.path.dirname(os.path.dirname(out))
    shutil.copyfile(os.path.join(case.output.dir, "gauges.csv"), os.path.join(report_dir, "spheric2_gauges.csv"))
    m = spheric2_measures(t, data, experiment)
    spheric2_arrival_rows(r, m, measured)
    for name in ("H2", "H3", "H4"):
        r.row(f"{name}: height, largest difference over 0.3-1.0 s / 0.55 m", None, None, m[f"{name} height"])
    force = data["F_box_x"]  # the water comes from +x: the force on the box points to -x
    strongest = int(np.argmax(np.abs(force)))
    r.row(f"strongest force on the box F_x [N] (at t = {t[strongest]:.2f} s)", float(force[strongest]))
    (start, end), (width, height) = SPHERIC2_LOAD_WINDOW, SPHERIC2_FACE
    w, we = (t >= start) & (t < end), (experiment["t"] >= start) & (experiment["t"] < end)
    sensors = {name: float(experiment[name][we].mean()) for name in ("P1", "P2", "P3", "P4")}  # the record's
    front = np.mean(list(sensors.values()))
    if w.any():
        load, expected = float(force[w].mean()), -front * width * height
        r.row(f"force on the box F_x, mean over {start:g}-{end:g} s [N]", load, expected, abs(load / expected - 1))
    for name in ("P1", "P2", "P3", "P4"):
        p, q = data[name], experiment[name]
        when = f"at t = {t[np.argmax(p)]:.3f} s; measured at {experiment['t'][np.argmax(q)]:.3f} s"
        r.row(f"{name}: peak P, 5 ms mean [kPa] ({when})", float(p.max()) / 1000, float(q.max()) / 1000,
              abs(p.max() / q.max() - 1))
        if w.any():  # the load the face bears after the impact, sensor by sensor
            r.row(f"{name}: mean P over {start:g}-{end:g} s [kPa]", float(p[w].mean()) / 1000,
                  sensors[name] / 1000, abs(p[w].mean() / sensors[name] - 1))
    span = experiment["t"] <= t[-1]  # the record over the run's time
    for name in ("H1", "H2", "H3", "H4"):
        r.panel("t [s]", "H [m]", f"water height at {name}, dp = {case.dp:g} m")
        r.curve("experiment", experiment["t"][span], experiment[name][span], "k-")
        r.curve("taichisph", t, data[name])
    for name in ("P1", "P3"):
        r.panel("t [s]", "P [kPa]", f"pressure at {name} on the box")
        r.curve("experiment", experiment["t"][span], experiment[name][span] / 1000, "k-")
        r.curve("taichisph", t, data[name] / 1000)
    return r


def spheric2_arrival_rows(r, m, measured, label=""):
    """The arrival, impact and drawdown rows of one run's measures `m` (spheric2_arrivals; those
    it has) against the record's `measured`, each row's name ending in `label`."""
    for name, _ in SPHERIC2_ARRIVALS:
        for key, how in ((f"{name} arrival", ""), (f"{name} arrival (volume)", ", by volume")):
            if key in m:
                expected = measured[f"{name} arrival"]
                r.row(f"{name}: {'arrival' if name[0] == 'H' else 'impact'}{how} [s]{label}", m[key], expected,
                      None if m[key] is None else abs(m[key] / expected - 1))
    spheric2_drawdown_rows(r, m, measured, label)


def spheric2_drawdown_rows(r, m, measured, label=""):
    """The drawdown rows of one run's measures `m` (spheric2_arrivals) against the record's."""
    name = SPHERIC2_DRAWDOWN[0]
    reference = measured[f"{name} drawdown"]
    for key, how in ((f"{name} drawdown", ""), (f"{name} drawdown (volume)", ", by volume")):
        if key in m:
            error = None if m[key] is None else abs(m[key] / reference - 1)
            r.row(f"{name}: drawdown{how} [s]{label}", m[key], reference, error)


SPHERIC2_SECTION_DPS = {True: (0.02, 0.01), False: (0.01, 0.005)}  # --quick: dp [m] of the section's runs


def spheric2_section2d(quick, out):
    """SPHERIC test 2's column released at once in a 2D section of its tank, at resolutions the 3D
    case cannot reach: where an instantaneous release puts the front and the reservoir's water at
    the record's times, before the water meets the box."""
    r = Result("spheric2_section2d", "SPHERIC test 2 in section: the converged front of an instantaneous release "
                                     "(cases/validation/spheric2_section2d.yaml)",
               SPHERIC2_DEFINITION.split(" height:")[0].rstrip(";") + ". Where two resolutions agree, the "
               "difference from the record is the instantaneous release's own, not the resolution's")
    experiment, measured = spheric2_experiment()
    span = experiment["t"] <= 0.45  # the case's end
    for name, where in (("H3", "x = 1.488 m"), ("H4", "x = 2.638 m, in the reservoir")):
        r.panel("t [s]", "H [m]", f"water height at {name} ({where})")
        r.curve("experiment", experiment["t"][span], experiment[name][span], "k-")
    for dp in SPHERIC2_SECTION_DPS[quick]:
        case, sim = run_case(os.path.join(CASES, "validation", "spheric2_section2d.yaml"),
                             os.path.join(out, f"dp{dp:g}"), {"dp": dp})
        r.ran(case, sim)
        sim.run()
        data = record_means(gauges(case), experiment["t"])
        spheric2_arrival_rows(r, spheric2_arrivals(data["t"], data), measured, f", dp {dp:g}")
        r.curve(f"dp {dp:g}", data["t"], data["H3"], panel=0)
        r.curve(f"dp {dp:g}", data["t"], data["H4"], panel=1)
    return r


def spheric2_study(quick, out):
    """`spheric2 --study`: each of SPHERIC2_STUDY's settings at each of SPHERIC2_DPS (without the
    finest under --quick), to t = SPHERIC2_END."""
    r = Result("spheric2_study", "SPHERIC test 2: convergence of the front and the heights with dp",
               SPHERIC2_DEFINITION.replace(" The gauges are in spheric2_gauges.csv (time, H1-H4 [m], P1-P8 [Pa], "
                                           "force on the box [N]).", "") +
               " lag: the arrival's delay after the experiment's.")
    experiment, measured = spheric2_experiment()
    dps = SPHERIC2_DPS[:-1] if quick else SPHERIC2_DPS
    r.panel("dp [m]", "lag [s]", "arrival after the experiment's")
    heights = [r.panel("t [s]", "H [m]", f"water height at {name}, finest dp") for name in ("H3", "H2", "H4")]
    span = experiment["t"] <= SPHERIC2_END
    for name, panel in zip(("H3", "H2", "H4"), heights):
        r.curve("experiment", experiment["t"][span], experiment[name][span], "k-", panel=panel)
    for (label, (folder, overrides)), style in zip(SPHERIC2_STUDY.items(), ("o-", "s--", "^:")):
        lags = {}
        for dp in dps:
            case, sim = run_case(os.path.join(CASES, "validation", "spheric2_kleefsman.yaml"),
                                 os.path.join(out, f"{folder}_dp{dp:g}"),
                                 {**overrides, "dp": dp, "time.end": SPHERIC2_END})
            r.ran(case, sim)
            sim.run()
            data = record_means(gauges(case), experiment["t"])
            m = spheric2_measures(data["t"], data, experiment)
            for name, _ in SPHERIC2_ARRIVALS:
                for key, how in ((f"{name} arrival", ""), (f"{name} arrival (volume)", " by volume")):
                    if key not in m:
                        continue
                    expected = measured[f"{name} arrival"]
                    lags.setdefault(name + how, []).append(np.nan if m[key] is None else m[key] - expected)
                    r.row(f"{name} {'arrival' if name[0] == 'H' else 'impact'}{how} [s], {label}, dp {dp:g}",
                          m[key], expected, None if m[key] is None else abs(m[key] / expected - 1))
            spheric2_drawdown_rows(r, m, measured, f", {label}, dp {dp:g}")
            for name in ("H2", "H3", "H4"):
                r.row(f"{name} height, largest difference / 0.55 m, {label}, dp {dp:g}", None, None,
                      m[f"{name} height"])
        for name in ("H3", "H2", "P1", "H3 by volume"):
            if len(lags.get(name, ())) == len(dps):
                r.curve(f"{name}, {label}", np.array(dps), np.array(lags[name]), style, panel=0)
        for name, panel in zip(("H3", "H2", "H4"), heights):
            r.curve(f"{label}, dp {dps[-1]:g}", data["t"], data[name], panel=panel)
    return r


FLAP = {"geometry.2.motion.type": "flap", "geometry.2.motion.centre": [0.0, 0.0]}  # hinged at the floor


def wave_flume2d(quick, out):
    r = Result("wave_flume2d", "Regular waves from a piston and a flap (cases/wave_flume2d.yaml): H = 0.1 m, "
                               "T = 1.4 s, d = 0.4 m",
               "period: mean of the zero up-crossing periods at one wavelength (L = 2.39 m) after the ramp's front "
               "has passed (t >= 5.5 s); height: the mean crest-to-trough height of the whole waves (cut at zero "
               "up-crossings) over the same window at one wavelength, and at two wavelengths for t >= 8 s, "
               "against the paddle's target H (first-order theory); reflection: "
               "reflected over incident amplitude from the gauges at x = 2.0 and 2.6 m (two-gauge method, Goda & "
               "Suzuki 1976) for t >= 6 s, with the damping zone one wavelength long at the end; first-harmonic "
               "height: twice the amplitude at the paddle's frequency over the same windows (least squares with "
               "the second and third harmonics), which the free second harmonic that first-order generation "
               "also sheds does not enter. The flap is the case's paddle turned about its front foot (x = 0 on "
               "the floor) instead of pushed")
    r.panel("t [s]", "free surface [m]", "surface elevation at one and two wavelengths")
    paddles = (("piston", {}), ("flap", FLAP))
    for dp, (paddle, overrides) in itertools.product((0.02,) if quick else (0.02, 0.0125), paddles):
        folder = f"dp{dp:g}" if paddle == "piston" else f"{paddle}_dp{dp:g}"
        case, sim = run_case(os.path.join(CASES, "wave_flume2d.yaml"), os.path.join(out, folder),
                             {"dp": dp, "time.end": 12.0, **overrides})
        r.ran(case, sim)
        sim.run()
        data = gauges(case)
        res = f"{paddle}, H/dp = {FLUME_H / dp:.0f}"
        m = flume_measures(data["time"], data)
        r.row(f"1L wave height [m], {res}", m["H_1L"], FLUME_H, abs(m["H_1L"] / FLUME_H - 1))
        r.row(f"period at 1L [s], {res}", m["period"], FLUME_T, abs(m["period"] / FLUME_T - 1))
        r.row(f"2L wave height [m], {res}", m["H_2L"], FLUME_H, abs(m["H_2L"] / FLUME_H - 1))
        for gauge in ("1L", "2L"):
            first = m[f"H_{gauge}_first"]
            r.row(f"{gauge} first-harmonic height [m], {res}", first, FLUME_H, abs(first / FLUME_H - 1))
        r.row(f"reflection coefficient, {res}", m["reflection"])
        for name in ("H_1L", "H_2L"):
            r.curve(f"{name[2:]}, {res}", data["time"], data[name] - 0.4)
    return r


SEA = {"type": "piston_spectrum", "significant_height": 0.08, "peak_period": 1.4, "depth": 0.4, "gamma": 3.3,
       "components": 64, "frequency_range": [0.5, 2.0], "seed": 1, "ramp": 2}


def irregular_flume2d(quick, out):
    from taichisph.bodies import waves

    omega, amplitude, phase = waves.sea_components(SEA["significant_height"], SEA["peak_period"], SEA["gamma"],
                                                   SEA["components"], SEA["frequency_range"], SEA["seed"])
    starts = {"H_1L": (2.39, 8.0), "H_2L": (4.79, 12.0)}
    r = Result("irregular_flume2d", "An irregular sea from a piston (cases/wave_flume2d.yaml with a JONSWAP "
                                    "paddle): Hs = 0.08 m, Tp = 1.4 s, gamma 3.3, d = 0.4 m",
               "Hm0 = 4 sqrt(variance) of the surface at one wavelength (of Tp) for t >= 8 s and at two for "
               "t >= 12 s (once the slowest component's ramp has passed), against linear theory's surface at the "
               "same place over the same window (the paddle's 64 components, each travelling at its own "
               "wavenumber: a deterministic reference, free of the sampling spread of a short record); "
               "correlation: Pearson's coefficient between the two records")
    r.panel("t [s]", "free surface [m]", "surface elevation at one wavelength")
    for dp in ((0.02,) if quick else (0.02, 0.0125)):
        case, sim = run_case(os.path.join(CASES, "wave_flume2d.yaml"), os.path.join(out, f"dp{dp:g}"),
                             {"dp": dp, "time.end": 20.0, "geometry.2.motion": SEA})
        r.ran(case, sim)
        sim.run()
        data = gauges(case)
        res = f"Hs/dp = {SEA['significant_height'] / dp:.0f}"
        for name, (x, start) in starts.items():
            late = data["time"] >= start
            t, eta = data["time"][late], data[name][late] - FLUME_D
            theory = waves.linear_surface(t, x, omega, amplitude, phase, FLUME_D)
            hm0, hm0_theory = 4 * float(np.std(eta)), 4 * float(np.std(theory))
            r.row(f"Hm0 at {name[2:]} [m], {res}", hm0, hm0_theory, abs(hm0 / hm0_theory - 1))
            r.row(f"correlation with linear theory at {name[2:]}, {res}", float(np.corrcoef(eta, theory)[0, 1]))
            if name == "H_1L":
                r.curve(f"taichisph, {res}", t, eta)
                r.curve(f"linear theory, {res}", t, theory, "--")
    return r


def still_level(case, sim):
    """The still-water level of a tank (geometry entry 0) holding the run's water and floating
    bodies: the water's area and the bodies' displaced area M / rho0 over the tank's width."""
    tank = case.geometry[0].shape
    displaced = sum(props[0] for props in sim.solver.floating.properties.values()) / case.physics.rho0
    return (sim.solver.n_fluid0 * case.dp ** 2 + displaced) / (tank.max[0] - tank.min[0])


# the 0.3 m x 0.2 m box of density 500 of the floating cases in 0.4 m of water: half-width, draft, depth
LIGHT_BOX = (0.15, 0.1, 0.4)


def floating_still2d(quick, out):
    r = Result("floating_still2d", "Floating boxes in still water (cases/validation/floating_still2d.yaml)",
               "draft: the still-water level (the water's volume and the displaced volume M / rho0 over the "
               "tank's width) less the bottom of the density-500 box, mean over the last 0.5 s, against "
               "Archimedes' 0.1 m; placed: let go at that draft; dropped: let go 2.5 cm higher, after it has "
               "heaved for 4 s; rise: the largest displacement of the density-1000 box held under water "
               "(the heave itself: heave_decay2d, in open water)")
    path = os.path.join(CASES, "validation", "floating_still2d.yaml")
    draft = 0.1
    r.panel("t [s]", "centre of the light box - still-water level [m]", "heave")
    for dp in ((0.025,) if quick else (0.025, 0.0125, 0.00625)):
        for start, end in (("placed", 1.5), ("dropped", 4.0)):
            lift = 0.025 if start == "dropped" else 0.0  # a whole number of dp: no gap under the box
            case, sim = run_case(path, os.path.join(out, f"{start}_dp{dp:g}"),
                                 {"dp": dp, "time.end": end, "geometry.2.floating.box": {"min": [0.3, 0.3 + lift],
                                                                                          "max": [0.6, 0.5 + lift]}})
            r.ran(case, sim)
            sim.run()
            rows = bodies(case)
            t = rows["time"]
            level = still_level(case, sim)
            late = t >= end - 0.5
            measured = level - (rows["light_y"][late].mean() - 0.1)
            r.row(f"draft [m], {start}, dp = {dp:g}", measured, draft, abs(measured / draft - 1))
            if start == "placed":
                r.row(f"rise of the neutral box [m], dp = {dp:g}", float(np.abs(rows["neutral_y"] - 0.15).max()))
            r.curve(f"{start}, dp = {dp:g}", t, rows["light_y"] - level)
    return r


def heave_decay2d(quick, out):
    from taichisph.validation import radiation

    r = Result("heave_decay2d", "A box's heave decay in open water (cases/validation/heave_decay2d.yaml)",
               "the box let go from rest 2.4 cm above its floating position; period: the time of its first "
               "crest after release; swings: release to first trough, to first crest, to second trough, "
               "each against the one before (the decay per half period); with dynamic boundaries (DBC) and "
               "modified ones (mDBC) on the tank and the box, and with mDBC let go 4.8 cm above (release / draft "
               "0.48, the heave amplitude of floating_box2d's box in its waves); against linear potential theory "
               "(taichisph/validation/radiation.py: added mass and damping by matched eigenfunctions, Cummins' "
               "equation in time) from the same height above the still-water level, which leaves out the "
               "water's viscosity, the flow's separation at the box's corners and the motion's "
               "nonlinearity (release height / draft = 0.24 and 0.48)")
    r.panel("t [s]", "centre of the box - still-water level [m]", "heave after release")
    spelling = {"dbc": "DBC", "mdbc": "mDBC", "mdbc_high": "mDBC, let go twice as high"}
    high = {"geometry.2.floating.box": {"min": [-0.15, 0.35], "max": [0.15, 0.55]}}  # 4.8 cm above
    theories = {}
    for dp, boundary in itertools.product((0.025,) if quick else (0.025, 0.0125), ("dbc", "mdbc", "mdbc_high")):
        case, sim = run_case(os.path.join(CASES, "validation", "heave_decay2d.yaml"),
                             os.path.join(out, f"{boundary}_dp{dp:g}"),
                             {"dp": dp, "physics.boundary": boundary[:4], **(high if boundary == "mdbc_high" else {})})
        r.ran(case, sim)
        sim.run()
        rows = bodies(case)
        t, x = rows["time"], rows["box_y"] - still_level(case, sim)
        theory_t = np.arange(0.0, t[-1], 0.002)
        theory = radiation.heave_decay(theory_t, x[0], *LIGHT_BOX)  # linear: the same decay at any height
        measured, expected = heave_measures(t, x), heave_measures(theory_t, theory)
        for key, label in (("period", "period [s]"), ("second", "second swing / first"),
                           ("third", "third swing / second")):
            r.row(f"{label}, {spelling[boundary]}, dp = {dp:g}", measured[key], expected[key],
                  abs(measured[key] / expected[key] - 1))
        r.curve(f"taichisph, {spelling[boundary]}, dp = {dp:g}", t, x)
        theories[f"linear potential theory, let go {100 * x[0]:.1f} cm above"] = (theory_t, theory)
    for label, (theory_t, theory) in theories.items():
        r.curve(label, theory_t, theory, "--")
    return r


BOX_WAVE = (1.2, 0.1)  # cases/floating_box2d.yaml's paddle: period [s], target height [m]
BOX_WINDOW = (5.0, 8.0)  # full waves at the box, before its reflection comes back from the paddle


def box_station(raw):
    """x of the floating box's centre in the raw floating_box2d case."""
    box = next(entry for entry in raw["geometry"] if "floating" in entry)["floating"]["box"]
    return 0.5 * (box["min"][0] + box["max"][0])


def floating_box2d_runs(dp):
    """The floating box's validation runs at one resolution, for dynamic and for modified
    boundaries: (boundary, (folder, overrides) of the flume without the box, a height gauge where
    the box's centre would be (the incident wave, as a laboratory calibrates it), (folder,
    overrides) of the box in it)."""
    with open(os.path.join(CASES, "floating_box2d.yaml")) as f:
        raw = yaml.safe_load(f)
    empty = {"geometry": [entry for entry in raw["geometry"] if "floating" not in entry],
             "gauges": [{"type": "height", "name": "H_box", "at": [box_station(raw)]}]}
    runs = []
    for boundary in ("dbc", "mdbc"):
        common = {"dp": dp, "time.end": BOX_WINDOW[1], "physics.boundary": boundary}
        runs.append((boundary, (f"empty_{boundary}_dp{dp:g}", {**common, **empty}), (f"{boundary}_dp{dp:g}", common)))
    return runs


def floating_box2d(quick, out):
    from taichisph.validation import radiation
    from taichisph.bodies import waves

    period, target = BOX_WAVE
    omega = 2 * math.pi / period
    r = Result("floating_box2d",
               "A free box in regular waves (cases/floating_box2d.yaml, the set-up of Ren et al. 2015)",
               f"over t = {BOX_WINDOW[0]:g} - {BOX_WINDOW[1]:g} s (full waves at the box, before its reflection "
               "returns from the paddle); incident wave: the same flume without the box, with the same "
               "boundaries, at the box's centre (x = 2.49 m): the mean height of its whole waves (zero "
               "up-crossings) and twice its first harmonic's amplitude (least squares with the second and "
               "third); the box's heave, surge (less its drift, a straight line) and roll: their first "
               "harmonic's amplitude, the heave against "
               "linear potential theory's response to the incident first harmonic (taichisph/validation/radiation.py: "
               "added mass, damping and, by Haskind's relation, the exciting force of the box at its draft; "
               f"{radiation.heave_response(omega, *LIGHT_BOX):.3f} of the wave's amplitude at T = {period:g} s), "
               "which leaves out the wave's steepness (H / L = 0.05) and the box's large motion; drift: the "
               "surge displacement at the end; with dynamic (DBC) and modified (mDBC) boundaries; no "
               "measurement shipped (Ren et al. 2015, \"Nonlinear simulations of wave-induced motions of a "
               "freely floating body using WCSPH method\", Applied Ocean Research 50, plot theirs)")
    r.panel("t [s]", "[m] or [rad]", "the box's motion")
    for dp in ((0.02,) if quick else (0.02, 0.01)):
        for boundary, (empty, empty_overrides), (folder, overrides) in floating_box2d_runs(dp):
            label = f"{'mDBC' if boundary == 'mdbc' else 'DBC'}, dp = {dp:g}"
            case, sim = run_case(os.path.join(CASES, "floating_box2d.yaml"), os.path.join(out, empty), empty_overrides)
            r.ran(case, sim)
            sim.run()
            data = gauges(case)
            w = data["time"] >= BOX_WINDOW[0]
            t, eta = data["time"][w], data["H_box"][w] - case.physics.hswl
            height = float(waves.wave_heights(t, eta).mean())
            incident = float(waves.harmonic_amplitudes(t, eta, omega, 3)[0])
            r.row(f"incident wave height at the box [m], {label}", height, target, abs(height / target - 1))
            r.row(f"incident first-harmonic height [m], {label}", 2 * incident, target, abs(2 * incident / target - 1))
            case, sim = run_case(os.path.join(CASES, "floating_box2d.yaml"), os.path.join(out, folder), overrides)
            r.ran(case, sim)
            sim.run()
            rows = bodies(case)
            w = rows["time"] >= BOX_WINDOW[0]
            t = rows["time"][w]
            first = lambda x: float(waves.harmonic_amplitudes(t, x, omega, 3)[0])  # noqa: E731
            heave, expected = first(rows["box_y"][w]), radiation.heave_response(omega, *LIGHT_BOX) * incident
            r.row(f"heave amplitude [m], {label}", heave, expected, abs(heave / expected - 1))
            surge = rows["box_x"][w] - np.polyval(np.polyfit(t, rows["box_x"][w], 1), t)
            r.row(f"surge amplitude [m], {label}", first(surge))
            r.row(f"surge drift at the end [m], {label}", float(rows["box_x"][-1] - rows["box_x"][0]))
            r.row(f"roll amplitude [rad], {label}", first(rows["box_angle"][w]))
            for column, motion in (("box_y", "heave"), ("box_x", "surge"), ("box_angle", "roll")):
                r.curve(f"{motion}, {label}", rows["time"], rows[column] - rows[column][0])
    return r


def standing_wave(quick, out):
    from taichisph.bodies import waves

    amplitude, length, depth, g = 0.05, 2.4, 0.4, 9.81
    k = 2 * math.pi / length
    omega = math.sqrt(g * k * math.tanh(k * depth))
    period = 2 * math.pi / omega
    group = waves.group_velocity(period, depth, g)
    r = Result("standing_wave", "A standing wave in a periodic channel (cases/validation/standing_wave2d.yaml)",
               f"L = {length:g} m, d = {depth:g} m, a = {amplitude:g} m; period: mean zero up-crossing period at "
               "the crest over t >= 0.5 s, against linear theory; decay rate: the slope against t of log of the "
               "crest's first-harmonic amplitude over windows one period long, half a period apart, where "
               "water's own viscosity gives 2 nu k^2 = "
               f"{2e-6 * k * k:.1e} /s; loss per wavelength: the height a progressive wave of this period "
               f"would lose travelling one wavelength at the group velocity ({group:.2f} m/s) at that rate")
    r.panel("t [s]", "surface at the crest [m]", "the crest's elevation")
    settings = [(0.02, 1.0), (0.02, 1.5)] if quick else [(0.02, 1.0), (0.02, 1.5), (0.0125, 1.5), (0.01, 1.5)]
    for dp, coefh in settings:
        floor = -math.ceil(2 * coefh * math.sqrt(2) - 1e-9) * dp  # the floor as deep as the support 2h
        case, sim = run_case(os.path.join(CASES, "validation", "standing_wave2d.yaml"),
                             os.path.join(out, f"dp{dp:g}_h{coefh:g}"),
                             {"dp": dp, "physics.coefh": coefh, "domain.min": [0, floor],
                              "geometry.1.boundary.box.min": [0, floor]})
        r.ran(case, sim)
        sim.set_fluid(velocity=lambda x: ref.standing_wave_velocity(x, amplitude, k, depth, 1.2))
        sim.run()
        data = gauges(case)
        t, eta = data["time"], data["crest"] - depth
        label = f"dp = {dp:g} m, coefh {coefh:g}"
        late = t >= 0.5
        measured = float(np.diff(waves.up_crossings(t[late], eta[late])).mean())
        r.row(f"period [s], {label}", measured, period, abs(measured / period - 1))
        times, heights = first_harmonic(t, eta, omega)
        rate = -float(np.polyfit(times, np.log(heights), 1)[0])
        r.row(f"decay rate [1/s], {label}", rate)
        r.row(f"loss of height per wavelength, {label}", 1 - math.exp(-rate * length / group))
        r.curve(label, t, eta)
    return r


VALIDATIONS = {"hydrostatic": hydrostatic, "poiseuille": poiseuille, "taylor_green": taylor_green,
               "dambreak2d": dambreak2d, "lobovsky2d": lobovsky2d, "yeh_petroff3d": yeh_petroff3d,
               "spheric2": spheric2, "spheric2_section2d": spheric2_section2d, "wave_flume2d": wave_flume2d,
               "irregular_flume2d": irregular_flume2d, "floating_still2d": floating_still2d,
               "heave_decay2d": heave_decay2d, "floating_box2d": floating_box2d, "standing_wave": standing_wave}
STUDIES = {"spheric2": spheric2_study}  # --study: a longer study in place of the case's run
SECTIONS = [s for name in VALIDATIONS for s in (name, f"{name}_study" if name in STUDIES else None) if s]


def result_name(name, study):
    return f"{name}_study" if study and name in STUDIES else name


def plot(result, path):
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(result.panels)
    cols = min(n, 2)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.4 * cols, 4.2 * rows), dpi=110, squeeze=False)
    for ax, (title, xlabel, ylabel, ylim, curves) in zip(axes.flat, result.panels):
        for label, x, y, style in curves:
            ax.plot(x, y, style, label=label, markersize=3, linewidth=1)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title, fontsize=9)
        if ylim:
            ax.set_ylim(*ylim)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("\n".join(textwrap.wrap(result.title, 60 * cols)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def markdown(result, image, quick, seconds):
    fmt = lambda v: "" if v is None else f"{v:.5g}"  # noqa: E731
    pct = lambda e: "" if e is None else f"{100 * e:.2f} %"  # noqa: E731
    name = result.name.replace("_study", " --study")
    command = f"python tools/validate.py {'--quick ' if quick else ''}{'--resume ' if RESUME else ''}{name}"
    took = f"{seconds:.0f} s on {os.cpu_count()} cores" + (" for what was left of its runs" if RESUME else "")
    lines = [f"## {result.title}", "",
             f"`{command}`, {time.strftime('%Y-%m-%d')}, {'; '.join(dict.fromkeys(result.resolutions))}; "
             f"{took}.", "", result.definition, "",
             "| measure | taichisph | reference | error |", "|---|---|---|---|"]
    lines += [f"| {m} | {fmt(s)} | {fmt(rf)} | {pct(e)} |" for m, s, rf, e in result.rows]
    if image:
        lines += ["", f"![{result.name}]({image})"]
    return "\n".join(lines) + "\n"


REPORT_INTRO = """# Validation

Each physical behaviour of taichisph is measured against an exact solution or a published
experiment. `tools/validate.py` runs the cases below, writes a table of error measures (each
defined under its heading) and a plot per case, and gathers them into one report; the tests in
`tests/` run the same comparisons at coarser resolution with tolerances, on every change.

Every section names the command that produced it, the date, the resolution (dp and particle count)
and the time it took. The measurements come with the package (`taichisph/data/`, each file with
its source); for the 3D dam break on a column (Yeh & Petroff) none are shipped, so its table gives
the model's own figures. `--quick` runs coarse resolutions (some hours on 2 cores, most of them the wave flumes); without it the
resolutions are those of the published comparisons (hours; SPHERIC test 2 about half a day).
`python tools/validate.py --quick --docs` rewrites this page and its figures in `docs/validation/`.
`--resume` continues runs that were stopped, from their checkpoints.
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", choices=[[]] + list(VALIDATIONS), default=[],
                        help="cases to run (default: all)")
    parser.add_argument("--quick", action="store_true", help="coarse resolution (some hours for all cases)")
    parser.add_argument("--out", default=os.path.join("out", "validation"),
                        help="the runs' outputs, and the report unless --docs")
    parser.add_argument("--docs", action="store_true",
                        help="write the report to docs/validation.md and its figures to docs/validation/")
    parser.add_argument("--study", action="store_true",
                        help="spheric2: the convergence study (its settings at dp 0.05-0.02; about a day on 2 cores) "
                             "instead of the single run")
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument("--resume", action="store_true",
                        help="continue each run from the newest checkpoint in its folder (a finished run is "
                             "read back, not rerun, whatever version of the code wrote it)")
    args = parser.parse_args(argv)
    global RESUME
    RESUME = args.resume
    names = args.names or list(VALIDATIONS)
    figures = os.path.join(ROOT, "docs", "validation") if args.docs else args.out
    report = os.path.join(ROOT, "docs", "validation.md") if args.docs else os.path.join(args.out, "README.md")
    os.makedirs(figures, exist_ok=True)
    for name in names:
        start = time.perf_counter()
        run = STUDIES[name] if args.study and name in STUDIES else VALIDATIONS[name]
        section_name = result_name(name, args.study)  # a study's section sits beside the case's
        result = run(args.quick, os.path.join(args.out, "runs", section_name))
        image = None if args.no_plots else plot(result, os.path.join(figures, f"{section_name}.png"))
        link = image and os.path.relpath(image, os.path.dirname(report))
        section = markdown(result, link, args.quick, time.perf_counter() - start)
        with open(os.path.join(figures, f"{section_name}.md"), "w") as f:
            f.write(section)
        print(section, flush=True)
    sections = [open(os.path.join(figures, f"{n}.md")).read() for n in SECTIONS
                if os.path.exists(os.path.join(figures, f"{n}.md"))]
    with open(report, "w") as f:  # every case run so far, the newest run of each
        f.write(REPORT_INTRO + "\n" + "\n".join(sections))
    print(f"report: {report}")


if __name__ == "__main__":
    main()
