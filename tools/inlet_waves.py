"""Write a wave inlet's table from theory, in the layout a wave model's output takes
(docs/open_boundaries.md, "Waves through an inlet"):

    python tools/inlet_waves.py --height 0.1 --period 1.4 --depth 0.4 --end 12 -o waves.csv

gives the rows a `velocity: {waves: {height: 0.1, period: 1.4}}` inlet in 0.4 m of water computes
itself to time.end 12 s (theory/waves.py's inlet_waves, at the same fractions of the water column),
written to the last digit: `velocity: {waves: {file: waves.csv}}` then runs bit for bit as the
theory does (`--current 0.2` for `current: 0.2`). A file from a wave propagation model takes its
place to couple the two.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from taichisph.config import series  # noqa: E402
from taichisph.config.open_boundaries import WAVE_LEVELS  # noqa: E402
from taichisph.theory.waves import inlet_waves  # noqa: E402


def write_table(path, times, eta, speeds, levels):
    """The CSV: a header `time,elevation,u@s,...`, then a row per time, every number as repr writes it."""
    series.write_table(path, ["time", "elevation"] + [f"u@{repr(float(s))}" for s in levels],
                       np.column_stack([times, eta, speeds]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--height", type=float, required=True, help="wave height H [m]")
    ap.add_argument("--period", type=float, required=True, help="wave period T [s]")
    ap.add_argument("--depth", type=float, required=True, help="still water depth at the inlet [m]")
    ap.add_argument("--order", type=int, choices=(1, 2), default=1, help="1 linear, 2 Stokes' second order")
    ap.add_argument("--ramp", type=float, default=2.0, help="periods over which the wave grows")
    ap.add_argument("--current", type=float, default=0.0, help="a current under the wave, its mean flow [m/s]")
    ap.add_argument("--end", type=float, required=True, help="the last time the table must reach [s]")
    ap.add_argument("-o", "--output", required=True, help="the CSV to write")
    args = ap.parse_args(argv)
    levels = np.linspace(0.0, 1.0, WAVE_LEVELS)
    times, eta, speeds = inlet_waves(args.height, args.period, args.depth, args.order, args.ramp, args.end, levels,
                                     current=args.current)
    write_table(args.output, times, eta, speeds, levels)
    print(f"{args.output}: {len(times)} rows, {len(levels)} levels, t = 0 - {times[-1]:.4g} s")


if __name__ == "__main__":
    main()
