"""Validation runs: the physics against exact solutions and experiments, as a report folder with a
Markdown table of error measures (each with its definition) and a PNG plot per case.

    python tools/validate.py --quick                 # all cases, coarse: a few minutes on 2 cores
    python tools/validate.py dambreak2d poiseuille   # chosen cases, full resolution (long)
    python tools/validate.py --quick --out report/   # where the report goes (default out/validation)

Plots need matplotlib (`pip install -e ".[validate]"`); without it the tables are still written.
Cases: hydrostatic, poiseuille, taylor_green, dambreak2d (three resolutions). The reference data
are read from ../shared/validation (TAICHISPH_VALIDATION_DIR overrides).
"""
import argparse
import math
import os
import sys
import time

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import taichisph as ts  # noqa: E402
from taichisph import references as ref  # noqa: E402
from taichisph.case import case_from_dict  # noqa: E402

CASES = os.path.join(ROOT, "cases")
QUIET = {"solver.arch": "auto", "output.progress_every": 0, "output.vtk": False, "output.hdf5": False,
         "output.frames": False}


class Result:
    """One case's table rows (measure, simulated, reference, error) and what to plot."""

    def __init__(self, name, title, definition):
        self.name, self.title, self.definition = name, title, definition
        self.rows, self.curves = [], []  # curves: (label, x, y, style)
        self.axes = ("", "")

    def row(self, measure, simulated, reference, error):
        self.rows.append((measure, simulated, reference, error))


def run_case(path, out, overrides):
    case = ts.load_case(path, overrides={**QUIET, "output.dir": out, **overrides})
    return case, ts.Simulation(case, overwrite=True)


def gauges(case):
    return np.genfromtxt(os.path.join(case.output.dir, "gauges.csv"), delimiter=",", names=True)


def hydrostatic(quick, out):
    r = Result("hydrostatic", "Hydrostatic tank (cases/still_water.yaml)",
               "error = |mean P over t >= 0.5 s - rho0 g depth| / (rho0 g depth)")
    case, sim = run_case(os.path.join(CASES, "still_water.yaml"), out,
                         {"time.end": 1.0} if quick else {"dp": 0.01, "time.end": 2.0})
    sim.run()
    data = gauges(case)
    late = data["time"] >= 0.5
    for g in case.gauges:
        if g.type == "pressure":
            depth = 0.5 - g.at[1]
            expected = 1000 * 9.81 * depth
            mean = float(data[g.name.replace(".", "")][late].mean())
            r.row(f"P at depth {depth:.2f} m [Pa]", mean, expected, abs(mean - expected) / expected)
            r.curves.append((f"depth {depth:.2f} m", data["time"], data[g.name.replace(".", "")], "-"))
            r.curves.append((None, data["time"], np.full(len(data), expected), "k:"))
    r.axes = ("t [s]", "P [Pa]")
    return r


def poiseuille(quick, out):
    nu, force, width = 1e-6, 2e-4, 1e-3
    r = Result("poiseuille", "Transient Poiseuille flow (cases/validation/poiseuille.yaml)",
               "error = max over particles |u - u_series| / u_max,steady; walls at the first wall-particle "
               "rows (width L + dp)")
    case, sim = run_case(os.path.join(CASES, "validation", "poiseuille.yaml"), out,
                         {} if quick else {"dp": 2.5e-5})
    w = width + case.dp
    u_max = force * w ** 2 / (8 * nu)
    for t in (0.0225, 0.045, 0.1125, 0.225, 1.0):
        sim.run(until=t)
        p = sim.particles()
        fluid = p["kind"] == 0
        y = p["pos"][fluid, 1] + case.dp / 2
        u = p["vel"][fluid, 0]
        exact = ref.poiseuille_velocity(y, sim.time, w, nu, force)
        r.row(f"u(y) at t = {sim.time:.4f} s", float(u.max()), float(exact.max()), float(np.abs(u - exact).max() / u_max))
        order = np.argsort(y)
        r.curves.append((f"t = {t:g} s", u[order] * 1e6, y[order] * 1e3, "o"))
        yy = np.linspace(0, w, 100)
        r.curves.append((None, ref.poiseuille_velocity(yy, sim.time, w, nu, force) * 1e6, yy * 1e3, "k-"))
    r.axes = ("u [um/s]", "y [mm]")
    return r


def taylor_green(quick, out):
    r = Result("taylor_green", "Taylor-Green vortex, Re = 100 (cases/validation/taylor_green.yaml)",
               "error = abs(max speed - exp(-8 pi^2 t / Re)) / exp(-8 pi^2 t / Re)")
    case, sim = run_case(os.path.join(CASES, "validation", "taylor_green.yaml"), out,
                         {"time.end": 0.5} if quick else {"dp": 0.01})
    sim.set_fluid(velocity=ref.taylor_green_velocity, pressure=ref.taylor_green_pressure)
    times, speeds = [0.0], [1.0]
    for t in np.arange(0.1, case.time.end + 1e-9, 0.1):
        sim.run(until=t)
        times.append(sim.time)
        speeds.append(float(np.linalg.norm(sim.particles()["vel"], axis=1).max()))
        exact = math.exp(-8 * math.pi ** 2 * sim.time / 100)
        r.row(f"max speed at t = {sim.time:.2f} s", speeds[-1], exact, abs(speeds[-1] - exact) / exact)
    tt = np.linspace(0, case.time.end, 100)
    r.curves = [("taichisph", np.array(times), np.array(speeds), "o"),
                ("exp(-8 pi^2 t/Re)", tt, np.exp(-8 * math.pi ** 2 * tt / 100), "k-")]
    r.axes = ("t [s]", "max|u| [m/s]")
    return r


def dambreak2d(quick, out):
    r = Result("dambreak2d", "2D dam break, n^2 = 2, against Martin & Moyce (1952)",
               "error = largest |Z - Z_MM| / Z_MM over 1 <= T <= 3 at the best gate shift dT in [0, 0.2]; "
               "Z = x_front/L, T = t sqrt(2g/L); the obstacle of cases/dambreak2d.yaml removed")
    raw = yaml.safe_load(open(os.path.join(CASES, "dambreak2d.yaml")))
    raw["geometry"] = [g for g in raw["geometry"] if g.get("name") != "obstacle"]
    raw["gauges"] = [{"type": "front", "name": "front"}]
    for dp in ((0.08, 0.04, 0.02) if quick else (0.02, 0.01, 0.005)):
        case = case_from_dict(raw, {**QUIET, "dp": dp, "time.gauge_every": 0.005,
                                    "output.dir": os.path.join(out, f"dp{dp:g}")})
        sim = ts.Simulation(case, overwrite=True)
        sim.run(until=3.05 / math.sqrt(2 * 9.81))
        data = gauges(case)
        error, shift = ref.front_error(data["time"], data["front"])
        r.row(f"front, dp = L/{1 / dp:.0f} (shift dT = {shift:.2f})", float(data["front"][-1]), None, error)
        r.curves.append((f"dp = L/{1 / dp:.0f}", data["time"] * math.sqrt(2 * 9.81), data["front"], "-"))
    mm = ref.read_csv("mm1952_n2eq2_front_table.csv")
    ko = ref.read_csv("ko1996_front_exp_digitised_pysph.csv")
    r.curves += [("Martin & Moyce 1952", mm["T"], mm["Z"], "ks"), ("Koshizuka & Oka 1996", ko["T"], ko["Z"], "k^")]
    r.axes = ("T = t sqrt(2g/L)", "Z = x/L")
    return r


VALIDATIONS = {"hydrostatic": hydrostatic, "poiseuille": poiseuille, "taylor_green": taylor_green,
               "dambreak2d": dambreak2d}


def plot(result, path):
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120)
    for label, x, y, style in result.curves:
        ax.plot(x, y, style, label=label, markersize=3)
    ax.set_xlabel(result.axes[0])
    ax.set_ylabel(result.axes[1])
    ax.set_title(result.title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def markdown(result, image):
    fmt = lambda v: "" if v is None else f"{v:.5g}"  # noqa: E731
    lines = [f"## {result.title}", "", result.definition, "",
             "| measure | taichisph | reference | error |", "|---|---|---|---|"]
    lines += [f"| {m} | {fmt(s)} | {fmt(rf)} | {100 * e:.2f} % |" for m, s, rf, e in result.rows]
    if image:
        lines += ["", f"![{result.name}]({os.path.basename(image)})"]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", choices=[[]] + list(VALIDATIONS), default=[],
                        help="cases to run (default: all)")
    parser.add_argument("--quick", action="store_true", help="coarse resolution, a few minutes")
    parser.add_argument("--out", default=os.path.join("out", "validation"))
    parser.add_argument("--no-plots", action="store_true")
    args = parser.parse_args(argv)
    names = args.names or list(VALIDATIONS)
    os.makedirs(args.out, exist_ok=True)
    sections = []
    for name in names:
        start = time.perf_counter()
        result = VALIDATIONS[name](args.quick, os.path.join(args.out, "runs", name))
        image = None if args.no_plots else plot(result, os.path.join(args.out, f"{name}.png"))
        sections.append(markdown(result, image))
        print(sections[-1], f"({time.perf_counter() - start:.0f} s)\n", flush=True)
    mode = "quick (coarse)" if args.quick else "full"
    report = os.path.join(args.out, "README.md")
    with open(report, "w") as f:
        f.write(f"# taichisph validation report, {mode} runs\n\n" + "\n".join(sections))
    print(f"report: {report}")


if __name__ == "__main__":
    main()
