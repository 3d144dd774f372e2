"""The measures the validation cases are judged by (tools/validate.py, its tests, and
tools/versus_dualsphysics.py): running means, first times, wave heights and harmonics, heave
decays, and the definitions and levels of the Lobovsky et al. (2014) and SPHERIC test 2
(Kleefsman et al. 2005) measures, with the experiments' constants they use. Pure numpy."""
import math

import numpy as np

from ..theory import waves
from . import references


LOBOVSKY_SMOOTHING = 0.05


def running_mean(t, values, window):
    """Mean of `values` over [t - window/2, t + window/2] at each sample (uniform or not)."""
    cumulative = np.concatenate([[0.0], np.cumsum(values)])
    half = window / 2 * (1 + 1e-9)  # both ends in, whatever the rounding of the sample times
    lo = np.searchsorted(t, t - half, side="left")
    hi = np.searchsorted(t, t + half, side="right")
    return (cumulative[hi] - cumulative[lo]) / (hi - lo)


def pressure_measures(t_star, p_star, smooth):
    """(impact T*, peak of the smoothed P*, mean P* over 3 <= T* <= 5), as lobovsky2d defines them."""
    hit = np.nonzero(p_star >= 0.2)[0]
    impact = float(t_star[hit[0]]) if len(hit) else float("nan")
    late = (t_star >= 3) & (t_star <= 5)
    return impact, float(smooth.max()), float(p_star[late].mean())


def first_time(t, values, level):
    """The first sample time where `values` reaches `level`; None if it never does."""
    above = np.nonzero(values >= level)[0]
    return float(t[above[0]]) if len(above) else None


SPHERIC2_ARRIVALS = (("H3", 0.02), ("H2", 0.02), ("H1", 0.02), ("P1", 2000.0))  # gauge, level (m or Pa)


SPHERIC2_WINDOW, SPHERIC2_DEPTH = (0.3, 1.0), 0.55  # the heights' window [s] and scale [m] (the column's depth)


SPHERIC2_DRAWDOWN = ("H4", 0.03)  # the reservoir's gauge, and how far [m] its water falls in the drawdown measure


def spheric2_measures(t, series, experiment):
    """SPHERIC test 2's measures of one record (`series`: gauge name -> array over `t`), beside
    the experiment's (taichisph/data/kleefsman2005_spheric2.csv, the same dict layout): the first
    time each of SPHERIC2_ARRIVALS reaches its level, and at H2, H3 and H4 the largest difference
    from the measured height over SPHERIC2_WINDOW (the experiment interpolated to the run's gauge
    times), over the column's depth."""
    out = spheric2_arrivals(t, series)
    w = (t >= SPHERIC2_WINDOW[0]) & (t <= SPHERIC2_WINDOW[1])
    for name in ("H2", "H3", "H4"):
        measured = np.interp(t[w], experiment["t"], experiment[name])
        difference = np.abs(series[name][w] - measured).max() if w.any() else np.nan  # a run not there yet
        out[f"{name} height"] = float(difference) / SPHERIC2_DEPTH
    return out


def spheric2_arrivals(t, series):
    """{"<gauge> arrival": the first time it reaches its level} for those of SPHERIC2_ARRIVALS the
    record has; for a run with the case's volume gauges (H1_volume, ...), also "<gauge> arrival
    (volume)": the first time the water's volume per unit area there exceeds the same level
    (measure/gauges.py). "H4 drawdown": the first time the reservoir's water at H4 stands
    SPHERIC2_DRAWDOWN's fall below its first sample (the record's is 0.5503 m, the column's depth
    0.55), a clock far from the front and from any wall's drag."""
    names = series_names(series)
    out = {f"{name} arrival": first_time(t, series[name], level) for name, level in SPHERIC2_ARRIVALS
           if name in names}
    for name, level in SPHERIC2_ARRIVALS:
        if f"{name}_volume" in names:
            out[f"{name} arrival (volume)"] = first_time(t, series[f"{name}_volume"], level)
    name, fall = SPHERIC2_DRAWDOWN
    for column, how in ((name, ""), (f"{name}_volume", " (volume)")):
        if column in names:
            out[f"{name} drawdown{how}"] = first_time(t, series[column][0] - series[column], fall)
    return out


def series_names(series):
    """The column names of a gauge record: a dict's keys or a structured array's fields."""
    return series.dtype.names if hasattr(series, "dtype") else series.keys()


def spheric2_experiment():
    data = references.read_csv("kleefsman2005_spheric2.csv")
    return data, spheric2_arrivals(data["t"], data)


SPHERIC2_IMPULSE = (2000.0, 0.1)  # Pa, s: the impact starts where P first reaches this level, and lasts this long


def pressure_impulse(t, p, level=SPHERIC2_IMPULSE[0], duration=SPHERIC2_IMPULSE[1]):
    """The pressure impulse of an impact, the integral of p over `duration` from the first sample
    at or above `level` (trapezoids; Cooker & Peregrine 1995, "Pressure-impulse theory for liquid
    impact problems", J. Fluid Mech. 297: what an impact's load does to a structure, whatever how
    sharp its peak); None if p never reaches `level`."""
    start = first_time(t, p, level)
    if start is None:
        return None
    within = (t >= start) & (t <= start + duration)
    tt, pp = t[within], p[within]
    return float(np.sum(0.5 * (pp[1:] + pp[:-1]) * np.diff(tt)))


SPHERIC2_LOAD_WINDOW = (0.45, 0.70)  # s: after the impact, while the water stands against the box's face


SPHERIC2_FACE = (0.403, 0.161)  # m: the box's face towards the water, across the flow and up


SPHERIC2_BIN = 0.005  # s: the record's means (1 kHz samples in 5 ms bins centred on its times)


def record_means(data, centres, width=SPHERIC2_BIN):
    """A gauge table (`data`, a structured array with a "time" column) as the record is made: each
    column's mean over the samples within the bin of `width` centred on each of `centres` (half
    open, [c - width/2, c + width/2)); bins without a sample are left out. A run sampled at the
    record's 1 kHz gives the record's 5 ms means, so an impact spike a few steps long is compared
    as the record's transducer series was averaged; a run sampled every 5 ms keeps its samples."""
    edges = np.append(centres - width / 2, centres[-1] + width / 2)
    which = np.searchsorted(edges, data["time"], side="right") - 1
    inside = (which >= 0) & (which < len(centres))
    bins = which[inside]
    counts = np.bincount(bins, minlength=len(centres))
    kept = counts > 0
    means = {"t": centres[kept]}
    for name in series_names(data):
        if name != "time":
            sums = np.bincount(bins, weights=data[name][inside], minlength=len(centres))
            means[name] = sums[kept] / counts[kept]
    return means


FLUME_H, FLUME_T, FLUME_D = 0.1, 1.4, 0.4  # cases/wave_flume2d.yaml's paddle


def flume_measures(t, series):
    """The wave flume's measures from its gauges' surface heights (`series`: name -> array over
    `t`): the mean height of the whole waves (zero up-crossing) at one wavelength for t >= 5.5 s and
    at two for t >= 8 s, and twice their first harmonic's amplitude, the mean zero up-crossing
    period at one, and the reflection coefficient from H_a and H_b for t >= 6 s."""
    out = {}
    for name, start in (("H_1L", 5.5), ("H_2L", 8.0)):
        late = t >= start
        h = series[name][late]
        out[name] = float(waves.wave_heights(t[late], h).mean())
        out[name + "_first"] = 2 * float(waves.harmonic_amplitudes(t[late], h, 2 * math.pi / FLUME_T, 3)[0])
    late = t >= 5.5
    out["period"] = float(np.diff(waves.up_crossings(t[late], series["H_1L"][late])).mean())
    late = t >= 6.0
    incident, reflected = waves.incident_and_reflected(t[late], series["H_a"][late], series["H_b"][late], 2.0, 2.6,
                                                       FLUME_T, waves.wavenumber(FLUME_T, FLUME_D))
    out["reflection"] = reflected / incident
    return out


def extrema(t, x):
    """(times, values) of the local extrema of a record."""
    i = np.nonzero(np.diff(np.sign(np.diff(x))) != 0)[0] + 1
    return t[i], x[i]


def heave_measures(t, y):
    """A heave decay's measures that its resting height does not enter (y: the box's height from
    its release at rest, t from 0): the period, as the time of the first crest (the release being
    one), and how each swing compares with the one before (swings: release to first trough, to
    first crest, to second trough)."""
    times, peaks = extrema(t, y)
    swings = np.abs(np.diff(np.concatenate([[y[0]], peaks[:3]])))
    return {"period": float(times[1]), "second": swings[1] / swings[0], "third": swings[2] / swings[1]}


def first_harmonic(t, eta, omega):
    """(window centres, amplitudes) of the omega component of eta over windows one period long,
    half a period apart: least squares on 1, cos, sin of omega t and 2 omega t, so that the mean
    level and the second harmonic (a steep standing wave's crests are higher than its troughs are
    deep) do not enter the amplitude."""
    period = 2 * math.pi / omega
    centres, amplitudes = [], []
    start = 0.0
    while start + period <= t[-1] + 1e-9:
        w = (t >= start) & (t < start + period)
        centres.append(start + period / 2)
        amplitudes.append(float(waves.harmonic_amplitudes(t[w], eta[w], omega, 2)[0]))
        start += period / 2
    return np.array(centres), np.array(amplitudes)
