"""The halo a rank takes from its neighbours, slabs against a grid of boxes (taichisph/parallel/
grid.py), for water spread evenly over a basin: no run, only the geometry of the cuts.

    python tools/halo_model.py                      # the square basin and the oil rig below
    python tools/halo_model.py --extent 100 100 10 --dp 0.06 --h 0.09 --ranks 16 128 1024

For each rank count: the slabs along the longest axis (when each can be as wide as the halo)
and the grid of least cut area (parallel/grid.py choose_grid), each with its particles per rank,
the halo particles of the busiest rank and the mean, the ghosts per own particle, and the bytes a
rank sends per step (the busiest rank's halo: at NL with every carried field, 56 bytes a particle
for a 3D f32 run with DBC under Verlet, 40 under the symplectic scheme; and again with position,
velocity and density, 28 bytes, before the symplectic scheme's second PI). Halo width:
faces.HALO_WIDTH h, as the runs use with DBC. Efficiency: a GPU rank's compute for its own
particles at the rate of Domínguez et al. 2015 (tools/scaling.py GPU_RATE) over that plus sending
the busiest halo (one message to each neighbour per exchange, at tools/scaling.py's network
latency and bandwidth, not overlapped).

Defaults: the billion-particle run of Domínguez et al. 2015 (a wave on an oil rig, 1,004,375,142
fluid particles at dp 6 cm, h 9 cm, 64 GPUs); the talk gives no basin, so the model assumes its
water 10 m deep over a square (`--extent` for another shape).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from scaling import GPU_RATE, NETWORK_BANDWIDTH, NETWORK_LATENCY  # noqa: E402
from taichisph.parallel.grid import choose_grid, halo_report  # noqa: E402
from taichisph.parallel.faces import HALO_WIDTH  # noqa: E402

RIG_FLUID = 1_004_375_142
RIG_DP, RIG_H, RIG_DEPTH = 0.06, 0.09, 10.0
# bytes per halo particle and step (parallel/domain.py: a 3D f32 run with DBC): every carried field
# at NL (pos, vel, rho, mass, id, body; Verlet's previous velocity and density too), then position,
# velocity and density before each further PI of the step
SENT_PER_PARTICLE = {"verlet": 56, "symplectic": 40 + 28}
EXCHANGES = {"verlet": 1, "symplectic": 2}


def efficiency(report, integrator):
    """Compute over compute plus exchange for the busiest rank (see the module's docstring)."""
    neighbours = 3 ** sum(g > 1 for g in report["grid"]) - 1
    exchange = (report["halo_max"] * SENT_PER_PARTICLE[integrator] / NETWORK_BANDWIDTH
                + EXCHANGES[integrator] * neighbours * NETWORK_LATENCY)
    compute = report["own"] / GPU_RATE
    return compute / (compute + exchange)


def rows(extent, particles, width, ranks):
    """(label, report) for the slabs (the grid cut along the longest axis only; None where they are
    thinner than the halo) and the grid at each rank count."""
    extent = np.asarray(extent, dtype=np.float64)
    longest = int(np.argmax(extent))
    for r in ranks:
        try:
            slabs = choose_grid(r, extent, width, cuttable=(longest,))
        except ValueError:
            yield f"{r} slabs", None
        else:
            yield f"{r} slabs", halo_report(slabs, extent, width, particles)
        yield f"{r} grid", halo_report(choose_grid(r, extent, width), extent, width, particles)


def table(extent, particles, width, ranks, integrator):
    """The model's rows as a text table."""
    lines = [f"{'':>12s} {'grid':>12s} {'own/rank':>12s} {'halo mean':>12s} {'halo max':>12s} "
             f"{'ghosts/own':>10s} {'MB sent/step':>12s} {'efficiency':>10s}"]
    for label, rep in rows(extent, particles, width, ranks):
        if rep is None:
            lines.append(f"{label:>12s} {'-':>12s}  slabs thinner than the halo ({width:.3g} m) do not fit")
            continue
        sent = rep["halo_max"] * SENT_PER_PARTICLE[integrator] / 1e6
        grid = " x ".join(str(g) for g in rep["grid"])
        lines.append(f"{label:>12s} {grid:>12s} {rep['own']:12,.0f} {rep['halo_mean']:12,.0f} "
                     f"{rep['halo_max']:12,.0f} {rep['ratio_max']:10.3f} {sent:12.1f} "
                     f"{efficiency(rep, integrator):10.1%}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--extent", type=float, nargs="+", help="the water's extent [m] (default: the oil rig's basin)")
    ap.add_argument("--dp", type=float, default=RIG_DP, help="particle spacing [m], with --extent (the rig: 0.06)")
    ap.add_argument("--h", type=float, default=RIG_H, help="smoothing length [m]")
    ap.add_argument("--particles", type=float, help="fluid particles (default: the extent's volume / dp^3)")
    ap.add_argument("--ranks", type=int, nargs="+", default=[16, 64, 128, 1024])
    ap.add_argument("--integrator", choices=tuple(SENT_PER_PARTICLE), default="verlet",
                    help="what a step sends (the oil rig ran Verlet)")
    args = ap.parse_args(argv)
    width = HALO_WIDTH * args.h
    if args.extent is None:
        side = (RIG_FLUID * RIG_DP ** 3 / RIG_DEPTH) ** 0.5
        extent, particles = [side, side, RIG_DEPTH], float(RIG_FLUID)
        print(f"the oil rig: {RIG_FLUID:,} fluid particles at dp {RIG_DP} m, h {RIG_H} m, water assumed "
              f"{RIG_DEPTH:g} m deep over a square {side:.1f} m wide; halo {width:.3f} m")
    else:
        extent = args.extent
        particles = args.particles or float(np.prod(extent)) / args.dp ** len(extent)
        print(f"{particles:,.0f} particles over {' x '.join(f'{e:g}' for e in extent)} m; halo {width:.3f} m")
    print(table(extent, particles, width, args.ranks, args.integrator))


if __name__ == "__main__":
    main()
