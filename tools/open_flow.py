"""Measure the flows of the open-boundary cases (docs/open_boundaries.md's accuracy table).

    python tools/open_flow.py channel [--end 10] [--set dp=0.005 ...]
    python tools/open_flow.py channel3d [--end 10]
    python tools/open_flow.py poiseuille [--end 1.5]
    python tools/open_flow.py waves [--end 10] [--paddle]
    python tools/open_flow.py current [--end 12]

channel (cases/open_channel2d.yaml; channel3d: cases/open_channel3d.yaml): every second, the particles that came in since t = 1 s (from
the inlet's ids) and those that went out (the same less the growth of the count), the largest error of the depth halfway along (sampled every 0.1 s), and each
particle row's mean speed there averaged over the second, against the outlet's elevation and the inflow's speed, and the
particle count against the start's (`--end 50`: ten flow-through times of the 2D channel). poiseuille (cases/validation/poiseuille_open.yaml): the profile halfway along,
averaged from t = 1 s to the end, against 6 U (y/H)(1 - y/H), and the flux against U H. waves
(cases/wave_inlet2d.yaml; with --paddle its twin cases/wave_flume2d.yaml, under the same mDBC
walls): at each height gauge, from when the ramp's end reaches it (at the group velocity) to the
end, the waves' mean height (zero up-crossings) and the first harmonic's 2 a against the target
H, the second harmonic's amplitude and the mean level; and the reflection from the gauge pair
(Goda & Suzuki 1976). current (cases/wave_current2d.yaml): the mean flow halfway to the damping
zone against the current, then the waves' table with the wave's length and group velocity on
the current, and each gauge's mean period.
"""
import argparse
import math
import os
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import taichisph as ts  # noqa: E402
from taichisph.config.case import parse_override  # noqa: E402
from taichisph.measure.flux import volume_flux  # noqa: E402
from taichisph.theory import waves  # noqa: E402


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
    name = "open_channel3d" if args.case == "channel3d" else "open_channel2d"
    case = ts.load_case(os.path.join(ROOT, "cases", f"{name}.yaml"), overrides)
    sim = ts.Simulation(case, outputs=False)
    inlet, outlet = case.open_boundaries
    dp, depth, speed, up = case.dp, outlet.elevation, inlet.velocity, case.dim - 1
    middle = 0.5 * (case.domain.min[0] + case.domain.max[0])
    first = sim.particles()
    base, layers = int(first["id"][first["zone"] == 1].min()), case.open_boundaries[0].layers
    columns = int((first["zone"] == 1).sum()) // layers
    sim.run(until=1.0)
    p = sim.particles()
    made0, n0 = made_so_far(p, base, columns), len(p["id"])
    print("t [s]   in    out   depth error   worst row speed error (rows averaged over the second before; "
          "the row, 0 at the bed)   below the top row   largest vertical speed / inflow   particles / at the start - 1")
    for t in np.arange(2.0, args.end + 1e-9, 1.0):
        rows, levels, vertical = [], [], 0.0
        for sample in np.arange(t - 0.9, t + 1e-9, 0.1):
            sim.run(until=sample)
            p = sim.particles()
            water = (p["zone"] == 0) & (p["kind"] == 0) & (np.abs(p["pos"][:, 0] - middle) < 0.05)
            levels.append(p["pos"][water, up].max() + dp / 2)
            rows.append(row_means(p, water, dp, up))
            vertical = max(vertical, np.abs(p["vel"][water, up]).max())
        came = made_so_far(p, base, columns) - made0
        left = came - (len(p["id"]) - n0)  # what came in and is not here any more
        worst_level = max(abs(level - depth) for level in levels) / depth
        profile = np.mean([r[:min(map(len, rows))] for r in rows], axis=0)
        error = np.abs(profile / speed - 1)
        print(f"{sim.time:5.2f} {came:5d} {left:5d}   {worst_level:8.2%}     {error.max():8.2%} (row {error.argmax()})"
              f"     {error[:-1].max():8.2%}     {vertical / speed:6.1%}     {len(p['id']) / len(first['id']) - 1:+.2%}")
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


def wave_gauges(args, overrides):
    name = "wave_flume2d" if args.paddle else "wave_inlet2d"
    out = tempfile.mkdtemp(prefix=name)
    settings = {"output.dir": out, "output.vtk": False, "output.hdf5": False, "output.frames": False,
                **({"physics.boundary": "mdbc"} if args.paddle else {}), **overrides}
    case = ts.load_case(os.path.join(ROOT, "cases", f"{name}.yaml"), settings)
    ts.Simulation(case).run(until=args.end)
    report_waves(case, os.path.join(out, "gauges.csv"), args.end)


def report_waves(case, gauges_csv, end):
    """The table `waves` prints, from a run's gauges.csv; the wave is the inlet's theory or the
    paddle's motion."""
    if case.open_boundaries:
        inlet = case.open_boundaries[0]
        wave = inlet.velocity["waves"]
        height, period, ramp = wave["height"], wave["period"], wave.get("ramp", 2.0)
        depth, start = inlet.elevation - inlet.box.min[-1], inlet.box.max[0]  # start: the generator's face
        current = wave.get("current", 0.0)
    else:
        paddle = next(m for body in case.geometry for m in (body.motion or []) if m.type == "piston")
        height, period, depth, ramp, start = paddle.wave_height, paddle.period, paddle.depth, paddle.ramp, 0.0
        current = 0.0
    name = case.name
    g = np.genfromtxt(gauges_csv, delimiter=",", names=True)
    t, omega, k = g["time"], 2 * math.pi / period, waves.wavenumber(period, depth, current=current)
    speed = waves.group_velocity(period, depth, current=current)
    print(f"{name}: gauge  distance [m]  from [s]  mean height / H - 1  2 a1 / H - 1  a2 [mm]  mean level [mm]"
          "  mean period / T - 1")
    for gauge in case.gauges:
        if gauge.type != "height":
            continue
        distance = gauge.at[0] - start
        since = ramp * period + distance / speed
        whole = int((end - since) / period)
        if whole < 1:
            continue
        window = (t >= since) & (t < since + whole * period)
        eta = g[gauge.name][window] - depth
        heights = waves.wave_heights(t[window], eta)
        a1, a2 = waves.harmonic_amplitudes(t[window], eta, omega, 2)
        mean_height = f"{heights.mean() / height - 1:+.1%}" if len(heights) else "-"
        crossings = waves.up_crossings(t[window], eta)
        mean_period = f"{np.diff(crossings).mean() / period - 1:+.2%}" if len(crossings) > 1 else "-"
        print(f"  {gauge.name:8s} {distance:6.2f}  {since:6.2f}  {mean_height:>10s}  {2 * a1 / height - 1:+.1%}"
              f"  {1000 * a2:6.2f}  {1000 * eta.mean():+6.2f}  {mean_period:>8s}")
    pair = [gg for gg in case.gauges if gg.name in ("H_a", "H_b")]
    if len(pair) == 2:
        since = ramp * period + (pair[1].at[0] - start) / speed
        window = (t >= since) & (t < end)
        incident, reflected = waves.incident_and_reflected(t[window], g["H_a"][window], g["H_b"][window],
                                                           pair[0].at[0], pair[1].at[0], period, k)
        print(f"  incident height {2 * incident:.4f} m, reflection {reflected / incident:.1%}")


def wave_current(args, overrides):
    """cases/wave_current2d.yaml: the mean flow in front of the inlet and halfway along (the volume
    flux through a slab 0.2 m wide, measure/flux.py, sampled 50 times a period over whole periods
    from when the end of the ramp reaches halfway) over the still water depth, against the
    current; then the waves' table, on the current."""
    out = tempfile.mkdtemp(prefix="wave_current2d")
    settings = {"output.dir": out, "output.vtk": False, "output.hdf5": False, "output.frames": False, **overrides}
    case = ts.load_case(os.path.join(ROOT, "cases", "wave_current2d.yaml"), settings)
    inlet = case.open_boundaries[0]
    wave = inlet.velocity["waves"]
    period, current, depth = wave["period"], wave["current"], inlet.elevation - inlet.box.min[-1]
    middle = 0.5 * (inlet.box.max[0] + getattr(case.damping[0], "from")[0])  # halfway to the damping zone
    since = wave.get("ramp", 2.0) * period + (middle - inlet.box.max[0]) / waves.group_velocity(period, depth,
                                                                                                current=current)
    sim = ts.Simulation(case)
    sim.run(until=since)
    whole = int((args.end - since) / period)
    places = (inlet.box.max[0] + 0.2, middle)  # just in front of the inlet, and halfway
    fluxes = []
    for t in since + np.arange(1, 50 * whole + 1) * (period / 50):
        sim.run(until=t)
        p = sim.particles()
        fluxes.append([volume_flux(p, x, 0.2) for x in places])
    per_period = np.asarray(fluxes).reshape(whole, 50, len(places)).mean(axis=1) / depth / current - 1
    for x, mean_flow, spread in zip(places, np.mean(fluxes, axis=0) / depth, per_period.T):
        print(f"mean flow at x = {x:.2f} m over {whole} periods from {since:.2f} s: {mean_flow:.4f} m/s, "
              f"{mean_flow / current - 1:+.2%} of the current {current:g} m/s (each period's "
              f"{spread.min():+.1%} to {spread.max():+.1%})")
    print(f"excluded: {sim.excluded}")
    report_waves(case, os.path.join(out, "gauges.csv"), args.end)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=["channel", "channel3d", "poiseuille", "waves", "current"])
    parser.add_argument("--paddle", action="store_true", help="waves: the paddle's flume instead of the inlet's")
    parser.add_argument("--end", type=float, default=None, help="simulated time to run to [s]")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a case override")
    args = parser.parse_args()
    args.end = args.end or {"channel": 10.0, "channel3d": 10.0, "poiseuille": 1.5, "waves": 10.0,
                            "current": 12.0}[args.case]
    overrides = {"output.progress_every": 0, **dict(parse_override(o) for o in args.set)}
    {"channel": channel, "channel3d": channel, "poiseuille": poiseuille, "waves": wave_gauges,
     "current": wave_current}[args.case](args, overrides)


if __name__ == "__main__":
    main()
