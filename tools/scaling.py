"""Multi-process scaling: 1 rank x 2 threads against 2 ranks x 1 thread on the 3D comparison case,
where the 2 ranks' time goes (halo exchange, migration, balancing), the bytes sent per step, and
from those measurements a model of the weak-scaling efficiency at 8, 64 and 128 ranks.

    python tools/scaling.py                    # cases/bench/dambreak3d_dsph.yaml, 10 steps
    python tools/scaling.py --steps 5 --repeats 1 --coarse 2.0 --out out/scaling
    python tools/scaling.py --set solver.integrator=symplectic   # two PIs a step: a refresh overlapped
    python tools/scaling.py --grids 4 16 --case cases/bench/basin3d.yaml   # slabs against a grid of boxes

With `--grids R ...` it runs, for each R, R ranks x 1 thread cut into slabs along x and into the
grid a run chooses by itself (parallel.grid auto), and prints what each rank sends per step (the
busiest and the mean), its ghosts and its halo time: on R processes of this machine's cores, so
the bytes are what a cluster would send and the times are not (the ranks share the cores).

Each configuration runs in its own processes (`mpiexec -n 2` for the ranks), starts flowing at
sqrt(2 g H) along x as tools/bench.py does (so particles cross the face and migrate), runs
WARM_UP steps (compilation; the faces balanced by fluid count, then by measured time), then
`--steps` steps on the clock, rebalancing by time every BALANCE_EVERY steps. The 2-rank run is
repeated on a coarser copy of the case (dp x `--coarse`) so that the per-step cost of the exchange
can be split into a fixed part (kernel launches, messages) and a part per ghost particle.

The model (printed with its assumptions): weak scaling with 1D slabs, each rank a cubic block of
n particles, so a face carries n^(2/3) (W/dp) particles (W = the halo width); an interior rank
exchanges two faces. Step time = compute + exchange + reductions, with
  compute    n / (particle-steps/s of one rank)
  exchange   fixed + per_ghost x ghosts (both fitted here on shared memory) + 2 messages of the
             halo at the network's latency and bandwidth (not overlapped: the NL exchange)
  reductions 2 log2(R) latencies (the time-step maxima, the health counts) + R latencies for the
             migration's all-to-all (this implementation sends R messages, most empty)
Efficiency = compute / step time, for a CPU rank at the rate measured here and for a GPU rank at
the rate in Domínguez et al. 2015 (1.015e9 particles x 237,055 steps in 79.1 h on 64 M2090 GPUs: 13.2M
particle-steps/s per GPU).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

CASE = os.path.join(ROOT, "cases", "bench", "dambreak3d_dsph.yaml")
NETWORK_LATENCY = 2e-6      # s per message (InfiniBand class)
NETWORK_BANDWIDTH = 12.5e9  # bytes/s (100 Gb/s)
BALANCE_EVERY = 4  # steps: rebalances at 4 (by fluid count) and 8 (by time) before the clock starts
WARM_UP = 11       # steps before the clock: compilation, and the faces set by the measured times
GPU_RATE = 1.015e9 * 237_055 / (79.1 * 3600) / 64  # Domínguez et al. 2015's 10^9-particle run, per GPU


def worker(args):
    """One configuration, in this process (one of the ranks, or the single process)."""
    import taichisph as ts
    from taichisph.config.case import parse_override
    from taichisph.geometry.particles import still_water_height

    overrides = {"solver.arch": "cpu", "solver.threads": args.threads, "output.progress_every": 0,
                 "parallel.balance_every": BALANCE_EVERY, "dp": args.dp,
                 **dict(parse_override(text) for text in args.set)}
    case = ts.load_case(args.case, overrides)
    sim = ts.Simulation(case, outputs=False)
    g = float(np.linalg.norm(case.physics.gravity))
    flow = np.zeros(case.dim)
    flow[0] = math.sqrt(2 * g * still_water_height(case))
    sim.set_fluid(velocity=lambda pos: np.tile(flow, (len(pos), 1)))
    sim.advance(WARM_UP)
    domain = sim.solver.domain
    slabs = domain.size > 1  # the slab counters exist on ranks of a multi-process run
    before = dict(domain.seconds, bytes=domain.bytes_sent, compute=domain.total_compute) if slabs else {}
    sim.solver.timers.reset()
    start = time.perf_counter()
    sim.advance(args.steps)
    wall = time.perf_counter() - start
    n_live = sim.solver.state.counts()[0]
    row = {"wall": wall, "steps": args.steps, "particles": sim.solver.n_initial, "stages": sim.solver.timers.totals(),
           "slots": n_live, "owned": int(sim.solver.state.owned().sum())}
    if slabs:
        row["grid"] = domain.plan.describe()
    if slabs:
        row.update({k: domain.seconds[k] - before[k] for k in domain.seconds})
        row.update(bytes=domain.bytes_sent - before["bytes"], compute=domain.total_compute - before["compute"],
                   ghosts=n_live - row["owned"], halo_width=domain.halo_width,
                   full_bytes=domain.bytes_per_particle, rebalanced=len(domain.history))
        rows = domain.comm.gather(row, root=0)
        if domain.rank:
            return
    else:
        rows = [row]
    with open(args.json, "w") as f:
        json.dump(rows, f)


def run_config(args, ranks, threads, dp, name, sets=()):
    path = os.path.join(args.out, f"{name}.json")
    command = [sys.executable, os.path.abspath(__file__), "--worker", "--case", args.case, "--dp", str(dp),
               "--threads", str(threads), "--steps", str(args.steps), "--json", path]
    command += [item for text in list(args.set) + list(sets) for item in ("--set", text)]
    if ranks > 1:
        here = os.path.join(os.path.dirname(sys.executable), "mpiexec")
        command = [here if os.path.exists(here) else "mpiexec", "-n", str(ranks)] + command
    subprocess.run(command, check=True, env=dict(os.environ, TI_SKIP_VERSION_CHECK="ON"))
    with open(path) as f:
        return json.load(f)


def rate(rows):
    """Particle-steps per second of a configuration: all particles over the slowest rank's wall time."""
    return rows[0]["particles"] * rows[0]["steps"] / max(r["wall"] for r in rows)


def exchange_per_step(rows):
    """Halo + migration + balance seconds per step, the slowest rank's, and its ghost count."""
    worst = max(rows, key=lambda r: r["halo"] + r["migration"] + r["balance"])
    return (worst["halo"] + worst["migration"] + worst["balance"]) / worst["steps"], worst["ghosts"]


def model(n, ranks, fixed, per_ghost, layers, full_bytes, rank_rate):
    """Weak-scaling efficiency of R ranks with n particles each (see the module docstring)."""
    ghosts = 2 * n ** (2 / 3) * layers
    compute = n / rank_rate
    exchange = fixed + per_ghost * ghosts + 2 * NETWORK_LATENCY + ghosts * full_bytes / NETWORK_BANDWIDTH
    reductions = 2 * math.log2(ranks) * NETWORK_LATENCY + ranks * NETWORK_LATENCY
    return compute / (compute + exchange + reductions)


def report(args, single, pair, coarse):
    lines = []
    r1, r2 = rate(single), rate(pair)
    lines.append(f"case {os.path.relpath(args.case, ROOT)}: {single[0]['particles']:,} particles, "
                 f"{args.steps} steps, the fastest of {args.repeats} interleaved runs each"
                 + (f", {' '.join(args.set)}" if args.set else ""))
    lines.append("")
    lines.append("| configuration | particle-steps/s | ratio | halo | migration | balance | bytes sent/step |")
    lines.append("|---|---|---|---|---|---|---|")
    lines.append(f"| 1 rank x 2 threads | {r1:,.0f} | 1.00 | | | | |")
    walls = max(r["wall"] for r in pair)
    share = {k: max(r[k] for r in pair) / walls * 100 for k in ("halo", "migration", "balance")}
    sent = sum(r["bytes"] for r in pair) / pair[0]["steps"]
    lines.append(f"| 2 ranks x 1 thread | {r2:,.0f} | {r2 / r1:.2f} | {share['halo']:.1f} % | "
                 f"{share['migration']:.1f} % | {share['balance']:.1f} % | {sent:,.0f} |")
    for r, row in enumerate(pair):
        lines.append(f"|   rank {r} | owned {row['owned']:,}, ghosts {row['ghosts']:,} | | "
                     f"{row['halo']:.3f} s | {row['migration']:.3f} s | {row['balance']:.3f} s | "
                     f"{row['bytes'] / row['steps']:,.0f} |")
    lines.append("")
    (t_fine, g_fine), (t_coarse, g_coarse) = exchange_per_step(pair), exchange_per_step(coarse)
    per_ghost = max((t_fine - t_coarse) / max(g_fine - g_coarse, 1), 0.0)
    fixed = max(t_fine - per_ghost * g_fine, 0.0)
    dp = args.dp or __import__("taichisph").load_case(args.case).dp
    layers = pair[0]["halo_width"] / dp
    full_bytes = pair[0]["full_bytes"]
    cpu_rate = r2 / len(pair)  # per rank, one thread each
    lines.append(f"Fitted on this machine (shared memory): exchange = {fixed * 1e3:.2f} ms + "
                 f"{per_ghost * 1e6:.3f} us per ghost per step (from {g_coarse:,} and {g_fine:,} ghosts); "
                 f"halo {layers:.2f} dp wide, {full_bytes} bytes per particle sent at NL.")
    lines.append(f"Model: network {NETWORK_LATENCY * 1e6:g} us latency, {NETWORK_BANDWIDTH / 1e9:g} GB/s; "
                 f"cubic slabs; CPU rank {cpu_rate:,.0f} particle-steps/s (measured, 1 thread), "
                 f"GPU rank {GPU_RATE:,.0f} (the M2090 of Domínguez et al. 2015).")
    lines.append("")
    lines.append("| particles per rank | rank | 8 ranks | 64 ranks | 128 ranks |")
    lines.append("|---|---|---|---|---|")
    for n in (1_000_000, 4_000_000):
        for label, rank_rate in (("CPU (1 thread)", cpu_rate), ("GPU (M2090 rate)", GPU_RATE)):
            cells = [f"{100 * model(n, R, fixed, per_ghost, layers, full_bytes, rank_rate):.1f} %"
                     for R in (8, 64, 128)]
            lines.append(f"| {n / 1e6:.0f}M | {label} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Domínguez et al. 2015 report efficiency close to 100 % at 4M particles per GPU on 128 GPUs.")
    return "\n".join(lines)


def grid_report(args, dp):
    """Slabs along x against the grid a run chooses, for each rank count of --grids."""
    import taichisph

    dim = taichisph.load_case(args.case).dim
    lines = [f"case {os.path.relpath(args.case, ROOT)}, dp {dp:g}: {args.steps} steps after {WARM_UP} "
             f"(flowing along x at sqrt(2 g H)), R ranks x 1 thread on this machine's cores", "",
             "| ranks | cut | bytes sent/step, busiest rank | mean rank | ghosts/own, busiest | halo s/step, busiest |",
             "|---|---|---|---|---|---|"]
    for ranks in args.grids:
        sent = {}
        for label, sets in (("slabs", [f"parallel.grid=[{ranks}{', 1' * (dim - 1)}]"]), ("grid", [])):
            rows = run_config(args, ranks, 1, dp, f"{label}_{ranks}", sets)
            per_step = [r["bytes"] / r["steps"] for r in rows]
            ghosts = max(r["ghosts"] / max(r["owned"], 1) for r in rows)
            halo = max(r["halo"] for r in rows) / rows[0]["steps"]
            sent[label] = (max(per_step), float(np.mean(per_step)))
            lines.append(f"| {ranks} | {rows[0]['grid']} | {max(per_step):,.0f} | {np.mean(per_step):,.0f} | "
                         f"{ghosts:.3f} | {halo:.4f} |")
        lines.append(f"| {ranks} | grid / slabs | {sent['grid'][0] / sent['slabs'][0]:.2f} | "
                     f"{sent['grid'][1] / sent['slabs'][1]:.2f} | | |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default=CASE)
    parser.add_argument("--dp", type=float, default=0.0, help="spacing (default the case's)")
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--coarse", type=float, default=2.0, help="dp factor of the coarse 2-rank run")
    parser.add_argument("--repeats", type=int, default=2, help="interleaved rounds; the fastest counts")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a case key, e.g. --set solver.integrator=symplectic")
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "scaling"))
    parser.add_argument("--grids", type=int, nargs="+", metavar="R",
                        help="compare slabs with the chosen grid of boxes on each of these rank counts")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--threads", type=int, default=1, help=argparse.SUPPRESS)
    parser.add_argument("--json", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        worker(args)
        return
    os.makedirs(args.out, exist_ok=True)
    import taichisph

    dp = args.dp or taichisph.load_case(args.case).dp
    if args.grids:
        text = grid_report(args, dp)
        print(text)
        with open(os.path.join(args.out, "grids.md"), "w") as f:
            f.write(text + "\n")
        return
    single, pair = None, None
    for _ in range(args.repeats):  # interleaved; each configuration keeps its fastest run
        rows = run_config(args, 1, 2, dp, "one_rank_two_threads")
        single = rows if single is None or rate(rows) > rate(single) else single
        rows = run_config(args, 2, 1, dp, "two_ranks_one_thread")
        pair = rows if pair is None or rate(rows) > rate(pair) else pair
    coarse = run_config(args, 2, 1, dp * args.coarse, "two_ranks_coarse")
    text = report(args, single, pair, coarse)
    print(text)
    with open(os.path.join(args.out, "scaling.md"), "w") as f:
        f.write(text + "\n")


if __name__ == "__main__":
    main()
