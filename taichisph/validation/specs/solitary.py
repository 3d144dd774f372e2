"""Validation of a solitary wave from Goring's piston (cases/validation/solitary2d.yaml) against the
first-order theory it is made by: its crest's height and celerity between gauges 10 depths apart."""
import math

import numpy as np

from ...theory import waves
from ..spec import Run, Spec, gauge_table

DEPTH, HEIGHT = 0.2, 0.04  # the case's
STILL = (0.1, 0.5)  # s: the window of each gauge's still level, before the wave's front arrives


def crest(t, level):
    """(time, height) of a record's highest sample, refined by the parabola through it and its
    neighbours."""
    k = int(np.clip(np.argmax(level), 1, len(level) - 2))
    a, b, c = level[k - 1:k + 2]
    curve = a - 2 * b + c
    shift = 0.5 * (a - c) / curve if curve < 0 else 0.0
    return float(t[k] + shift * (t[k + 1] - t[k])), float(b - 0.25 * (a - c) * shift)


def gauge_x(case, name):
    return next(g.at[0] for g in case.gauges if g.name == name)


def solitary_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    t = data["time"]
    near, far = run.params["gauges"]
    res = f"H/dp = {HEIGHT / case.dp:.0f}"
    crests = {}
    for name in (near, far):
        still = float(data[name][(t >= STILL[0]) & (t <= STILL[1])].mean())
        crests[name] = crest(t, data[name] - still)
        x = gauge_x(case, name)
        report.row(f"crest height at {x / DEPTH:.0f} depths [m], {res}", crests[name][1], HEIGHT,
                   abs(crests[name][1] / HEIGHT - 1), key="height")
        report.curve(f"{x / DEPTH:.0f} depths, {res}", t, data[name] - still)
    distance = gauge_x(case, far) - gauge_x(case, near)
    celerity, theory = distance / (crests[far][0] - crests[near][0]), math.sqrt(waves.G * (DEPTH + HEIGHT))
    report.row(f"crest celerity over {distance / DEPTH:.0f} depths [m/s], {res}", celerity, theory,
               abs(celerity / theory - 1), key="celerity")
    kept = crests[far][1] / crests[near][1]
    report.row(f"height kept over {distance / DEPTH:.0f} depths, {res}", kept, 1.0, abs(kept - 1), key="kept")


def solitary_begin(report, tier):
    report.panel("t [s]", "surface elevation [m]", "the solitary wave at the gauges")
    t = np.linspace(0, 4.3, 861)
    _, _, stroke, _ = waves.solitary_piston(HEIGHT, DEPTH)
    for x in (2.0, 4.0):  # the theory's wave, x from the mid-stroke
        report.curve(f"theory, {x / DEPTH:.0f} depths", t, waves.solitary_surface(t, x - stroke / 2, HEIGHT, DEPTH), "--")


# the test tier: the first 3 m of the flume (the crest passes 10 depths at 2.6 s; the far wall's
# echo of the wave's front, 1 m ahead of it, is 0.2 % of H when it comes back there), at coefsound
# 10 (c0 = 14 m/s, 9 times the crest's celerity; half the steps of the case's 20, the crest at 10
# depths 2.4 % high and its celerity 0.8 % low there, 2.5 % and 0.7 % at 20)
SHORT = {"domain.max": [3.0, 0.4], "geometry.0.fluid.box.max": [3.0, 0.2], "geometry.1.boundary.tank.max": [3.0, 0.4],
         "time.end": 2.8, "physics.coefsound": 10}


SOLITARY2D = Spec(
    name="solitary2d", title="A solitary wave from Goring's piston (cases/validation/solitary2d.yaml): H = 0.04 m, "
                             "d = 0.2 m (H/d = 0.2)",
    definition="crest height: a gauge's highest surface elevation above its own still level (its mean over "
               "0.1-0.5 s, before the wave's front arrives), the sample refined by a parabola through its "
               "neighbours, against the paddle's target H; celerity: the gauges' distance over the time between "
               "their crests, against first-order theory's sqrt(g (d + H)); kept: the far crest's height over the "
               "near one's",
    case="validation/solitary2d.yaml", measure=solitary_measure, begin=solitary_begin,
    tiers={"test": [Run("dp0.02", {"dp": 0.02, **SHORT}, {"gauges": ("H_5d", "H_10d")})],
           "quick": [Run("dp0.01", {"dp": 0.01}, {"gauges": ("H_10d", "H_20d")})],
           "full": [Run(f"dp{dp:g}", {"dp": dp}, {"gauges": ("H_10d", "H_20d")}) for dp in (0.01, 0.005)]},
    # the bars: height within 5 % and celerity within 2 % over 10 depths
    tolerance={"height": 0.05, "celerity": 0.02, "kept": 0.05})
