"""GPU check, one prepared script for a CUDA machine (under 5 minutes on one H100):

1. CPU and CUDA agree: the comparison case (cases/bench/dambreak3d_dsph.yaml, 171k particles) run
   for the same number of steps on both, f32; the largest position difference must stay below
   1e-3 dp and the largest density difference below 1e-4 rho0 (only rounding differs: both sum
   the neighbours in the same sorted order).
2. Speed: particle-steps per second on CUDA at about 1M and 4M particles (the same case, finer dp),
   for each CUDA block size of the interaction loops (solver.block_dim), and with the particle data
   in separate arrays instead of packed (solver.layout) at the first block size; the bytes per particle.

    python tools/gpu_check.py                  # prints a table; writes gpu_check.json to $OUT if set
    python tools/gpu_check.py --sizes 1000000 --blocks 0 128 --steps 10
    python tools/gpu_check.py --arch cpu --sizes 20000 --blocks 0 --steps 2   # a dry run, no GPU

Exit status 1 when CPU and CUDA disagree, 2 when CUDA is not available.
"""
import argparse
import json
import os
import sys

import numpy as np

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
sys.path.insert(0, os.path.dirname(TOOLS))

import bench  # noqa: E402
import taichisph as ts  # noqa: E402
from taichisph.driver.backend import cuda_available  # noqa: E402

CASE = os.path.join(os.path.dirname(TOOLS), "cases", "bench", "dambreak3d_dsph.yaml")


def short_run(arch, steps):
    """The comparison case after `steps` steps on `arch`, f32."""
    case = ts.load_case(CASE, {"solver.arch": arch, "solver.precision": "f32"})
    sim = ts.Simulation(case, outputs=False)
    sim.advance(steps)
    return case, sim.particles(), sim.time


def agreement(steps, arch):
    case, cpu, t_cpu = short_run("cpu", steps)
    _, gpu, t_gpu = short_run(arch, steps)
    same_ids = bool(np.array_equal(cpu["id"], gpu["id"]))
    dx = float(np.abs(cpu["pos"] - gpu["pos"]).max()) / case.dp if same_ids else float("inf")
    drho = float(np.abs(cpu["rho"] - gpu["rho"]).max()) / case.physics.rho0 if same_ids else float("inf")
    return {"steps": steps, "particles": int(len(cpu["id"])), "same_ids": same_ids,
            "time_cpu": t_cpu, "time_device": t_gpu, "max_dx_over_dp": dx, "max_drho_over_rho0": drho,
            "agree": same_ids and dx < 1e-3 and drho < 1e-4}


def verdict(agreement_report, arch):
    if arch == "cpu":
        return "dry run, CPU against CPU: agreement not tested"
    return "agree" if agreement_report["agree"] else "DISAGREE"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1_000_000, 4_000_000])
    parser.add_argument("--blocks", type=int, nargs="+", default=[0, 64, 128, 256, 512],
                        help="solver.block_dim values to time (0: Taichi's default)")
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--agree-steps", type=int, default=20)
    parser.add_argument("--arch", default="cuda", choices=["cuda", "cpu"],
                        help="cpu: a dry run of this script where there is no GPU (CPU against CPU)")
    args = parser.parse_args(argv)
    if args.arch == "cuda" and not cuda_available():
        print("no CUDA driver on this machine: nothing to check (--arch cpu for a dry run)")
        return 2
    report = {"agreement": agreement(args.agree_steps, args.arch), "speed": []}
    a = report["agreement"]
    print(f"CPU vs {args.arch} after {a['steps']} steps of {a['particles']} particles: max |dx| = "
          f"{a['max_dx_over_dp']:.2e} dp, max |drho| = {a['max_drho_over_rho0']:.2e} rho0, "
          f"t = {a['time_cpu']:.6f} / {a['time_device']:.6f} s: {verdict(a, args.arch)}")
    print(f"{'particles':>10} {'layout':>8} {'block':>5} {'p-steps/s':>13} {'ms/step':>8} {'PI ms':>8} "
          f"{'NL ms':>7} {'SU ms':>7} {'B/part':>6}")
    variants = [("packed", block) for block in args.blocks] + [("separate", args.blocks[0])]
    for size in args.sizes:
        dp = bench.spacing_for(size, {"solver.arch": args.arch}, CASE)
        for layout, block in variants:
            r = bench.measure(dp, 0, args.steps, {"solver.arch": args.arch, "solver.block_dim": block,
                                                  "solver.layout": layout}, CASE)
            r.update(block_dim=block, layout=layout)
            report["speed"].append(r)
            print(f"{r['particles']:>10} {layout:>8} {block:>5} {r['particle_steps_per_s']:>13,.0f} {r['ms_per_step']:>8.2f} "
                  f"{r['PI_ms']:>8.2f} {r['NL_ms']:>7.2f} {r['SU_ms']:>7.2f} {r['bytes_per_particle']:>6.0f}",
                  flush=True)
    if os.environ.get("OUT"):
        with open(os.path.join(os.environ["OUT"], "gpu_check.json"), "w") as f:
            json.dump(report, f, indent=1, default=float)
    return 0 if a["agree"] else 1


if __name__ == "__main__":
    sys.exit(main())
