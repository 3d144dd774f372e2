"""Validation of generated waves in a 2D flume: regular waves from a piston and a flap against the
paddle's target, and an irregular JONSWAP sea against linear theory at the gauges."""
import numpy as np

from ...theory import waves
from ..measures import FLUME_D, FLUME_H, FLUME_T, flume_measures
from ..spec import Run, Spec, gauge_table

FLAP = {"geometry.2.motion.type": "flap", "geometry.2.motion.centre": [0.0, 0.0]}  # hinged at the floor


def flume_runs(dps):
    return [Run(f"dp{dp:g}" if paddle == "piston" else f"{paddle}_dp{dp:g}", {"dp": dp, "time.end": 12.0, **overrides},
                {"paddle": paddle}) for dp in dps for paddle, overrides in (("piston", {}), ("flap", FLAP))]


def flume_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    res = f"{run.params['paddle']}, H/dp = {FLUME_H / case.dp:.0f}"
    m = flume_measures(data["time"], data)
    report.row(f"1L wave height [m], {res}", m["H_1L"], FLUME_H, abs(m["H_1L"] / FLUME_H - 1))
    report.row(f"period at 1L [s], {res}", m["period"], FLUME_T, abs(m["period"] / FLUME_T - 1))
    report.row(f"2L wave height [m], {res}", m["H_2L"], FLUME_H, abs(m["H_2L"] / FLUME_H - 1))
    for gauge in ("1L", "2L"):
        first = m[f"H_{gauge}_first"]
        report.row(f"{gauge} first-harmonic height [m], {res}", first, FLUME_H, abs(first / FLUME_H - 1))
    report.row(f"reflection coefficient, {res}", m["reflection"])
    for name in ("H_1L", "H_2L"):
        report.curve(f"{name[2:]}, {res}", data["time"], data[name] - FLUME_D)


WAVE_FLUME2D = Spec(
    name="wave_flume2d", title="Regular waves from a piston and a flap (cases/wave_flume2d.yaml): H = 0.1 m, "
                               "T = 1.4 s, d = 0.4 m",
    definition="period: mean of the zero up-crossing periods at one wavelength (L = 2.39 m) after the ramp's front "
               "has passed (t >= 5.5 s); height: the mean crest-to-trough height of the whole waves (cut at zero "
               "up-crossings) over the same window at one wavelength, and at two wavelengths for t >= 8 s, "
               "against the paddle's target H (first-order theory); reflection: "
               "reflected over incident amplitude from the gauges at x = 2.0 and 2.6 m (two-gauge method, Goda & "
               "Suzuki 1976) for t >= 6 s, with the damping zone one wavelength long at the end; first-harmonic "
               "height: twice the amplitude at the paddle's frequency over the same windows (least squares with "
               "the second and third harmonics), which the free second harmonic that first-order generation "
               "also sheds does not enter. The flap is the case's paddle turned about its front foot (x = 0 on "
               "the floor) instead of pushed",
    case="wave_flume2d.yaml", measure=flume_measure,
    begin=lambda report, tier: report.panel("t [s]", "free surface [m]",
                                            "surface elevation at one and two wavelengths"),
    tiers={"quick": flume_runs((0.02,)), "full": flume_runs((0.02, 0.0125))})


SEA = {"type": "piston_spectrum", "significant_height": 0.08, "peak_period": 1.4, "depth": 0.4, "gamma": 3.3,
       "components": 64, "frequency_range": [0.5, 2.0], "seed": 1, "ramp": 2}
SEA_GAUGES = {"H_1L": (2.39, 8.0), "H_2L": (4.79, 12.0)}  # gauge -> (x [m], start of its window [s])


def sea_measure(report, run, case, sim):
    omega, amplitude, phase = waves.sea_components(SEA["significant_height"], SEA["peak_period"], SEA["gamma"],
                                                   SEA["components"], SEA["frequency_range"], SEA["seed"])
    sim.run()
    data = gauge_table(case)
    res = f"Hs/dp = {SEA['significant_height'] / case.dp:.0f}"
    for name, (x, start) in SEA_GAUGES.items():
        late = data["time"] >= start
        t, eta = data["time"][late], data[name][late] - FLUME_D
        theory = waves.linear_surface(t, x, omega, amplitude, phase, FLUME_D)
        hm0, hm0_theory = 4 * float(np.std(eta)), 4 * float(np.std(theory))
        report.row(f"Hm0 at {name[2:]} [m], {res}", hm0, hm0_theory, abs(hm0 / hm0_theory - 1))
        report.row(f"correlation with linear theory at {name[2:]}, {res}", float(np.corrcoef(eta, theory)[0, 1]))
        tp, tp_theory = waves.peak_period(t, eta), waves.peak_period(t, theory)
        report.row(f"Tp at {name[2:]} [s], {res}", tp, tp_theory, abs(tp / tp_theory - 1))
        if name == "H_1L":
            report.curve(f"taichisph, {res}", t, eta)
            report.curve(f"linear theory, {res}", t, theory, "--")


def sea_runs(dps):
    return [Run(f"dp{dp:g}", {"dp": dp, "time.end": 20.0, "geometry.2.motion": SEA}) for dp in dps]


IRREGULAR_FLUME2D = Spec(
    name="irregular_flume2d", title="An irregular sea from a piston (cases/wave_flume2d.yaml with a JONSWAP "
                                    "paddle): Hs = 0.08 m, Tp = 1.4 s, gamma 3.3, d = 0.4 m",
    definition="Hm0 = 4 sqrt(variance) of the surface at one wavelength (of Tp) for t >= 8 s and at two for "
               "t >= 12 s (once the slowest component's ramp has passed), against linear theory's surface at the "
               "same place over the same window (the paddle's 64 components, each travelling at its own "
               "wavenumber: a deterministic reference, free of the sampling spread of a short record); "
               "correlation: Pearson's coefficient between the two records; Tp: the peak period, 1 / f_p with "
               "f_p the periodogram's frequencies weighted by the fourth power of its density (Young 1995), "
               "of each record over the same window (the paddle's Tp is 1.4 s; linear theory's record at one "
               "wavelength over 8-20 s reads 1.32 s, the spread of a short record)",
    case="wave_flume2d.yaml", measure=sea_measure,
    begin=lambda report, tier: report.panel("t [s]", "free surface [m]", "surface elevation at one wavelength"),
    tiers={"quick": sea_runs((0.02,)), "full": sea_runs((0.02, 0.0125))})
