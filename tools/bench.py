"""Benchmark: the 3D dam break (cases/dambreak3d.yaml) at sizes near the given particle counts,
for each thread count, printing particle-steps per second, neighbours per particle, and the time
per stage (NL, PI, SU). Speed is measured here, never asserted in tests.

    python tools/bench.py                      # ~100k and ~300k particles, 1 and 2 threads
    python tools/bench.py --sizes 50000 --threads 2 --steps 10
    python tools/bench.py --case cases/bench/dambreak3d_dsph.yaml --sizes 0   # the case's own dp
    python tools/bench.py --study --steps 10   # every optimisation variant at 4 sizes, PNG plots
    python tools/bench.py --geometry           # a 1.3M-triangle sphere sampled onto 10M lattice nodes

Columns: particles (all, fluid and boundary), particle-steps per second (all particles over the
wall time of the steps), neighbours per fluid particle within 2h, pairs/s (fluid neighbour pairs
per second of PI, each ordered pair counted, so symmetric and gather compare as work done),
the time per stage, the bytes per particle of every stage's fields, the process's peak resident
memory so far over the particles (`peak B/p`: give --sizes in ascending order) and the seconds
the case took to build (`build s`: particles, fields, first neighbour list); `steal`, the share of the
machine's CPU time that its hypervisor gave to other guests during the steps (Linux /proc/stat; on
these shared machines 0-50 %, and what moves the wall figures by up to 2x within an hour), and
`cpu p-s/s`, particle-steps per second of this process's CPU time times the thread count: the rate
with the stolen time left out (other guests still share the host's cores and caches, so it moves
too, by up to a quarter where the wall rate moves by 2x): the figure to compare variants by. It
counts no time a thread waits, so it flatters a stage that runs on fewer threads than it has:
compare thread counts by the wall rate.

FLOWING: the fluid starts moving at sqrt(2 g H) along x (the surge-front speed scale of a dam
break), so that what depends on motion (Verlet-list rebuilds) happens as often as in a real run.
The first steps (kernel compilation, first touches) are run before the clock starts. Compare
variants as ratios within one run: the machines are shared and noisy.
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import taichisph as ts  # noqa: E402
from taichisph.config.case import parse_override  # noqa: E402
from taichisph.geometry.particles import build_particles, still_water_height  # noqa: E402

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


def peak_memory():
    """The process's peak resident memory so far, in bytes (Linux and macOS report it in
    different units), or NaN where the resource module is missing."""
    try:
        import resource
    except ImportError:
        return float("nan")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak if sys.platform == "darwin" else peak * 1024


def neighbours_per_particle(sim):
    import taichi as ti

    count = ti.field(ti.i32, sim.solver.state.capacity)
    id_sum = ti.field(ti.i32, sim.solver.state.capacity)
    sim.solver.forces.neighbours.count(count, id_sum)
    n_live, n_fluid = sim.solver.state.counts()
    return float(count.to_numpy()[:n_fluid].mean())


def field_bytes(obj, seen=None):
    """Bytes held by the Taichi fields reachable from `obj`'s attributes (dicts and lists too)."""
    import taichi as ti

    sizes = {ti.f32: 4, ti.f64: 8, ti.i32: 4, ti.i64: 8, ti.i8: 1, ti.u8: 1}
    seen = set() if seen is None else seen
    total = 0
    values = obj.values() if isinstance(obj, dict) else obj if isinstance(obj, (list, tuple)) else vars(obj).values()
    for value in values:
        if id(value) in seen:
            continue
        seen.add(id(value))
        if isinstance(value, ti.Field):
            components = value.n * value.m if isinstance(value, ti.MatrixField) else 1
            total += int(np.prod(value.shape)) * components * sizes[value.dtype]
        elif isinstance(value, (dict, list, tuple)):
            total += field_bytes(value, seen)
    return total


def bytes_per_particle(sim):
    """The memory of every stage's fields (state, integrator, neighbour list, PI) per particle."""
    seen = set()  # a field reachable from two stages counts once
    parts = [sim.solver.state, sim.solver.integrator, sim.solver.grid, sim.solver.forces, sim.solver.verlet or {}]
    return sum(field_bytes(p, seen) for p in parts) / sim.solver.state.capacity


def cpu_jiffies():
    """(all, stolen) CPU time of the whole machine so far, in clock ticks (Linux), or None."""
    try:
        with open("/proc/stat") as f:
            ticks = [int(v) for v in f.readline().split()[1:9]]
    except (OSError, ValueError):
        return None
    return sum(ticks), ticks[7]


def steal_share(before, after):
    """The share of the machine's CPU time stolen between two cpu_jiffies() readings (NaN off Linux)."""
    if not before or not after:
        return float("nan")
    return (after[1] - before[1]) / max(after[0] - before[0], 1)


def measure(dp, threads, steps, overrides, path=CASE):
    start = time.perf_counter()
    case = ts.load_case(path, {**overrides, "dp": dp, "solver.threads": threads})
    sim = ts.Simulation(case, outputs=False)
    build = time.perf_counter() - start
    g = float(np.linalg.norm(case.physics.gravity))
    flow = np.zeros(case.dim)
    flow[0] = np.sqrt(2 * g * still_water_height(case))
    sim.set_fluid(velocity=lambda pos: np.tile(flow, (len(pos), 1)))  # see FLOWING
    sim.advance(3)  # compile and warm up
    builds = sim.solver.verlet.builds if sim.solver.verlet else None
    sim.solver.timers.reset()
    machine, start, cpu = cpu_jiffies(), time.perf_counter(), time.process_time()
    sim.advance(steps)  # as run() does between outputs: no read-back per step
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    steal = steal_share(machine, cpu_jiffies())
    n_live, n_fluid = sim.solver.state.counts()
    seconds = sim.solver.timers.totals()
    per_step = {k: 1e3 * v / steps for k, v in seconds.items() if k != "output"}
    evaluations = 2 if case.solver.integrator == "symplectic" else 1
    nbrs = neighbours_per_particle(sim)
    return {
        "particles": n_live, "fluid": n_fluid, "threads": threads, "dp": dp,
        "particle_steps_per_s": n_live * steps / wall,
        "cpu_particle_steps_per_s": n_live * steps * sim.solver.threads / cpu if sim.solver.arch == "cpu" else float("nan"),
        "steal": steal,
        "neighbours": nbrs,
        "pairs_per_s": n_fluid * nbrs * evaluations * steps / (seconds["PI"] or 1e-12),
        "bytes_per_particle": bytes_per_particle(sim),
        "peak_bytes_per_particle": peak_memory() / n_live,
        "build_s": build,
        "verlet_builds_per_step": (sim.solver.verlet.builds - builds) / steps if sim.solver.verlet else 1.0,
        "ms_per_step": 1e3 * wall / steps, **{f"{k}_ms": v for k, v in per_step.items()},
    }


HEADER = (f"{'particles':>10} {'fluid':>8} {'thr':>3} {'p-steps/s':>11} {'steal':>5} {'cpu p-s/s':>11} "
          f"{'nbrs':>6} {'pairs/s':>9} {'ms/step':>8} {'NL ms':>7} {'PI ms':>8} {'SU ms':>7} {'B/part':>6} "
          f"{'peak B/p':>8} {'build s':>7}")


def row_text(r):
    return (f"{r['particles']:>10} {r['fluid']:>8} {r['threads']:>3} {r['particle_steps_per_s']:>11,.0f} "
            f"{100 * r['steal']:>4.0f}% {r['cpu_particle_steps_per_s']:>11,.0f} "
            f"{r['neighbours']:>6.1f} {r['pairs_per_s'] / 1e6:>8.1f}M {r['ms_per_step']:>8.1f} "
            f"{r['NL_ms']:>7.1f} {r['PI_ms']:>8.1f} {r['SU_ms']:>7.1f} {r['bytes_per_particle']:>6.0f} "
            f"{r['peak_bytes_per_particle']:>8.0f} {r['build_s']:>7.1f}")


# The study's variants (Domínguez et al. 2015, "Optimisation and SPH tricks", sections 2-3), each
# as overrides of the defaults: the first is the unoptimised version that the speedups are
# relative to; the last is the default path. Verlet lists have a skin of 0.1 x 2h; the classic one
# is kept 10 steps whatever happens.
STUDY_VARIANTS = {
    "unoptimised: 2h cells, id order": {"solver.cell": "2h", "solver.cell_order": "id"},
    "2h cells, x order": {"solver.cell": "2h"},
    "h cells, id order": {"solver.cell_order": "id"},
    "h cells, symmetric pairs": {"solver.pairs": "symmetric"},
    "Verlet list, classic (C = 10)": {"solver.neighbour_list": "verlet", "solver.verlet.rebuild_every": 10},
    "Verlet list, improved": {"solver.neighbour_list": "verlet"},
    "h cells, separate arrays": {"solver.layout": "separate"},
    "h cells, x order (default)": {},
}
STUDY_SIZES = [4_000, 30_000, 100_000, 300_000]


def study(args, overrides):
    """Every variant at every size and thread count, the fastest of `repeats` interleaved rounds:
    a table, a CSV and PNG plots (time per step against particles; speedup over the unoptimised
    version on one thread; memory). Beside the wall-time speedup, the CPU-time one (`cpu
    speedup`: the best CPU-time rate of each variant over the unoptimised version's, on the same
    threads), which the hypervisor's steal moves far less."""
    os.makedirs(args.out, exist_ok=True)
    best = {}  # (size, variant, threads) -> the fastest of the rounds
    best_cpu = {}  # (size, variant, threads) -> the best CPU-time rate of the rounds
    print(f"{'variant':<34} " + HEADER)
    for size in args.sizes or STUDY_SIZES:
        dp = spacing_for(size, overrides, args.case)
        for _ in range(args.repeats):  # rounds interleave the variants: drifts hit all alike
            for name, variant in STUDY_VARIANTS.items():
                for threads in args.threads:
                    r = measure(dp, threads, args.steps, {**overrides, **variant}, args.case)
                    r["variant"] = name
                    print(f"{name:<34} " + row_text(r), flush=True)
                    key = (size, name, threads)
                    if key not in best or r["ms_per_step"] < best[key]["ms_per_step"]:
                        best[key] = r
                    best_cpu[key] = max(best_cpu.get(key, 0.0), r["cpu_particle_steps_per_s"])
    unoptimised = next(iter(STUDY_VARIANTS))
    for (size, name, threads), r in best.items():
        r["speedup"] = best[size, unoptimised, min(args.threads)]["ms_per_step"] / r["ms_per_step"]
        r["cpu_speedup"] = best_cpu[size, name, threads] / best_cpu[size, unoptimised, threads]
    results = list(best.values())
    keys = ["variant", "threads", "particles", "fluid", "particle_steps_per_s", "steal", "cpu_particle_steps_per_s",
            "ms_per_step", "NL_ms", "PI_ms", "SU_ms", "neighbours", "pairs_per_s", "bytes_per_particle", "speedup",
            "cpu_speedup"]
    with open(os.path.join(args.out, "study.csv"), "w", newline="") as f:
        table = csv.writer(f)
        table.writerow(keys)
        table.writerows([r[k] for k in keys] for r in results)
    print(f"\nspeedup over '{unoptimised}' on {min(args.threads)} thread(s), same size (wall time); "
          f"cpu: over '{unoptimised}' on the same threads (CPU time):")
    for r in results:
        print(f"  {r['variant']:<34} {r['threads']} thr {r['particles']:>8} particles: {r['speedup']:.2f}x, "
              f"cpu {r['cpu_speedup']:.2f}x")
    plot_study(results, args.out)


def plot_study(results, out):
    try:
        import matplotlib
    except ImportError:
        print("(no matplotlib: no plots; pip install -e '.[validate]')")
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right, memory) = plt.subplots(1, 3, figsize=(16, 4.8), dpi=110)
    colours = plt.get_cmap("tab10").colors
    largest = max(r["particles"] for r in results)
    for k, name in enumerate(STUDY_VARIANTS):
        for threads in sorted({r["threads"] for r in results}):
            rows = sorted((r for r in results if r["variant"] == name and r["threads"] == threads),
                          key=lambda r: r["particles"])
            n = [r["particles"] for r in rows]
            style = dict(color=colours[k], linestyle="-" if threads > 1 else "--", marker="o", markersize=3)
            left.plot(n, [r["ms_per_step"] for r in rows], label=f"{name}, {threads} thr", **style)
            right.plot(n, [r["speedup"] for r in rows], label=f"{name}, {threads} thr", **style)
        size = next(r["bytes_per_particle"] for r in results if r["variant"] == name and r["particles"] == largest)
        memory.barh(k, size, color=colours[k])
        memory.text(size, k, f" {size:.0f}", va="center", fontsize=7)
    left.set(xscale="log", yscale="log", xlabel="particles", ylabel="ms per step",
             title="runtime per step (3D dam break; dashed: 1 thread)")
    right.set(xscale="log", xlabel="particles", ylabel="speedup",
              title="speedup over the unoptimised version on 1 thread")
    right.legend(fontsize=6)
    memory.set(yticks=range(len(STUDY_VARIANTS)), yticklabels=list(STUDY_VARIANTS),
               xlabel="bytes per particle", title=f"memory at {largest} particles")
    memory.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    path = os.path.join(out, "study.png")
    fig.savefig(path)
    plt.close(fig)
    print(f"plots: {path}")


def geometry(level, nodes):
    """Sample a sphere of 20 * 4^level triangles (taichisph.primitives.icosphere) onto about
    `nodes` lattice nodes over its bounding box, as a fluid fill and as a 3-layer boundary shell;
    print the seconds each takes and the filled volume against the sphere's."""
    from taichisph.geometry.primitives import icosphere
    from taichisph.geometry.shapes import MeshShape

    t0 = time.perf_counter()
    vertices, triangles = icosphere(level)
    dp = 2.0 / round(nodes ** (1 / 3))
    shape = MeshShape(vertices, triangles, origin=[-1.0 - 0.5 * dp] * 3)
    t1 = time.perf_counter()
    filled = shape.fill(dp)
    t2 = time.perf_counter()
    shell = shape.boundary_points(dp, 3, 3)
    t3 = time.perf_counter()
    grid = round(2.0 / dp) ** 3
    print(f"sphere of {len(triangles):,} triangles (made in {t1 - t0:.1f} s), dp = {dp:.5g}, "
          f"{grid:,} lattice nodes over its bounding box")
    print(f"fill: {t2 - t1:.1f} s, {len(filled):,} points, volume {len(filled) * dp ** 3 / (4 / 3 * np.pi):.5f} "
          f"of the sphere's")
    print(f"shell of 3 layers: {t3 - t2:.1f} s, {len(shell):,} points")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default=CASE, help="the case file (default: the 3D dam break)")
    parser.add_argument("--sizes", type=int, nargs="+", default=None,
                        help="target particle counts; 0: the case's own dp (default 100k 300k; "
                             "with --study 4k 30k 100k 300k)")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--arch", default="cpu", choices=["cpu", "cuda", "auto"])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="case overrides, e.g. --set solver.cell=h")
    parser.add_argument("--study", action="store_true", help="the optimisation study: every variant, plots")
    parser.add_argument("--out", default=os.path.join("out", "bench"), help="where --study writes")
    parser.add_argument("--geometry", action="store_true",
                        help="time sampling a mesh onto a lattice instead (--triangles-level, --nodes)")
    parser.add_argument("--triangles-level", type=int, default=8,
                        help="--geometry: the sphere's subdivision level (20 * 4^level triangles)")
    parser.add_argument("--nodes", type=int, default=10_000_000, help="--geometry: lattice nodes")
    parser.add_argument("--repeats", type=int, default=2,
                        help="--study: rounds over the variants; each keeps its fastest round")
    args = parser.parse_args(argv)
    if args.geometry:
        geometry(args.triangles_level, args.nodes)
        return
    overrides = {"solver.arch": args.arch}
    overrides.update(dict(parse_override(s) for s in args.set))
    print(f"{args.case}, {args.steps} steps, overrides {overrides}")
    if args.study:
        study(args, overrides)
        return
    print(HEADER)
    for size in args.sizes or [100_000, 300_000]:
        dp = spacing_for(size, overrides, args.case)
        for threads in args.threads:
            print(row_text(measure(dp, threads, args.steps, overrides, args.case)), flush=True)


if __name__ == "__main__":
    np.set_printoptions(precision=4)
    main()
