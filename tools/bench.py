"""Benchmark: the 3D dam break (cases/dambreak3d.yaml) at sizes near the given particle counts,
for each thread count, printing particle-steps per second, neighbours per particle, and the time
per stage (NL, PI, SU). Speed is measured here, never asserted in tests.

    python tools/bench.py                      # ~100k and ~300k particles, 1 and 2 threads
    python tools/bench.py --sizes 50000 --threads 2 --steps 10
    python tools/bench.py --case cases/bench/dambreak3d_dsph.yaml --sizes 0   # the case's own dp

The first steps (kernel compilation, first touches) are run before the clock starts. Compare
variants as ratios within one run: the machines are shared and noisy.
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import taichisph as ts  # noqa: E402
from taichisph.case import parse_override  # noqa: E402
from taichisph.geometry import build_particles  # noqa: E402

CASE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cases", "dambreak3d.yaml")


def spacing_for(target, overrides, path=CASE):
    """The dp whose particle count is nearest `target` (the count goes as dp^-3 for a fixed layer
    count, so a few secant steps on log(count) settle it)."""
    dp = ts.load_case(path, overrides).dp
    if not target:
        return dp
    for _ in range(6):
        n = build_particles(ts.load_case(path, {**overrides, "dp": dp})).n
        dp *= (n / target) ** (1 / 3)
    return dp


def neighbours_per_particle(sim):
    import taichi as ti

    count = ti.field(ti.i32, sim.state.capacity)
    id_sum = ti.field(ti.i32, sim.state.capacity)
    sim.grid.count_neighbours(count, id_sum)
    n_live, n_fluid = sim.state.counts()
    return float(count.to_numpy()[:n_fluid].mean())


def measure(dp, threads, steps, overrides, path=CASE):
    case = ts.load_case(path, {**overrides, "dp": dp, "solver.threads": threads})
    sim = ts.Simulation(case, outputs=False)
    for _ in range(3):  # compile and warm up
        sim.step()
    sim.timers.seconds = dict.fromkeys(sim.timers.seconds, 0.0)
    start = time.perf_counter()
    for _ in range(steps):
        sim.step()
    wall = time.perf_counter() - start
    n_live, n_fluid = sim.state.counts()
    per_step = {k: 1e3 * v / steps for k, v in sim.timers.seconds.items() if k != "output"}
    evaluations = 2 if case.solver.integrator == "symplectic" else 1
    nbrs = neighbours_per_particle(sim)
    return {
        "particles": n_live, "fluid": n_fluid, "threads": threads, "dp": dp,
        "particle_steps_per_s": n_live * steps / wall,
        "neighbours": nbrs,
        "pairs_per_s": n_fluid * nbrs * evaluations * steps / (sim.timers.seconds["PI"] or 1e-12),
        "ms_per_step": 1e3 * wall / steps, **{f"{k}_ms": v for k, v in per_step.items()},
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default=CASE, help="the case file (default: the 3D dam break)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000, 300_000],
                        help="target particle counts; 0: the case's own dp")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--arch", default="cpu", choices=["cpu", "cuda", "auto"])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="case overrides, e.g. --set solver.cell=h")
    args = parser.parse_args(argv)
    overrides = {"solver.arch": args.arch}
    overrides.update(dict(parse_override(s) for s in args.set))
    header = (f"{'particles':>10} {'fluid':>8} {'thr':>3} {'p-steps/s':>11} {'nbrs':>6} {'pairs/s':>9} "
              f"{'ms/step':>8} {'NL ms':>7} {'PI ms':>8} {'SU ms':>7}")
    print(f"{args.case}, {args.steps} steps, overrides {overrides}")
    print(header)
    for size in args.sizes:
        dp = spacing_for(size, overrides, args.case)
        for threads in args.threads:
            r = measure(dp, threads, args.steps, overrides, args.case)
            print(f"{r['particles']:>10} {r['fluid']:>8} {r['threads']:>3} {r['particle_steps_per_s']:>11,.0f} "
                  f"{r['neighbours']:>6.1f} {r['pairs_per_s'] / 1e6:>8.1f}M {r['ms_per_step']:>8.1f} "
                  f"{r['NL_ms']:>7.1f} {r['PI_ms']:>8.1f} {r['SU_ms']:>7.1f}", flush=True)


if __name__ == "__main__":
    np.set_printoptions(precision=4)
    main()
