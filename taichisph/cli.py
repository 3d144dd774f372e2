"""Command line: `taichisph run case.yaml`, `taichisph check case.yaml [--preview out.vtu]`, `taichisph movie out/<case>`,
`taichisph plot out/<case>`, `taichisph import CASE_Def.xml`, `taichisph info`.

`mpiexec -n R taichisph run case.yaml` runs a case on R ranks, and `taichisph run case.yaml
--ranks R` starts that mpiexec. On several ranks an error every rank meets alike (a bad case, an
unstable run, a signal) ends each rank with its exit code, said once by rank 0; an error in one
rank alone (a full disk on the rank that writes, a bug) aborts every rank with its message, so no
rank is left waiting for it.
"""
from __future__ import annotations

import argparse
import logging
import math
import os
import shutil
import subprocess
import sys

from . import __version__
from .config.case import CaseError, load_case, parse_override

log = logging.getLogger("taichisph")


def _load(args):
    overrides = dict(parse_override(text) for text in args.set or [])
    for key in ("arch", "threads", "precision"):
        if getattr(args, key, None) is not None:
            overrides[f"solver.{key}"] = getattr(args, key)
    if getattr(args, "end", None) is not None:
        overrides["time.end"] = args.end
    return load_case(args.case, overrides)


def cmd_run(args):
    from .driver.simulation import Simulation

    case = _load(args)
    sim = Simulation(case, resume=args.resume, overwrite=args.overwrite)
    sim.run()
    if sim.rank == 0:
        print(f"done: t = {sim.time:.4f} s in {sim.steps} steps, {sim.excluded} particles excluded; "
              f"outputs in {case.output.dir}")


def mpiexec_path():
    """The mpiexec beside this Python (the mpich wheel's), else the first on PATH, else None."""
    here = os.path.join(os.path.dirname(sys.executable), "mpiexec")
    return here if os.path.exists(here) else shutil.which("mpiexec")


def launch_ranks(argv, ranks):
    """Run this command again under `mpiexec -n ranks` (the one beside this Python, from the
    mpich wheel, or the first on PATH); returns its exit code."""
    mpiexec = mpiexec_path()
    if mpiexec is None:
        print("error: --ranks needs mpiexec: pip install 'taichisph[mpi]' (mpi4py and the mpich "
              "wheel), or a system MPI", file=sys.stderr)
        return 2
    rest = [a for i, a in enumerate(argv) if not _is_ranks_option(argv, i)]
    return subprocess.call([mpiexec, "-n", str(ranks), sys.executable, "-m", "taichisph", *rest])


def _is_ranks_option(argv, i):
    arg = argv[i]
    return (arg == "--ranks" or arg.startswith("--ranks=")
            or (i > 0 and argv[i - 1] == "--ranks"))


def cmd_check(args):
    from .geometry.particles import (build_particles, default_layers, outward_normals, smoothing_length, sound_speed)

    case = _load(args)
    p = build_particles(case)
    print(f"{case.name}: valid; {p.n} particles ({p.n_fluid} fluid, {p.n - p.n_fluid} boundary), "
          f"h = {smoothing_length(case):.4g} m, c0 = {sound_speed(case):.4g} m/s")
    if case.open_boundaries:
        _print_zones(case, p.n, p.n_fluid)
    if args.ranks:
        _print_grid(case, args.ranks)
    if args.preview:
        import numpy as np

        from .output.vtk import as_3d, write_points

        normals = outward_normals(p, case.dp, default_layers(case))
        write_points(args.preview, p.pos, {"body": p.body.astype(np.int32), "kind": p.kind.astype(np.int32),
                                           "normal": as_3d(normals.astype(np.float32)),
                                           "density": p.rho.astype(np.float32)})
        names = ", ".join(f"{i} {b.name or b.role}" for i, b in enumerate(case.geometry))
        print(f"wrote {args.preview}: the initial particles with body ({names}), kind (0 fluid, 1 boundary), "
              f"the boundary particles' outward normal and density")


def _print_grid(case, ranks):
    """`check --ranks R`'s lines: the grid of boxes a run on R ranks starts with (its faces along
    each cut axis, balanced by fluid count) and each rank's share: its particles, its fluid, its
    ghosts."""
    import numpy as np

    from .driver.particles import box_plan
    from .sph.params import params_from_case

    census, _, plan = box_plan(case, params_from_case(case), ranks)
    own, ghosts = plan.own_and_ghosts(census.coords)
    water = census.coords[census.fluid]
    fluid = np.bincount(plan.owners(water), minlength=ranks)
    chosen = "parallel.axis" if case.parallel.axis != "auto" else "parallel.grid"
    print(f"  on {ranks} ranks: {plan.describe()} ({chosen} {getattr(case.parallel, chosen.split('.')[1])}; "
          f"faces by fluid count at the start, then parallel.balance {case.parallel.balance}), "
          f"halo {plan.halo_width:.4g} m, {plan.capacity:,} slots a rank")
    for r in range(ranks):
        index = " ".join(f"{'xyz'[a]}{i}" for a, i in enumerate(plan.index(r)) if a in plan.cut_axes)
        print(f"    rank {r} ({index}): {own[r]:,} particles ({fluid[r]:,} fluid), {ghosts[r]:,} ghosts")
    dry = int((fluid == 0).sum())
    if dry:
        spans = ", ".join(f"{'xyz'[a]} = {water[:, c].min():.4g} - {water[:, c].max():.4g} m"
                          for c, a in enumerate(plan.cut_axes))
        print(f"  {dry} of {ranks} ranks start with no fluid: the water spans {spans} and no box is "
              f"thinner than the halo along an axis it cuts; fewer ranks, or another parallel.grid, "
              f"share it out")


def _theory_wavelength(zone):
    """`check`'s words for a wave inlet's wavelength from theory, on its current (none for a file)."""
    from .theory.waves import wavenumber

    spec = zone.velocity["waves"]
    if spec.get("file") is not None:
        return ""
    current = spec.get("current", 0.0)
    k = wavenumber(spec["period"], zone.elevation - zone.box.min[-1], current=current)
    return f", L = {2 * math.pi / k:.4g} m" + (f" on a current of {current:g} m/s" if current else "")


def _print_zones(case, n, n_fluid):
    """`check`'s lines for the open boundaries: each zone, and the particle slots planned."""
    from .geometry.buffers import layered_points
    from .sph.open_boundary import planned_capacity

    for zone in case.open_boundaries:
        what = f"{zone.type} {zone.name or ''}".strip()
        line = f"  {zone.path}: {what}, box {zone.box.min} - {zone.box.max}, flow {zone.flow}, {zone.density} density"
        if zone.type == "inlet":
            columns = layered_points(zone, case.dp).shape[1]
            line += f", {columns} columns x {zone.layers} layers, water up to {zone.elevation:g} m, "
            if zone.speed[0] == "waves":
                _, times, eta, speeds, levels = zone.speed
                line += (f"waves: eta {min(eta):.4g} to {max(eta):.4g} m, u {min(map(min, speeds)):.4g} to "
                         f"{max(map(max, speeds)):.4g} m/s at {len(levels)} levels, t = 0 - {times[-1]:.4g} s")
                line += _theory_wavelength(zone)
            else:
                line += f"speed {zone.velocity}"
        print(line)
    source = ("solver.max_particles" if case.solver.max_particles
              else "the inlets' inflow to time.end x 1.25, or what the domain holds")
    print(f"  particle slots: {planned_capacity(case, n, n_fluid)} ({source})")


def cmd_movie(args):
    from .output.movie import make_movie

    path = make_movie(args.run_dir, args.format, args.fps, args.output)
    print(f"wrote {path}")


def cmd_plot(args):
    from .output.plots import make_plots

    paths, unmatched = make_plots(args.run_dir, args.gauges, True if args.bodies else None, args.output,
                                  args.format, args.compare)
    if unmatched:
        print(f"{args.compare}: no gauge column named {', '.join(unmatched)}; not drawn", file=sys.stderr)
    print("wrote " + (", ".join(paths) if paths else "nothing: the run has no gauges or bodies to plot"))


def cmd_import(args):
    from .config.dualsphysics import Importer
    from .files import atomic_path

    importer = Importer(args.xml, os.path.dirname(os.path.abspath(args.output)) if args.output else None)
    out = args.output or os.path.join(os.path.dirname(args.xml), f"{importer.case['name']}.yaml")  # beside the XML
    for path in [out] + [w[0] for w in importer.written]:
        if os.path.exists(path) and not args.overwrite:
            raise FileExistsError(f"{path} exists; choose another -o, or replace it with --overwrite")
    importer.write_files()
    with atomic_path(out) as tmp:
        with open(tmp, "w") as f:
            f.write(importer.yaml())
    for line in importer.dropped:
        print(f"not carried over: {line}", file=sys.stderr)
    print(f"wrote {out}: {len(importer.case['geometry'])} geometry entries, {len(importer.case.get('gauges', []))} "
          f"gauges; {len(importer.dropped)} elements not carried over (listed above and in its header)")


def cmd_info(args):
    from .driver.backend import cuda_available

    import taichi as ti

    print(f"taichisph {__version__}, taichi {ti.__version__}, CUDA device: "
          f"{'yes' if cuda_available() else 'no'}")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="taichisph", description=__doc__)
    parser.add_argument("--version", action="version", version=f"taichisph {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, func, text in (("run", cmd_run, "run a case"), ("check", cmd_check, "validate a case")):
        p = sub.add_parser(name, help=text)
        p.add_argument("case", help="the case file (YAML)")
        p.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="override a case key, e.g. --set dp=0.02 --set time.end=0.5")
        p.add_argument("--arch", choices=["auto", "cpu", "cuda"])
        p.add_argument("--threads", type=int)
        p.add_argument("--precision", choices=["f32", "f64"])
        p.add_argument("--end", type=float, help="simulated time to stop at [s]")
        if name == "check":
            p.add_argument("--preview", metavar="FILE.vtu",
                           help="write the initial particles (body, kind, normal) for ParaView, without running")
            p.add_argument("--ranks", type=int, metavar="R",
                           help="print the grid of boxes a run on R ranks starts with and each rank's share")
        if name == "run":
            p.add_argument("--resume", action="store_true",
                           help="continue from the newest valid checkpoint in the output folder")
            p.add_argument("--overwrite", action="store_true",
                           help="write into an output folder that holds another case's results")
            p.add_argument("--ranks", type=int, metavar="R",
                           help="run on R MPI ranks (starts mpiexec -n R)")
        p.set_defaults(func=func)
    movie = sub.add_parser("movie", help="a run's PNG frames as an MP4 or GIF (needs taichisph[movie])")
    movie.add_argument("run_dir", help="the run's output folder, e.g. out/dambreak2d")
    movie.add_argument("--format", choices=["mp4", "gif"], default="mp4")
    movie.add_argument("--fps", type=float, default=20.0, help="frames per second (default 20)")
    movie.add_argument("--output", help="the movie's path (default <run_dir>/<name>.<format>)")
    movie.set_defaults(func=cmd_movie)
    plot = sub.add_parser("plot", help="a run's gauges and bodies as figures (needs taichisph[plots])")
    plot.add_argument("run_dir", help="the run's output folder, e.g. out/dambreak2d")
    plot.add_argument("--gauges", nargs="+", metavar="NAME", help="these gauges only (default all)")
    plot.add_argument("--bodies", action="store_true",
                      help="the bodies' figures (default: with every gauge, or alone when --gauges names none)")
    plot.add_argument("--compare", metavar="FILE.csv",
                      help="measured series (a header, time first) drawn beside the gauge columns of the same names")
    plot.add_argument("--format", choices=["png", "svg"], default="png")
    plot.add_argument("-o", "--output", metavar="DIR", help="where the figures go (default <run_dir>/plots)")
    plot.set_defaults(func=cmd_plot)
    imp = sub.add_parser("import", help="a DualSPHysics case definition (GenCase's *_Def.xml) as a taichisph case")
    imp.add_argument("xml", help="the case definition, e.g. CaseDambreak_Def.xml")
    imp.add_argument("-o", "--output", metavar="CASE.yaml", help="the case file to write (default <name>.yaml beside the XML)")
    imp.add_argument("--overwrite", action="store_true", help="replace the case file if it exists")
    imp.set_defaults(func=cmd_import)
    sub.add_parser("info", help="versions and devices").set_defaults(func=cmd_info)
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv)
    if getattr(args, "ranks", None) is not None:
        if args.ranks < 1:
            parser.error(f"--ranks: got {args.ranks}, expected an integer >= 1")
        from .parallel.comm import launched_by_mpi

        if args.func is cmd_run and not launched_by_mpi():
            return launch_ranks(argv, args.ranks)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    from .output.checkpoint import CheckpointError
    from .output.movie import MovieError
    from .output.plots import PlotError, PlotsUnavailable
    from .config.dualsphysics import ImportError_
    from .parallel.comm import world
    from .driver.simulation import DiskFull, OutputDirInUse, RunInterrupted
    from .sph.integrate import UnstableRun

    comm = world() if args.command == "run" else None
    rank = comm.Get_rank() if comm else 0

    def say(text):
        if rank == 0:
            print(text, file=sys.stderr)

    try:
        args.func(args)
    except (CaseError, FileNotFoundError, CheckpointError, OutputDirInUse, MovieError, PlotError,
            PlotsUnavailable, ImportError_, FileExistsError) as err:
        say(f"error: {err}")
        return 2
    except UnstableRun:
        return 3  # Simulation.run has said why, on the console and in run.log
    except RunInterrupted as err:
        say(f"stopped: {err}")
        return 128 + err.signum
    except DiskFull as err:
        if comm is None:
            print(f"stopped: {err}", file=sys.stderr)
            return 4
        _abort(comm, rank, f"stopped: {err}", 4)
    except Exception as err:  # one rank's failure must not leave the others waiting
        if comm is None:
            raise
        _abort(comm, rank, f"error: {type(err).__name__}: {err}", 1)
    return 0


def _abort(comm, rank, message, code):
    import time
    import traceback

    traceback.print_exc(file=sys.stderr)
    print(f"rank {rank} of {comm.Get_size()}: {message}; ending every rank", file=sys.stderr, flush=True)
    # the launcher forwards each rank's output through a pipe and may drop what it has not yet
    # passed on when Abort tears the job down: give it a moment, so the message reaches the user
    time.sleep(0.5)
    comm.Abort(code)


if __name__ == "__main__":
    sys.exit(main())
