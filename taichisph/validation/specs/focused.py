"""Validation of a focused wave group (cases/validation/focused2d.yaml) against the linear theory it
is made by: where and when it focuses, and its crest there against the components' linear sum."""
import numpy as np

from ...theory import waves
from ..spec import Run, Spec, gauge_table
from .solitary import STILL, crest


def focused_motion(case):
    """The case's focused wavemaker (its paddle's first motion)."""
    return next(m for b in case.geometry for m in (b.motion or ()) if m.type.endswith("_focused"))


def focused_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    t = data["time"]
    m = focused_motion(case)
    line = [g for g in case.gauges if g.type == "height"]
    x = np.array([g.at[0] for g in line])
    elevation = {g.name: data[g.name] - float(data[g.name][(t >= STILL[0]) & (t <= STILL[1])].mean()) for g in line}
    times, heights = np.array([crest(t, elevation[g.name]) for g in line]).T
    place, height = crest(x, heights)  # the highest crest along the flume, refined the same way
    when = float(np.interp(place, x, times))
    res = f"crest/dp = {m.focus_amplitude / case.dp:.0f}"
    report.row(f"focus place [m], {res}", place, m.focus_distance, abs(place / m.focus_distance - 1), key="place")
    report.row(f"focus time [s], {res}", when, m.focus_time, abs(when / m.focus_time - 1), key="time")
    report.row(f"crest at the focus against the linear sum [m], {res}", height, m.focus_amplitude,
               abs(height / m.focus_amplitude - 1), key="linear")
    second = waves.second_order_crest(m.focus_amplitude, m.peak_period, m.depth)
    report.row(f"crest at the focus against second order [m], {res}", height, second, abs(height / second - 1),
               key="crest" if run.params.get("judge_crest", True) else None)
    report.curve(f"crests along the flume, {res}", x, heights, "o-", panel=0)
    nearest = line[int(np.argmin(np.abs(x - m.focus_distance)))]
    report.curve(f"at x = {nearest.at[0]:g} m, {res}", t, elevation[nearest.name], panel=1)
    if run is report.spec.tiers[report.tier][0]:  # the theory once, beside the first run
        omega, amplitude, phase = waves.focused_components(m.focus_amplitude, m.peak_period, m.gamma, m.components,
                                                           m.frequency_range, m.focus_distance, m.focus_time, m.depth)
        report.curve(f"linear theory at x = {nearest.at[0]:g} m", t,
                     waves.linear_surface(t, nearest.at[0], omega, amplitude, phase, m.depth), "--", panel=1)


def focused_begin(report, tier):
    report.panel("x [m]", "crest [m]", "the highest crest at each gauge")
    report.panel("t [s]", "surface elevation [m]", "the group at the gauge nearest the focus")


FOCUSED2D = Spec(
    name="focused2d", title="A focused wave group (cases/validation/focused2d.yaml): 32 components of a JONSWAP "
                            "spectrum, Tp = 1.4 s, meeting 3 m from the paddle at 7 s, crest 0.04 m in d = 0.4 m",
    definition="the highest crest at each of the gauges every 0.1 m (a gauge's highest surface elevation above "
               "its own still level, its mean over 0.1-0.5 s; the sample refined by a parabola through its "
               "neighbours); focus place and crest: the parabola through the highest gauge's crest and its "
               "neighbours'; focus time: the crests' times interpolated to that place; against the wavemaker's "
               "focus, and the crest against the components' linear sum and against its second-order estimate, the "
               "linear sum's crest with Stokes' second harmonic at the peak period (waves.second_order_crest)",
    case="validation/focused2d.yaml", measure=focused_measure, begin=focused_begin,
    # the test tier at coefsound 10 (c0 = 19.8 m/s, 10 times the waves' celerity): half the steps of
    # the case's 20; its focus 1.6 % past 3 m and 0.2 % late there, 1.3 % and 0.1 % early at 20
    tiers={"test": [Run("dp0.04", {"dp": 0.04, "physics.coefsound": 10}, {"judge_crest": False})],
           "quick": [Run("dp0.02", {"dp": 0.02})],
           "full": [Run(f"dp{dp:g}", {"dp": dp}) for dp in (0.02, 0.01)]},
    # the test tier's crest is one dp, not judged there; the bars: place and time within
    # 2 %; the crest within 10 % of second-order theory's
    # (the linear sum's, reported, is 13 % short of it at this steepness, k_p A = 0.105, kd = 1.05)
    tolerance={"place": 0.02, "time": 0.02, "crest": 0.10})
