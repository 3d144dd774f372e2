"""Validation runs: the physics against exact solutions and experiments, as a report folder with a
Markdown table of error measures (each with its definition) and a PNG plot per case. Each case's
section is kept in <case>.md, so README.md gathers the newest run of every case run into the
folder (running one case updates its section only).

    python tools/validate.py --quick                 # all cases, coarse: some hours on 2 cores
    python tools/validate.py dambreak2d poiseuille   # chosen cases, full resolution (long)
    python tools/validate.py --quick --out report/   # where the report goes (default out/validation)
    python tools/validate.py --quick --docs          # the report as docs/validation.md
    python tools/validate.py --resume wave_flume2d   # go on with interrupted runs (checkpoints)
    python tools/validate.py --tier test floating_still2d  # the tests' coarse runs, in minutes

Plots need matplotlib (`pip install -e ".[validate]"`); without it the tables are still written.
Cases: hydrostatic, poiseuille, taylor_green, dambreak2d (front and residual height at three
resolutions), lobovsky2d (wall pressure), yeh_petroff3d (force on a column, velocity; no data
shipped), spheric2 (Kleefsman et al. 2005: arrivals, heights and box pressures against the
experiment; `spheric2 --study`: the same at dp 0.05-0.02 for three settings), spheric2_section2d
(its column released in the tank's 2D section: the converged arrivals and the reservoir's drawdown),
wave_flume2d (a piston's and a flap's waves: period, height at one and two wavelengths, reflection),
irregular_flume2d (a JONSWAP sea from a piston against linear theory at the gauges), solitary2d
(a solitary wave from Goring's piston: its crest's height and celerity over 10 depths), focused2d
(a focused wave group: where and when it focuses, its crest), second_harmonic2d (the free second
harmonic a piston sheds, driven to first and to second order),
floating_still2d (a floating box's draft, placed and after a drop; a neutral box stays put),
heave_decay2d (a box's heave decay in open water against linear potential theory),
floating_box2d (a free box in waves: heave, surge, drift and roll), floating_box_small2d (the same box
in small waves, H / L = 0.02: its heave against linear theory), standing_wave (the method's own
damping of a gravity wave, against the smoothing length and dp).
Each case is a spec in taichisph/validation/specs/ (its case file, the runs of each tier, its
measures and their tolerances); the tests run the same specs' "test" tier.
The measurements come with the package (taichisph/data/, each file naming its source).
The full runs take days on 2 cores (spheric2 about half a day); --quick some hours, the wave flumes
(15 to 60 minutes each on 2 cores) the most.
"""
import argparse
import math
import os
import shutil
import sys
import textwrap
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from taichisph.validation.spec import TIERS, run_spec  # noqa: E402
from taichisph.validation.specs import SPECS, STUDIES  # noqa: E402

SECTIONS = [s for name in SPECS for s in (name, STUDIES[name].name if name in STUDIES else None) if s]


def plot(report, path):
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(report.panels)
    if n == 0:
        return None
    cols = min(n, 2)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.4 * cols, 4.2 * rows), dpi=110, squeeze=False)
    for ax, (title, xlabel, ylabel, ylim, curves) in zip(axes.flat, report.panels):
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
    fig.suptitle("\n".join(textwrap.wrap(report.spec.title, 60 * cols)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def markdown(report, image, command, seconds):
    """One spec's section: its title, the command, date, resolutions and time, the definition of
    its measures, and its table (a judged row's bound and whether it held)."""
    fmt = lambda v: "" if v is None else f"{v:.5g}"  # noqa: E731
    pct = lambda e: "" if e is None else f"{100 * e:.2f} %"  # noqa: E731
    verdict = lambda row: "" if row.tolerance is None else ("**no**" if row.failed else "yes")  # noqa: E731
    spec = report.spec
    lines = [f"## {spec.title}", "",
             f"`{command}`, {time.strftime('%Y-%m-%d')}, {'; '.join(report.resolutions)}; {seconds:.0f} s on "
             f"{os.cpu_count()} cores.", "", spec.definition, "",
             "| measure | taichisph | reference | error | bound | holds |", "|---|---|---|---|---|---|"]
    lines += [f"| {r.measure} | {fmt(r.simulated)} | {fmt(r.reference)} | {pct(r.error)} | {pct(r.tolerance)} | "
              f"{verdict(r)} |" for r in report.rows]
    if image:
        lines += ["", f"![{spec.name}]({image})"]
    return "\n".join(lines) + "\n"


REPORT_INTRO = """# Validation

Each physical behaviour of taichisph is measured against an exact solution or a published
experiment. Each case is a spec (`taichisph/validation/specs/`): its case file, the runs of each
tier as overrides of that file, its measures and the tolerance each judged measure is held to.
`tools/validate.py` runs the cases below, writes a table of error measures (each defined under its
heading; a judged row shows its bound and whether it held) and a plot per case, and gathers them
into one report. The tests in `tests/` run the same specs at their "test" tier, coarser, on every
change.

Every section names the command that produced it, the date, the resolution (dp and particle count)
and the time it took. The measurements come with the package (`taichisph/data/`, each file with
its source); for the 3D dam break on a column (Yeh & Petroff) none are shipped, so its table gives
the model's own figures. `--quick` (the quick tier) runs coarse resolutions (some hours on 2 cores,
most of them the wave flumes); without it the resolutions are those of the published comparisons
(hours; SPHERIC test 2 about half a day); `--tier test` the tests' runs, for the cases that have
them. `python tools/validate.py --quick --docs` rewrites this page and its figures in
`docs/validation/`. `--resume` continues runs that were stopped, from their checkpoints. The
open boundaries' flows (open channels in 2D and 3D, Poiseuille flow through an inlet and an
outlet, waves through an inlet and on a current) are measured by `tools/open_flow.py`, in
[open_boundaries.md](open_boundaries.md)'s accuracy section.
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", choices=[[]] + list(SPECS), default=[], help="cases to run (default: all)")
    parser.add_argument("--quick", action="store_true", help="the quick tier: coarse (some hours for all cases)")
    parser.add_argument("--tier", choices=TIERS,
                        help="the tier to run (default: full, or quick with --quick); test: the tests' runs, for "
                             "the cases that have them")
    parser.add_argument("--out", default=os.path.join("out", "validation"),
                        help="the runs' outputs, and the report unless --docs")
    parser.add_argument("--cases", default=os.path.join(ROOT, "cases"), help="the folder of the case files")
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
    tier = args.tier or ("quick" if args.quick else "full")
    specs = [STUDIES[n] if args.study and n in STUDIES else SPECS[n] for n in args.names or SPECS]
    if args.tier == "test":
        specs = [spec for spec in specs if "test" in spec.tiers]
    figures = os.path.join(ROOT, "docs", "validation") if args.docs else args.out
    report_path = os.path.join(ROOT, "docs", "validation.md") if args.docs else os.path.join(args.out, "README.md")
    os.makedirs(figures, exist_ok=True)
    failed = []
    for spec in specs:
        start = time.perf_counter()
        report = run_spec(spec, tier, os.path.join(args.out, "runs", spec.name), args.cases, resume=args.resume)
        for name, produced in spec.keeps.items():
            shutil.copyfile(os.path.join(report.records[-1].case.output.dir, produced), os.path.join(args.out, name))
        image = None if args.no_plots else plot(report, os.path.join(figures, f"{spec.name}.png"))
        link = image and os.path.relpath(image, os.path.dirname(report_path))
        name = spec.name.replace("_study", " --study")
        option = {"test": ["--tier test"], "quick": ["--quick"], "full": []}[tier]
        command = " ".join(["python tools/validate.py"] + option
                           + (["--resume"] if args.resume else []) + [name])
        section = markdown(report, link, command, time.perf_counter() - start)
        with open(os.path.join(figures, f"{spec.name}.md"), "w") as f:
            f.write(section)
        print(section, flush=True)
        failed += [f"{spec.name}: {row.measure} (error {row.error}, bound {row.tolerance})" for row in report.failures]
    sections = [open(os.path.join(figures, f"{n}.md")).read() for n in SECTIONS
                if os.path.exists(os.path.join(figures, f"{n}.md"))]
    with open(report_path, "w") as f:  # every case run so far, the newest run of each
        f.write(REPORT_INTRO + "\n" + "\n".join(sections))
    print(f"report: {report_path}")
    if failed:
        print("outside their bounds:\n  " + "\n  ".join(failed))


if __name__ == "__main__":
    main()
