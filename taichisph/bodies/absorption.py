"""Active wave absorption at a piston wavemaker: the paddle's velocity corrected from the water
it meets (Schäffer & Klopman 2000, "Review of multidirectional active wave absorption methods",
Journal of Waterway, Port, Coastal and Ocean Engineering 126; in the time-domain form of Altomare
et al. 2017, "Long-crested wave generation and absorption for SPH-based DualSPHysics model",
Coastal Engineering 127).

A wave coming back at the paddle (reflected by the far end or a structure) is the elevation
measured in front of the paddle less the wave the paddle means to make there:

    eta_r(t) = eta_m(x_m, t) - eta_t(x_m, t),

eta_t the target there, r(t) a cos(theta) + r(t)^2 a_2 cos(2 theta), theta = omega t + phase - k x_m,
a = H/2, a_2 Stokes' bound second harmonic of it (theory/waves.py; a steep wave carries it, and
an absorber that took it for a returning wave would make a free second harmonic of its own), r(t)
the ramp of bodies/motion.py's Wavemaker, x_m the measuring line's distance from the paddle's rest
face.
A paddle moving at U makes a progressive wave of elevation U / G, G = omega / (H/S)(k) (linear
wavemaker theory, theory/waves.py; sqrt(g/d) in shallow water, Altomare et al.'s gain), so it
lets the returning wave through, instead of reflecting it, by moving at

    U_c(t) = -G eta_r(t - x_m / c) - X_c(t) / tau.

The returning wave passes the line x_m / c (c its phase speed) before it reaches the paddle; the
correction uses eta_r from that long ago, interpolated in its recorded history. eta_r is counted
from its own mean over the last period, which a wave of the paddle's period or its harmonics
leaves alone: a steady offset (the measuring line's own from the true surface, the mean level
that the waves set up in front of the paddle) would otherwise move the paddle at a steady
velocity and walk it away. X_c, the correction's displacement, also relaxes to zero over
tau = DRIFT_PERIODS periods (at the wave's frequency that changes U_c by 1 / (omega tau)^2 / 2,
1e-3).

The correction is updated every 1/UPDATES_PER_PERIOD of a period (`every`; the driver calls
`update` at the end of the first step past each update time) and held in between: the paddle then sits at
X(t) = X_law(t) + X_c(t0) + U_c (t - t0), t0 the last update, and moves at X_law'(t) + U_c.
Everything here is host-side numpy from one measured number per update, the same on every rank.
"""
import math

import numpy as np

from ..theory import waves

UPDATES_PER_PERIOD = 40
DRIFT_PERIODS = 4.0
LINE_CLEARANCE = 2.0  # in h: the measuring line's distance in front of the paddle's farthest reach


class PistonAbsorber:
    """The absorbing correction of one piston (its motion spec `motion`), measured on a vertical
    line `line_x` [m] in front of the paddle's rest face (at x = `face`, so at x = `line_at`); `h`
    the smoothing length."""

    def __init__(self, motion, face, h):
        self.period, self.height = motion.period, motion.wave_height
        self.omega = 2 * math.pi / motion.period
        self.bound = waves.bound_second_harmonic(0.5 * motion.wave_height, motion.period, motion.depth)
        self.k = waves.wavenumber(motion.period, motion.depth)
        ratio = waves.height_over_stroke(self.k, motion.depth)
        self.gain = self.omega / ratio
        self.start, self.phase = float(motion.start), float(motion.phase)
        self.ramp_time = motion.ramp * motion.period
        self.line_x = 0.5 * motion.wave_height / ratio + LINE_CLEARANCE * h  # half the stroke ahead, then 2h
        self.line_at = face + self.line_x  # its x [m]
        self.delay = self.line_x * self.k / self.omega
        self.every = motion.period / UPDATES_PER_PERIOD
        self.tau = DRIFT_PERIODS * motion.period
        keep = UPDATES_PER_PERIOD + int(math.ceil(self.delay / self.every)) + 3  # a period and the delay
        self.history = np.full((keep, 3), np.nan)  # (time, level - target, eta_r), oldest first
        self.displacement, self.velocity, self.since = 0.0, 0.0, 0.0  # X_c(t0), U_c, t0

    def target(self, t):
        """eta_t at the measuring line at time t."""
        tau = t - self.start
        if tau <= 0:
            return 0.0
        ramp = 0.5 * (1.0 - math.cos(math.pi * tau / self.ramp_time)) if tau < self.ramp_time else 1.0
        theta = self.omega * tau + self.phase - self.k * self.line_x
        return ramp * 0.5 * self.height * math.cos(theta) + ramp * ramp * self.bound * math.cos(2 * theta)

    def update(self, t, level):
        """A new correction at time t from the surface `level` [m] measured on the line (from any
        datum); returns (X_c(t), U_c) for the paddle (none before the piston's start)."""
        if t < self.start:
            return self.displacement, self.velocity
        self.history = np.roll(self.history, -1, axis=0)
        raw = level - self.target(t)
        self.history[-1] = (t, raw, np.nan)
        self.history[-1, 2] = raw - self.mean_over_last_period(t)
        self.displacement += self.velocity * (t - self.since)
        self.velocity = -self.gain * self.returning(t - self.delay) - self.displacement / self.tau
        self.since = t
        return self.displacement, self.velocity

    def mean_over_last_period(self, t):
        """The mean of level - target over (t - T, t] (trapezoids, its start interpolated; over
        what there is in the first period)."""
        known = ~np.isnan(self.history[:, 0])
        times, values = self.history[known, 0], self.history[known, 1]
        start = t - self.period
        if times[0] >= start:
            return float(values.mean())
        inside = times > start
        times, values = (np.concatenate([[start], times[inside]]),
                         np.concatenate([[np.interp(start, times, values)], values[inside]]))
        return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(times)) / self.period)

    def returning(self, t):
        """eta_r at time t, interpolated in the history (0 before it begins)."""
        times, values = self.history[:, 0], self.history[:, 2]
        known = ~np.isnan(times)
        if not known.any() or t < times[known][0]:
            return 0.0
        return float(np.interp(t, times[known], values[known]))

    def save(self):
        return {"absorber_state": np.array([self.displacement, self.velocity, self.since]),
                "absorber_history": self.history.copy()}

    def load(self, arrays):
        self.displacement, self.velocity, self.since = (float(v) for v in arrays["absorber_state"])
        self.history = np.array(arrays["absorber_history"], dtype=np.float64)
