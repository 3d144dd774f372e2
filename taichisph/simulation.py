"""The step loop: NL -> PI -> SU every step, observers (gauges, VTK, HDF5, frames) at output times.

The stages receive the state and return nothing but dt; PI is handed to the integrator as the
`evaluate` callable, the seam where a multi-process run refreshes its halo before each PI.
"""
from __future__ import annotations

import logging
import math
import os
import sys
import time as wallclock
from contextlib import contextmanager

import numpy as np

from . import __version__, backend
from .gauges import Probes, Readings, make_gauges
from .geometry import build_particles, still_water_height
from .output.frames import FrameWriter
from .output.hdf5 import HDF5Writer
from .output.table import GaugeTable
from .output.vtk import VTKWriter
from .sph.cells import CellGrid
from .sph.forces import Interaction
from .sph.integrate import UnstableRun, make_integrator
from .sph.params import grid_bounds, params_from_case
from .state import ParticleState

log = logging.getLogger("taichisph")
STAGES = ("NL", "PI", "SU", "output")


class StageTimers:
    """Wall time per stage; synchronises the device at each stage boundary so times are honest.
    A stage timed inside another (PI inside SU) is taken out of the outer one."""

    def __init__(self, sync):
        self.sync = sync
        self.seconds = dict.fromkeys(STAGES, 0.0)
        self._inner = []  # time spent in nested stages, one entry per open stage

    @contextmanager
    def __call__(self, stage):
        start = wallclock.perf_counter()
        self._inner.append(0.0)
        try:
            yield
        finally:
            self.sync()
            elapsed = wallclock.perf_counter() - start
            self.seconds[stage] += elapsed - self._inner.pop()
            if self._inner:
                self._inner[-1] += elapsed

    def report(self, steps, n_particles):
        total = sum(self.seconds.values()) or 1e-12
        parts = ", ".join(f"{k} {v:.2f} s ({100 * v / total:.1f} %)" for k, v in self.seconds.items())
        rate = steps * n_particles / max(total - self.seconds["output"], 1e-12)
        return f"time per stage: {parts}; {rate:,.0f} particle-steps/s"


class Simulation:
    """A case ready to run. Builds the particles, the Taichi runtime and every stage at once."""

    def __init__(self, case, outputs=True):
        import taichi as ti

        self.case = case
        self.arch, self.real, self.threads = backend.init(case.solver.arch, case.solver.threads,
                                                          case.solver.precision)
        self.params = params_from_case(case)
        particles = build_particles(case)
        self.n_initial = particles.n
        self.state = ParticleState(particles, self.real)
        self.integrator = make_integrator(case, self.state, self.params)
        lo, ncell = grid_bounds(case, particles.pos, self.params.cell_size)
        self.grid_lo, self.grid_hi = lo, lo + ncell * self.params.cell_size
        self.grid = CellGrid(self.state, self.params, lo, ncell)
        self.forces = Interaction(self.state, self.grid, self.params)
        self.gauges, points = make_gauges(case)
        self.probes = Probes(self.state, self.grid, self.forces, points)
        self.timers = StageTimers(ti.sync)
        self.time, self.steps, self.dt = 0.0, 0, float("nan")
        self.outputs = outputs
        self.view_lo = np.minimum(case.domain.min, particles.pos.min(axis=0) - case.dp / 2)
        self.view_hi = np.maximum(case.domain.max, particles.pos.max(axis=0) + case.dp / 2)
        self.writers = self._make_writers() if outputs else []
        self.table = (GaugeTable(case.output.dir, [c for g in self.gauges for c in g.columns])
                      if outputs and self.gauges else None)
        self.n_outputs = 0
        self.last_output_time = -math.inf
        self.next_output = 0.0
        self.next_gauge = 0.0
        self.grid.update()
        log.info("%s: %d particles (%d fluid, %d boundary), dim %d, dp %g, h %.4g, c0 %.4g m/s, "
                 "arch %s, threads %d, %s", case.name, particles.n, particles.n_fluid,
                 particles.n - particles.n_fluid, case.dim, case.dp, self.params.h, self.params.c0,
                 self.arch, self.threads, case.solver.precision)

    # ------------------------------------------------------------------ public
    @property
    def excluded(self):
        return int(self.integrator.n_excluded[None])

    def particles(self):
        """Live particles (excluded ones left out), ordered by id: pos, vel, rho, press, mass,
        kind (0 fluid, 1 boundary), id, body, as numpy arrays."""
        snap = self.state.snapshot()
        snap["press"] = self.params.pressure(snap["rho"])
        return snap

    def step(self):
        with self.timers("NL"):
            self.grid.update()
        with self.timers("SU"):
            dt = self.integrator.step(self._evaluate, self.forces.stats)
        self.time += dt
        self.steps += 1
        self.dt = dt
        return dt

    def run(self, until=None):
        """Advance to `until` (default the case's time.end), writing outputs and gauges."""
        until = self.case.time.end if until is None else until
        file_log = self._open_log() if self.outputs else None
        progress = Progress(self, until)
        try:
            if self.steps == 0:
                self._start_outputs()
                self._observe()
            while self.time < until - 1e-12:
                self.step()
                if self.time >= self.next_output - 1e-12 or self.time >= self.next_gauge - 1e-12:
                    self._observe()
                progress.maybe_print()
            if self.time > self.last_output_time + 1e-12:
                self._observe(force_output=True)
            progress.done()
            log.info(self.timers.report(self.steps, self.state.counts()[0]))
        finally:
            if file_log is not None:
                log.removeHandler(file_log)
                file_log.close()
        return self

    def boundary_forces(self):
        """{body index: net force (dim,)} that the fluid exerts on each boundary body now."""
        self.forces.boundary_forces()
        n_live, n_fluid = self.state.counts()
        acc = self.state.acc.to_numpy()[n_fluid:n_live]
        mass = self.state.mass.to_numpy()[n_fluid:n_live]
        body = self.state.body.to_numpy()[n_fluid:n_live]
        force = acc * mass[:, None]
        return {int(b): force[body == b].sum(axis=0) for b in np.unique(body)}

    def gauge_values(self):
        """{column: value} of every gauge now (the neighbour list must be current)."""
        readings = Readings(self)
        values = {}
        for g in self.gauges:
            values.update(zip(g.columns, g.values(readings)))
        return values

    # ------------------------------------------------------------------ internals
    def _evaluate(self):
        with self.timers("PI"):
            self.forces.compute()

    def _make_writers(self):
        case, out = self.case, self.case.output
        os.makedirs(out.dir, exist_ok=True)
        writers = []
        if out.vtk:
            writers.append(VTKWriter(out.dir, case.name))
        if out.hdf5:
            writers.append(HDF5Writer(out.dir, case.name, case.raw, __version__))
        if out.frames:
            g = math.sqrt(sum(x * x for x in case.physics.gravity))
            scale = math.sqrt(2 * g * still_water_height(case)) if g > 0 else 1.0
            writers.append(FrameWriter(out.dir, case.name, self.view_lo, self.view_hi, case.dim,
                                       case.dp, scale, out.frame_width))
        return writers

    def _start_outputs(self):
        for w in self.writers:
            w.start()
        if self.table:
            self.table.start()

    def _observe(self, force_output=False):
        with self.timers("output"):
            self.grid.update()  # current neighbours for probes; removes newly excluded particles
            self._check_boundary()
            t = self.time
            if self.table and (t >= self.next_gauge - 1e-12 or force_output):
                values = self.gauge_values()
                self.table.write(t, [values[c] for c in self.table.columns])
                self.next_gauge = _next_multiple(t, self.case.time.gauge_every)
            if t >= self.next_output - 1e-12 or force_output:
                if self.writers:
                    snap = self.particles()
                    for w in self.writers:
                        w.write(snap, t, self.n_outputs)
                self.n_outputs += 1
                self.last_output_time = t
                self.next_output = _next_multiple(t, self.case.time.output_every)

    def _check_boundary(self):
        lost = int(self.integrator.n_boundary_lost[None])
        n_live, n_fluid = self.state.counts()
        if lost or n_live - n_fluid != self.state.n_boundary0:
            raise UnstableRun(f"boundary particles lost at t = {self.time:.6g} s, step {self.steps} "
                              f"({lost} non-finite densities, {self.state.n_boundary0 - (n_live - n_fluid)}"
                              " removed)")

    def _open_log(self):
        handler = logging.FileHandler(os.path.join(self.case.output.dir, "run.log"), mode="a")
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s"))
        log.addHandler(handler)
        if log.level == logging.NOTSET or log.level > logging.INFO:
            log.setLevel(logging.INFO)
        return handler


def _next_multiple(t, every):
    return (math.floor(t / every + 1e-9) + 1) * every


class Progress:
    """The terminal line: simulated time, dt, steps/s, ETA, every `output.progress_every` seconds."""

    def __init__(self, sim, until):
        self.sim, self.until = sim, until
        self.every = sim.case.output.progress_every
        self.t0 = wallclock.perf_counter()
        self.last = self.t0
        self.sim_t0, self.steps0 = sim.time, sim.steps

    def maybe_print(self):
        now = wallclock.perf_counter()
        if self.every and now - self.last >= self.every:
            self.last = now
            self._print(now)

    def _print(self, now):
        sim = self.sim
        elapsed = max(now - self.t0, 1e-9)
        rate = (sim.steps - self.steps0) / elapsed
        done = (sim.time - self.sim_t0) / max(self.until - self.sim_t0, 1e-300)
        eta = elapsed * (1 - done) / done if done > 0 else float("inf")
        line = (f"t = {sim.time:.4f} / {self.until:g} s  dt = {sim.dt:.3e} s  step {sim.steps}  "
                f"{rate:.0f} steps/s  excluded {sim.excluded}  ETA {_hms(eta)}")
        print(line, file=sys.stdout, flush=True)

    def done(self):
        if self.every:
            self._print(wallclock.perf_counter())


def _hms(seconds):
    if not math.isfinite(seconds):
        return "--:--:--"
    s = int(seconds)
    return f"{s // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d}"
