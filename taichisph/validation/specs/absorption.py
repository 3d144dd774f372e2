"""Validation of active absorption at the paddle (cases/validation/absorbing_flume2d.yaml): a flume
closed by a vertical wall, no damping zone, its piston absorbing (`absorb: true`) or not. The
incident wave at the gauge pair is split from the one the wall sends back (Goda & Suzuki 1976,
waves.incident_and_reflected) over two-period windows: absorbing, the paddle lets the returning
wave through and the incident wave keeps the target height; reflecting, the paddle sends the
returning wave out again and the incident wave grows with each round trip."""
import numpy as np

from ...theory import waves
from ..spec import Run, Spec, gauge_table
from .second_harmonic import piston


# H/dp from which the height is judged against the target: coarser waves lose more than 10 % of it on
# their way to the pair whatever the paddle does (at H/dp 2.5, 11 %); the incident wave's steadiness, the
# absorber's own error, is judged at every resolution (at H/dp 2.5 it strays 3.7 % from its first window's
# height, against +110 % with the paddle not absorbing)
JUDGED_FROM = 4


def incident_heights(data, case, motion):
    """(window starts, incident and reflected heights) over the whole two-period windows from when
    the ramped wave's front reaches the first gauge of the pair at full height."""
    a, b = [g for g in case.gauges if g.type == "height"][:2]
    period, depth = motion.period, motion.depth
    k = waves.wavenumber(period, depth)
    t = data["time"]
    first = motion.ramp * period + a.at[0] / waves.group_velocity(period, depth)
    starts = np.arange(first, t[-1] - 2 * period + 1e-9, 2 * period)
    split = [waves.incident_and_reflected(t[w], data[a.name][w], data[b.name][w], a.at[0], b.at[0], period, k)
             for w in ((t >= s) & (t < s + 2 * period) for s in starts)]
    return starts, 2 * np.array([s[0] for s in split]), 2 * np.array([s[1] for s in split])


def absorption_measure(report, run, case, sim):
    sim.run()
    motion = piston(case)
    starts, incident, reflected = incident_heights(gauge_table(case), case, motion)
    target = motion.wave_height
    paddle = "absorbing" if motion.absorb else "reflecting"
    label = f"{paddle} paddle, H/dp = {target / case.dp:.0f}"
    worst = int(np.argmax(np.abs(incident / target - 1)))
    report.row(f"incident height, the window farthest from H [m], {label}", incident[worst], target,
               abs(incident[worst] / target - 1),
               key="incident" if motion.absorb and target / case.dp >= JUDGED_FROM else None)
    drift = incident[1:] / incident[0] - 1
    farthest = int(np.argmax(np.abs(drift)))
    report.row(f"incident height, the window farthest from the first window's, over it, {label}",
               1 + drift[farthest], 1.0, abs(drift[farthest]), key="steady" if motion.absorb else None)
    report.row(f"height the wall sends back, mean [m], {label}", float(reflected.mean()))
    report.curve(f"incident, {label}", starts + motion.period, incident, "o-")
    report.curve(f"reflected, {label}", starts + motion.period, reflected, "x--")


def paddle_runs(dp, paddles, **overrides):
    return [Run(f"{'absorbing' if absorb else 'reflecting'}_dp{dp:g}",
                {"dp": dp, "geometry.2.motion.absorb": absorb, **overrides}) for absorb in paddles]


# the test tier: a flume one wavelength long (the round trip two), the pair at 0.5 and 0.75 L, three windows
ONE_WAVELENGTH = {"domain.max": [2.39, 0.8], "geometry.0.fluid.box.max": [2.39, 0.4],
                  "geometry.1.boundary.tank.max": [2.39, 0.8], "gauges.0.at": [1.2], "gauges.1.at": [1.8],
                  "time.end": 12.2}

ABSORBING_FLUME2D = Spec(
    name="absorbing_flume2d",
    title="Active absorption at the paddle (cases/validation/absorbing_flume2d.yaml): a piston making H = 0.1 m, "
          "T = 1.4 s in d = 0.4 m, in a flume closed by a wall two wavelengths away, absorbing and not",
    definition="the incident and reflected waves at the gauge pair a quarter wavelength apart (x = 2.39 and 2.99 m), "
               "split by the two-gauge method (Goda & Suzuki 1976) over each whole two-period window from when the "
               "ramped wave's front reaches the pair at full height to the run's end (20 periods); the window whose "
               "incident height is farthest from the target H, and the one farthest from the first window's (the "
               "wave as this resolution makes it and carries it to the pair, before what the paddle sends out again "
               "has reached it)",
    case="validation/absorbing_flume2d.yaml", measure=absorption_measure,
    begin=lambda report, tier: report.panel("t [s]", "wave height [m]", "incident and reflected waves at the pair"),
    tiers={"test": paddle_runs(0.04, (True,), **ONE_WAVELENGTH), "quick": paddle_runs(0.02, (True, False)),
           "full": paddle_runs(0.02, (True, False)) + paddle_runs(0.0125, (True,))},
    # the bar: with absorption the height at one wavelength within 10 % of the target for 20 periods;
    # and within 10 % of what it was before anything came back (the test tier's coarse waves fall short of H
    # on their way to the pair whatever the paddle does)
    tolerance={"incident": 0.10, "steady": 0.10})
