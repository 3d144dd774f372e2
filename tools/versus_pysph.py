"""taichisph against a reference code run beside it, in the same rounds: a ratio holds where the
machine's speed does not (on a shared machine the hypervisor's steal moves both codes' wall rates
by up to 2x within hours; see tools/bench.py).

The reference is PySPH (Ramachandran et al. 2021): of the codes taichisph is compared with, the one that
installs from PyPI. Its own 3D dam break, `pysph run dam_break_3d` (the SPHERIC test 2 tank, 143,051
particles at its default dx = 0.02 m, WCSPH, Wendland quintic, h = 1.3 dx, EPEC integrator: two
evaluations a step over about 74 neighbours each, 4/3 pi (2.6 dx)^3, so about 148 pair evaluations
per particle-step against the comparison case's 163.5), with OpenMP on the same cores. Each round
runs PySPH for 5 and for 25 steps and takes its rate from the difference (so that its start-up, its first neighbour
search and its output drop out), then taichisph's comparison case (cases/bench/dambreak3d_dsph.yaml,
as tools/bench.py measures it), and prints both codes' wall rates, the machine's steal share during
each, and two ratios: of the wall rates, and of the CPU-time rates (particle-steps per second of
each code's CPU time, times its threads: PySPH's OpenMP takes every core), which the steal moves
far less (9 rounds here: 2.17-2.50 against 1.80-2.72 for the wall ratio); at the end the medians.

Issue #4 puts PySPH's 3D dam break at about 230k particle-steps/s and DualSPHysics 5.4's CPU build
at 230k-257k on the comparison case on this kind of machine, and the goal at 500k: about 2.2x PySPH.

    python -m venv /tmp/pysph && /tmp/pysph/bin/pip install pysph     # needs a C compiler; minutes
    python tools/versus_pysph.py --pysph /tmp/pysph/bin/pysph --rounds 5
"""
import argparse
import os
import resource
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench  # noqa: E402

COMPARISON_CASE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                               "cases", "bench", "dambreak3d_dsph.yaml")
SHORT, LONG = 5, 25  # PySPH steps: the rate is taken over the LONG - SHORT steps in between


def pysph_run(pysph, steps, workdir):
    """(particles, seconds of PySPH's own "Run took") of `steps` steps of its 3D dam break."""
    run = subprocess.run([pysph, "run", "dam_break_3d", "--openmp", "--max-steps", str(steps), "--disable-output",
                          "-d", os.path.join(workdir, "out")], capture_output=True, text=True, cwd=workdir)
    took = re.search(r"Run took: ([0-9.]+) secs", run.stdout)
    total = re.search(r"Total: ([0-9]+)", run.stdout)
    if run.returncode != 0 or not took or not total:
        raise SystemExit(f"{pysph} run dam_break_3d failed (exit {run.returncode}):\n{run.stdout[-2000:]}"
                         f"{run.stderr[-2000:]}")
    return int(total.group(1)), float(took.group(1))


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def pysph_rate(pysph, workdir):
    """PySPH's particle-steps per second over LONG - SHORT steps, of wall time and of CPU time
    (times the cores), and the steal share meanwhile."""
    machine, cpu_start = bench.cpu_jiffies(), children_cpu_seconds()
    n, short = pysph_run(pysph, SHORT, workdir)
    cpu_middle = children_cpu_seconds()
    _, long = pysph_run(pysph, LONG, workdir)
    cpu_short, cpu_long = cpu_middle - cpu_start, children_cpu_seconds() - cpu_middle
    steps = n * (LONG - SHORT)
    return (steps / (long - short), steps * os.cpu_count() / (cpu_long - cpu_short),
            bench.steal_share(machine, bench.cpu_jiffies()))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pysph", required=True, help="the pysph command (e.g. a venv's bin/pysph)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--steps", type=int, default=10, help="taichisph's timed steps per round")
    parser.add_argument("--threads", type=int, default=2, help="taichisph's threads (PySPH's OpenMP takes all)")
    args = parser.parse_args()
    overrides = {"solver.arch": "cpu"}
    dp = bench.spacing_for(0, overrides, COMPARISON_CASE)
    wall_ratios, cpu_ratios = [], []
    print(f"{'':>5} {'PySPH p-steps/s':>27} {'taichisph p-steps/s':>27} {'taichisph / PySPH':>18}")
    print(f"{'round':>5} {'wall':>10} {'steal':>5} {'cpu':>10} {'wall':>10} {'steal':>5} {'cpu':>10} "
          f"{'wall':>8} {'cpu':>9}")
    with tempfile.TemporaryDirectory() as workdir:
        pysph_run(args.pysph, 1, workdir)  # compiles PySPH's kernels on a first use
        for k in range(args.rounds):
            wall, cpu, steal = pysph_rate(args.pysph, workdir)
            ours = bench.measure(dp, args.threads, args.steps, overrides, COMPARISON_CASE)
            wall_ratios.append(ours["particle_steps_per_s"] / wall)
            cpu_ratios.append(ours["cpu_particle_steps_per_s"] / cpu)
            print(f"{k + 1:>5} {wall:>10,.0f} {100 * steal:>4.0f}% {cpu:>10,.0f} "
                  f"{ours['particle_steps_per_s']:>10,.0f} {100 * ours['steal']:>4.0f}% "
                  f"{ours['cpu_particle_steps_per_s']:>10,.0f} {wall_ratios[-1]:>8.2f} {cpu_ratios[-1]:>9.2f}",
                  flush=True)
    for name, ratios in (("wall", wall_ratios), ("CPU-time", cpu_ratios)):
        print(f"taichisph / PySPH, {name} rates: median {statistics.median(ratios):.2f}, "
              f"range {min(ratios):.2f}-{max(ratios):.2f} over {len(ratios)} rounds")


if __name__ == "__main__":
    main()
