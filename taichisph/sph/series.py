"""A time series on the device: linear interpolation in a table of (time, values), held at its
first and last rows (a motion's table, bodies/motion.py; an inlet's speed, sph/open_boundary.py)."""
import numpy as np
import taichi as ti


@ti.data_oriented
class Series:
    def __init__(self, times, values):
        """`times` (n,) increasing, `values` (n, columns), in f64."""
        values = np.asarray(values, dtype=np.float64)
        self.n = len(times)
        self.times = ti.field(ti.f64, self.n)
        self.times.from_numpy(np.asarray(times, dtype=np.float64))
        self.values = ti.Vector.field(values.shape[1], ti.f64, self.n)
        self.values.from_numpy(values)

    @ti.func
    def at(self, t):
        """(value, slope) at time t: the row interval that holds t found by bisection."""
        lo, hi = 0, self.n - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.times[mid] <= t:
                lo = mid
            else:
                hi = mid
        span = self.times[hi] - self.times[lo]
        w = ti.min(ti.max((t - self.times[lo]) / span, 0.0), 1.0)
        value = self.values[lo] * (1.0 - w) + self.values[hi] * w
        slope = (self.values[hi] - self.values[lo]) / span
        return value, slope
