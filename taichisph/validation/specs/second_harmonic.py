"""Validation of second-order wave generation (cases/validation/second_harmonic2d.yaml): the free
second harmonic a piston sheds when it is driven to first order, and what is left of it under
Madsen's second-order stroke (`order: 2`), split from the harmonic bound to the wave along a line
of gauges (waves.bound_and_free_second_harmonic)."""
import numpy as np

from ...theory import waves
from ..spec import Run, Spec, gauge_table


def piston(case):
    """The case's piston (its paddle's first motion)."""
    return next(m for b in case.geometry for m in (b.motion or ()) if m.type == "piston")


def harmonics_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    m = piston(case)
    line = [g for g in case.gauges if g.type == "height"]
    x = np.array([g.at[0] for g in line])
    # from when the slowest part, the free harmonic, has passed the farthest gauge at full height
    start = m.ramp * m.period + x.max() / waves.group_velocity(m.period / 2, m.depth)
    late = data["time"] >= start
    t = data["time"][late]
    records = [data[g.name][late] for g in line]
    bound, free = waves.bound_and_free_second_harmonic(t, records, x, m.period, m.depth)
    amplitudes = np.array([waves.harmonic_amplitudes(t, r, 2 * np.pi / m.period, 3) for r in records])
    first = float(amplitudes[:, 0].mean())
    stokes = waves.bound_second_harmonic(first, m.period, m.depth)
    label = f"order {m.order}, H/dp = {m.wave_height / case.dp:.0f}"
    report.row(f"first harmonic along the gauges [m], {label}", first, m.wave_height / 2, abs(2 * first / m.wave_height - 1))
    report.row(f"bound second harmonic [m], {label}", bound, stokes, abs(bound / stokes - 1))
    report.row(f"free second harmonic [m], {label}", free)
    report.curve(f"|Z(2 omega)| at each gauge, {label}", x, amplitudes[:, 1], "o-", panel=0)
    if m.order == 1:
        report.memo[case.dp] = free
    elif case.dp in report.memo:
        first_order = report.memo[case.dp]
        report.row(f"free second harmonic, order 2 over order 1, H/dp = {m.wave_height / case.dp:.0f}",
                   free, first_order, free / first_order, key="free ratio")


def order_runs(dp, **overrides):
    """The piston driven to first order, then to second (in that order: the second is judged
    against the first)."""
    return [Run(f"order{order}_dp{dp:g}", {"dp": dp, "geometry.2.motion.order": order, **overrides})
            for order in (1, 2)]


# the test tier: a ramp one period long and two periods measured (from 4.8 s to 8 s), not three,
# at coefsound 10 (c0 = 19.8 m/s, 11 times the wave's celerity; half the steps of the case's 20:
# the free-harmonic ratio 24 % there, 15 % at 20)
SHORT = {"geometry.2.motion.ramp": 1, "time.end": 8.0, "physics.coefsound": 10}


SECOND_HARMONIC2D = Spec(
    name="second_harmonic2d",
    title="Second-order wave generation (cases/validation/second_harmonic2d.yaml): a piston making H = 0.1 m, "
          "T = 1.6 s in d = 0.4 m (kd = 0.89), driven to first and to second order (Madsen 1971)",
    definition="each gauge's complex amplitude at twice the wave's frequency (least squares with the first and "
               "third harmonics), from when the free harmonic (group velocity 0.66 m/s) has passed the last gauge at x = 2.1 m once the ramp is over, "
               "fitted along the 17 gauges from x = 0.5 m to 2.1 m as a bound harmonic (wavenumber 2k) and a free "
               "wave (wavenumber k_2 of the dispersion relation at 2 omega) by least squares; the bound one "
               "against Stokes' second-order amplitude for the mean first harmonic along the gauges; the free one "
               "under order 2 against the same under order 1",
    case="validation/second_harmonic2d.yaml", measure=harmonics_measure,
    begin=lambda report, tier: report.panel("x [m]", "second-harmonic amplitude [m]", "the second harmonic along the flume"),
    tiers={"test": order_runs(0.04, **SHORT), "quick": order_runs(0.02), "full": order_runs(0.02) + order_runs(0.0125)},
    # the bar: second-order generation leaves at most a third of first order's free harmonic
    tolerance={"free ratio": 1 / 3})
