"""Command line: `taichisph run case.yaml`, `taichisph check case.yaml`, `taichisph info`."""
from __future__ import annotations

import argparse
import logging
import sys

from . import __version__
from .case import CaseError, load_case, parse_override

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
    from .simulation import Simulation

    case = _load(args)
    sim = Simulation(case, resume=args.resume, overwrite=args.overwrite)
    sim.run()
    print(f"done: t = {sim.time:.4f} s in {sim.steps} steps, {sim.excluded} particles excluded; "
          f"outputs in {case.output.dir}")


def cmd_check(args):
    from .geometry import build_particles, smoothing_length, sound_speed

    case = _load(args)
    p = build_particles(case)
    print(f"{case.name}: valid; {p.n} particles ({p.n_fluid} fluid, {p.n - p.n_fluid} boundary), "
          f"h = {smoothing_length(case):.4g} m, c0 = {sound_speed(case):.4g} m/s")


def cmd_info(args):
    from .backend import cuda_available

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
        if name == "run":
            p.add_argument("--resume", action="store_true",
                           help="continue from the newest valid checkpoint in the output folder")
            p.add_argument("--overwrite", action="store_true",
                           help="write into an output folder that holds another case's results")
        p.set_defaults(func=func)
    sub.add_parser("info", help="versions and devices").set_defaults(func=cmd_info)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    from .output.checkpoint import CheckpointError
    from .simulation import DiskFull, OutputDirInUse, RunInterrupted
    from .sph.integrate import UnstableRun

    try:
        args.func(args)
    except (CaseError, FileNotFoundError, CheckpointError, OutputDirInUse) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except UnstableRun as err:
        print(f"unstable: {err}", file=sys.stderr)
        return 3
    except DiskFull as err:
        print(f"stopped: {err}", file=sys.stderr)
        return 4
    except RunInterrupted as err:
        print(f"stopped: {err}", file=sys.stderr)
        return 128 + err.signum
    return 0


if __name__ == "__main__":
    sys.exit(main())
