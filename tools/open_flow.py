"""Measure the flows of the open-boundary cases (docs/open_boundaries.md's accuracy table).

    python tools/open_flow.py channel [--end 10] [--set dp=0.005 ...]
    python tools/open_flow.py poiseuille [--end 1.5]

channel (cases/open_channel2d.yaml): every second, the particles that came in since t = 1 s (from
the inlet's ids) and those that went out (the same less the growth of the count), the largest error of the depth halfway along (sampled every 0.1 s), and each
particle row's mean speed there averaged over the second, against the inflow's 0.1 m and 0.2 m/s. poiseuille (cases/validation/poiseuille_open.yaml): the profile halfway along,
averaged from t = 1 s to the end, against 6 U (y/H)(1 - y/H), and the flux against U H.
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import taichisph as ts  # noqa: E402
from taichisph.config.case import parse_override  # noqa: E402


def row_means(p, water, dp, vertical):
    """Each particle row's mean x velocity among `water`, bottom row first."""
    rows = np.round(p["pos"][water, vertical] / dp - 0.5).astype(int)
    return np.bincount(rows, p["vel"][water, 0]) / np.maximum(np.bincount(rows), 1)


def made_so_far(p, base, columns):
    """The particles the inlet has made by now: per column the newest generation of its ids (id =
    base + generation C + column, geometry/buffers.py), summed."""
    mine = p["id"] >= base
    generation = (p["id"][mine] - base) // columns
    newest = np.zeros(columns, np.int64)
    np.maximum.at(newest, (p["id"][mine] - base) % columns, generation)
    return int(newest.sum())


def channel(args, overrides):
    case = ts.load_case(os.path.join(ROOT, "cases", "open_channel2d.yaml"), overrides)
    sim = ts.Simulation(case, outputs=False)
    dp, depth, speed = case.dp, 0.1, 0.2
    first = sim.particles()
    base, layers = int(first["id"][first["zone"] == 1].min()), case.open_boundaries[0].layers
    columns = int((first["zone"] == 1).sum()) // layers
    sim.run(until=1.0)
    p = sim.particles()
    made0, n0 = made_so_far(p, base, columns), len(p["id"])
    print("t [s]   in    out   depth error   worst row speed error (rows averaged over the second before; "
          "the row, 0 at the bed)   below the top row")
    for t in np.arange(2.0, args.end + 1e-9, 1.0):
        rows, levels = [], []
        for sample in np.arange(t - 0.9, t + 1e-9, 0.1):
            sim.run(until=sample)
            p = sim.particles()
            water = (p["zone"] == 0) & (p["kind"] == 0) & (np.abs(p["pos"][:, 0] - 0.5) < 0.05)
            levels.append(p["pos"][water, 1].max() + dp / 2)
            rows.append(row_means(p, water, dp, 1))
        came = made_so_far(p, base, columns) - made0
        left = came - (len(p["id"]) - n0)  # what came in and is not here any more
        worst_level = max(abs(level - depth) for level in levels) / depth
        profile = np.mean([r[:min(map(len, rows))] for r in rows], axis=0)
        error = np.abs(profile / speed - 1)
        print(f"{sim.time:5.2f} {came:5d} {left:5d}   {worst_level:8.2%}     {error.max():8.2%} (row {error.argmax()})"
              f"     {error[:-1].max():8.2%}")
    print(f"excluded: {sim.excluded}")


def poiseuille(args, overrides):
    case = ts.load_case(os.path.join(ROOT, "cases", "validation", "poiseuille_open.yaml"), overrides)
    sim = ts.Simulation(case, outputs=False)
    height, speed = 0.02, 0.01
    profiles = []
    for t in np.arange(1.0, args.end + 1e-9, 0.05):
        sim.run(until=t)
        p = sim.particles()
        water = (p["kind"] == 0) & (np.abs(p["pos"][:, 0] - 0.05) < 0.005)
        profiles.append(row_means(p, water, case.dp, 1))
    u = np.mean(profiles, axis=0)
    y = (np.arange(len(u)) + 0.5) * case.dp
    exact = 6 * speed * (y / height) * (1 - y / height)
    print(f"profile error (of u_max): {np.abs(u - exact).max() / (1.5 * speed):.2%}; "
          f"flux / (U H) - 1: {u.mean() / speed - 1:+.2%}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=["channel", "poiseuille"])
    parser.add_argument("--end", type=float, default=None, help="simulated time to run to [s]")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a case override")
    args = parser.parse_args()
    args.end = args.end or (10.0 if args.case == "channel" else 1.5)
    overrides = {"output.progress_every": 0, **dict(parse_override(o) for o in args.set)}
    (channel if args.case == "channel" else poiseuille)(args, overrides)


if __name__ == "__main__":
    main()
