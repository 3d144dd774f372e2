"""An absorbing piston's loop between steps: measure the surface in front of the paddle, hand
the level to its control law (bodies/absorption.py), set the paddle's correction on the device.

The level is a height gauge's (measure/gauges.py: the fluid fraction sum V W along a vertical
line, crossing 0.5) on a line of its own, summed over ranks like the gauges', so every rank
computes the same correction.
"""
from __future__ import annotations

import numpy as np

from ..bodies.absorption import PistonAbsorber
from ..geometry.particles import smoothing_length
from ..measure.gauges import Probes, surface_height, vertical_line
from .observers import EPS, next_multiple, steps_that_fit


class PaddleAbsorption:
    """The case's absorbing piston, if it has one (`active`), and when its next update is due."""

    def __init__(self, solver):
        self.solver = solver
        found = [(k, m) for k, b in enumerate(solver.case.geometry) for m in (b.motion or []) if m.absorb]
        self.active = bool(found)
        if not self.active:
            return
        case = solver.case
        index, motion = found[0]
        shape = case.geometry[index].shape
        self.law = PistonAbsorber(motion, shape.max[0], smoothing_length(case))
        self.segment = next(seg for body in solver.motions.bodies if body.index == index
                            for seg in body.segments if getattr(seg, "absorbs", False))
        at = [self.law.line_at] + [0.5 * (shape.min[1] + shape.max[1])] * (case.dim == 3)
        self.z, points = vertical_line(case, at, case.domain.min[case.dim - 1])
        self.probes = Probes(solver.state, solver.forces, points, np.zeros_like(points))
        self.next_time = 0.0

    def steps_before(self, t, dt_cap):
        """Steps that certainly end before the next update (1 near it)."""
        return max(1, steps_that_fit(t, self.next_time, dt_cap))

    def due(self, t):
        return self.active and t >= self.next_time - EPS

    def update(self):
        """A new correction from the water now (the neighbour list brought up to date first)."""
        solver = self.solver
        solver.update_neighbours(step=False)
        fraction = solver.probe_sums(self.probes)[0]
        self.segment.correct(*self.law.update(solver.time, surface_height(self.z, fraction)), solver.time)
        self.next_time = next_multiple(solver.time, self.law.every)

    def save(self):
        return {**self.law.save(), "absorber_next": np.float64(self.next_time)} if self.active else {}

    def load(self, arrays):
        if self.active:
            self.law.load(arrays)
            self.next_time = float(arrays["absorber_next"])
            self.segment.correct(self.law.displacement, self.law.velocity, self.law.since)
