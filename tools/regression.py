"""Bit-identical regression check: a few cases stepped a few steps, their end states hashed.

A change that should not alter behaviour (a refactor) must leave every hash as it was: run this on
the commit before the change with `--write`, and after it with `--check` (the default):

    python tools/regression.py --write tools/regression_hashes.json   # on the commit before
    python tools/regression.py                                        # after: exit 1 if any differs

Each run hashes (SHA-256), ordered by particle id, the live particles' pos, vel, rho and mass, and
their vorticity, then the clock and step count, then every gauge's value and every body's load and
state: so the NL, PI (fluid, boundary, floating and mDBC passes), SU, probe, vorticity and body-load
paths all feed it. The runs are on the CPU in the case's precision; a run is deterministic there
for any thread count (docs/performance.md), and one on 2 MPI ranks equals the same run on one
(its hash must be the one-rank run's). The hashes hold for one instruction set (the compiler's
float code differs between, say, AVX-512 and AVX2 machines): the file records the one it was
written on, and `--check` on another says so and compares nothing.
"""
import argparse
import hashlib
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HASHES = os.path.join(ROOT, "tools", "regression_hashes.json")

QUIET = {"solver.arch": "cpu", "output.progress_every": 0, "output.vtk": False, "output.hdf5": False,
         "output.frames": False}

# name: (case file, overrides, steps, MPI ranks). Small sizes: the whole set runs in a few minutes.
RUNS = {
    "comparison": ("cases/bench/dambreak3d_dsph.yaml", {"dp": 0.03}, 30, 1),
    "dambreak2d": ("cases/dambreak2d.yaml", {"dp": 0.04}, 60, 1),
    "dambreak2d_verlet_list": ("cases/dambreak2d.yaml", {"dp": 0.04, "solver.neighbour_list": "verlet"}, 60, 1),
    "floating_box2d": ("cases/floating_box2d.yaml", {"dp": 0.04}, 60, 1),
    "floating_box2d_2ranks": ("cases/floating_box2d.yaml", {"dp": 0.04}, 60, 2),
    "mdbc_sps": ("cases/dambreak2d.yaml",
                 {"dp": 0.04, "physics.boundary": "mdbc", "physics.wall_velocity": "no_slip",
                  "physics.viscosity": {"type": "laminar_sps", "nu": 1e-6},
                  "physics.density_diffusion.type": "fourtakas",
                  "gauges": [{"type": "front", "name": "front"},
                             {"type": "pressure", "name": "P1", "at": [4.0, 0.05], "wall_normal": [-1, 0]},
                             {"type": "height", "name": "H1", "at": [3.0]},
                             {"type": "velocity", "name": "U1", "at": [1.5, 0.1]},
                             {"type": "force", "name": "F_obstacle", "body": "obstacle"}]}, 60, 1),
    "mdbc_free_slip_shifting": ("cases/dambreak2d.yaml",
                                {"dp": 0.04, "physics.boundary": "mdbc", "physics.wall_velocity": "free_slip",
                                 "solver.shifting": {"coef": -2.0, "free_surface": 1.5}}, 60, 1),
    # symmetric pairs add with atomics: reproducible on one thread only
    "floating_box2d_symmetric_1thread": ("cases/floating_box2d.yaml",
                                         {"dp": 0.04, "solver.pairs": "symmetric", "solver.threads": 1}, 60, 1),
}


def instruction_set():
    """The float instruction set the compiler targets here, which the hashes depend on."""
    flags = set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    break
    except OSError:
        pass
    wide = next((w for w in ("avx512f", "avx2", "avx", "sse4_2") if w in flags), "unknown")
    return f"{platform.machine()}-{wide}{'-fma' if 'fma' in flags else ''}"


def state_hash(sim):
    """(SHA-256 of the particles and the clock, SHA-256 of the gauges and the bodies) now; None
    off rank 0 of several. Loads over several ranks add partial sums, equal to one rank's to
    rounding only: the particles are the runs' bit-identical part."""
    import numpy as np

    snap = sim.particles(vorticity=True)
    gauges = sim.gauge_values()
    bodies = sim.bodies()
    if snap is None:
        return None
    state, readings = hashlib.sha256(), hashlib.sha256()
    order = np.argsort(snap["id"], kind="stable")
    for key in ("id", "pos", "vel", "rho", "mass", "vorticity"):
        state.update(np.ascontiguousarray(snap[key][order]).tobytes())
    state.update(np.array([sim.time, sim.steps], dtype=np.float64).tobytes())
    for column in sorted(gauges):
        readings.update(column.encode() + np.float64(gauges[column]).tobytes())
    for name in sorted(bodies):
        for key in sorted(bodies[name]):
            readings.update(f"{name}.{key}".encode() + np.asarray(bodies[name][key], dtype=np.float64).tobytes())
    return f"{state.hexdigest()[:32]}-{readings.hexdigest()[:32]}"


def run_one(name, threads):
    """Step one run and print its hash (on rank 0 of several)."""
    import taichisph as ts

    path, overrides, steps, _ = RUNS[name]
    case = ts.load_case(os.path.join(ROOT, path), overrides={**QUIET, "solver.threads": threads, **overrides,
                                                             "output.dir": os.devnull})
    sim = ts.Simulation(case, outputs=False)
    sim.advance(steps)
    digest = state_hash(sim)
    if digest is not None:
        print(f"HASH {name} {digest}", flush=True)


def hash_of(name, threads):
    """Run `name` in a fresh process (one Simulation per process), on its ranks; its hash."""
    from taichisph.cli import mpiexec_path

    ranks = RUNS[name][3]
    command = [sys.executable, os.path.abspath(__file__), "--one", name, "--threads", str(threads)]
    if ranks > 1:
        command = [mpiexec_path(), "-n", str(ranks), sys.executable, "-m", "mpi4py"] + command[1:]
    env = dict(os.environ, TI_SKIP_VERSION_CHECK="ON")
    done = subprocess.run(command, capture_output=True, text=True, env=env, cwd=ROOT)
    for line in done.stdout.splitlines():
        if line.startswith(f"HASH {name} "):
            return line.split()[2]
    raise RuntimeError(f"run {name} printed no hash (exit {done.returncode}):\n{done.stderr[-3000:]}")


def one_rank_twin(name):
    """The run of the same case and overrides on one rank, or None."""
    path, overrides, steps, _ = RUNS[name]
    return next((n for n, r in RUNS.items() if r == (path, overrides, steps, 1)), None)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--write", metavar="FILE", help="write the hashes to FILE")
    parser.add_argument("--check", metavar="FILE", default=HASHES,
                        help="compare with the hashes in FILE (default tools/regression_hashes.json)")
    parser.add_argument("--only", nargs="+", choices=list(RUNS), help="these runs only")
    parser.add_argument("--threads", type=int, default=2, help="CPU threads per run (the hashes do not depend on it)")
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        run_one(args.one, args.threads)
        return 0
    names = args.only or list(RUNS)
    hashes = {}
    for name in names:
        hashes[name] = hash_of(name, args.threads)
        print(f"{name:24s} {hashes[name]}", flush=True)
    split = [n for n in names if RUNS[n][3] > 1 and one_rank_twin(n) in hashes
             and hashes[n].split("-")[0] != hashes[one_rank_twin(n)].split("-")[0]]
    for n in split:
        print(f"DIFFERS: {n}'s particles from {one_rank_twin(n)}'s (R ranks must equal one)")
    isa = instruction_set()
    if args.write:
        if split:
            return 1
        with open(args.write, "w") as f:
            json.dump({"instruction_set": isa, "hashes": hashes}, f, indent=2)
            f.write("\n")
        return 0
    with open(args.check) as f:
        expected = json.load(f)
    if expected["instruction_set"] != isa:
        print(f"the hashes were written on {expected['instruction_set']}, this machine is {isa}: not compared")
        return 0
    differ = [n for n in names if expected["hashes"].get(n) != hashes[n]]
    for n in differ:
        print(f"DIFFERS: {n} (expected {expected['hashes'].get(n)})")
    print("all hashes equal" if not differ else f"{len(differ)} of {len(names)} runs differ")
    return 1 if differ or split else 0


if __name__ == "__main__":
    sys.exit(main())
