"""What a run does around its steps, each part saying when it is next due:

- `GaugeLog`: the gauges (gauges.csv) and the bodies (bodies.csv) at every `time.gauge_every`;
- `Snapshots`: the particles (VTK, HDF5, PNG frames) at every `time.output_every`;
- `HealthCheck`: failed boundary particles, excluded fluid, floating bodies in the domain, every
  HEALTH_EVERY steps (and at every observation);
- `Checkpoints`: the full state every `output.checkpoint_every` seconds of wall time;
- `ProgressLine`: the terminal's progress line every `output.progress_every` seconds of wall time.

The driver (simulation.py) steps the solver to the nearest of their times, brings the neighbour
list up to date, and hands each its turn, the gauges first. Each keeps in a checkpoint what it
needs to carry on (`save`, `resume`), and starts its files on a run's first output (`start`).
Only rank 0 writes the tables and frames; every rank computes the gauges (their sums are global)
and writes its own particles' parts of VTK and HDF5.
"""
from __future__ import annotations

import math
import os
import sys
import time as wallclock

import numpy as np

from .. import __version__
from ..bodies import report as body_report
from ..geometry.particles import still_water_height
from ..geometry.roles import moves
from ..output import checkpoint
from ..output.frames import FrameField, FrameWriter
from ..output.hdf5 import HDF5Writer
from ..output.table import GaugeTable
from ..output.vtk import VTKWriter

EPS = 1e-12  # s: a time within this of an event's is at it
HEALTH_EVERY = 50  # steps between checks of boundary failures and the excluded count


def next_multiple(t, every):
    """The first multiple of `every` after t."""
    return (math.floor(t / every + 1e-9) + 1) * every


def steps_that_fit(t, event, dt_cap):
    """Steps that certainly end before `event` from t: none is longer than `dt_cap`."""
    return int((event - t) / (dt_cap * (1 + 1e-6)))


class GaugeLog:
    """gauges.csv and bodies.csv: a row at every gauge time (and at a forced output between them)."""

    def __init__(self, solver, outputs, writes):
        case = solver.case
        self.solver, self.every = solver, case.time.gauge_every
        wanted = (case.output.bodies if case.output.bodies is not None
                  else solver.motions.active or solver.floating.active)
        self.track_bodies = bool(wanted and solver.body_names)
        self.table = (GaugeTable(case.output.dir, [c for g in solver.gauges for c in g.columns])
                      if writes and solver.gauges else None)
        self.body_table = (GaugeTable(case.output.dir, body_report.columns(case), "bodies.csv")
                           if writes and self.track_bodies else None)
        self.records = outputs and bool(solver.gauges or self.track_bodies)
        self.next_time = 0.0 if self.records else math.inf
        self.last_row = -math.inf

    def start(self):
        for table in self._tables():
            table.start()

    def resume(self, arrays, time):
        if self.records:
            self.next_time = float(arrays["next_gauge"])
        for table in self._tables():
            table.resume(time)

    def save(self):
        return {"next_gauge": np.float64(self.next_time)}

    def observe(self, t, force):
        """A row now if a gauge time has come, or if an output is forced after the last row."""
        if not (self.records and (t >= self.next_time - EPS or (force and t > self.last_row + EPS))):
            return
        solver = self.solver
        report = solver.bodies() if self.track_bodies else None  # on every rank: the sums are global
        values = solver.gauge_values(report)  # force gauges read the report's forces
        if self.table:
            self.table.write(t, [values[c] for c in self.table.columns])
        if self.body_table:
            self.body_table.write(t, body_report.row(solver.case, report))
        self.next_time = next_multiple(t, self.every)
        self.last_row = t  # a forced output at this time writes no second row

    def _tables(self):
        return [t for t in (self.table, self.body_table) if t]


class Snapshots:
    """The particles at every output time: this rank's VTK and HDF5 parts, and rank 0's frames of
    all of them (gathered)."""

    def __init__(self, solver, outputs, writes):
        case, out = solver.case, solver.case.output
        self.solver, self.every = solver, case.time.output_every
        self.frame_field = FrameField(out.frame_field, case.dim, case.physics.gravity, still_water_height(case),
                                      case.physics.rho0, out.frame_range)
        self.writers = self._writers(solver) if outputs else []  # of this rank's particles
        self.gathers_frames = outputs and out.frames  # on every rank: rank 0 draws them all
        self.frame_writer = (FrameWriter(out.dir, case.name, solver.view_lo, solver.view_hi, case.dim, case.dp,
                                         self.frame_field, out.frame_width,
                                         depth_range=(case.domain.min[1], case.domain.max[1]),
                                         moving=[k for k, b in enumerate(case.geometry) if moves(b)])
                             if writes and self.gathers_frames else None)
        self.times = []  # simulated times of the outputs written so far
        self.next_time = 0.0

    @staticmethod
    def _writers(solver):
        case, out = solver.case, solver.case.output
        os.makedirs(out.dir, exist_ok=True)
        writers = []
        if out.vtk:
            writers.append(VTKWriter(out.dir, case.name, solver.domain))
        if out.hdf5:
            writers.append(HDF5Writer(out.dir, case.name, case.raw, __version__, solver.domain))
        return writers

    def _all(self):
        return self.writers + ([self.frame_writer] if self.frame_writer else [])

    def start(self):
        for w in self._all():
            w.start()

    def resume(self, arrays, time):
        self.times = [float(t) for t in arrays["output_times"]]
        self.next_time = float(arrays["next_output"])
        for w in self._all():
            w.resume(len(self.times), self.times)

    def save(self):
        return {"output_times": np.asarray(self.times, dtype=np.float64), "next_output": np.float64(self.next_time)}

    def pending(self, t):
        """Whether the state at t is not yet written (the run's end writes it)."""
        return not self.times or t > self.times[-1] + EPS

    def observe(self, t, force):
        if not (t >= self.next_time - EPS or force):
            return
        solver = self.solver
        if self.writers or self.gathers_frames:  # the same on every rank
            own = solver.own_particles(vorticity=self.gathers_frames and self.frame_field.needs_vorticity)
            for w in self.writers:
                w.write(own, t, len(self.times))
            if self.gathers_frames:
                snap = solver.domain.gather_snapshot(own)
                if self.frame_writer:
                    self.frame_writer.write(snap, t, len(self.times))
        self.times.append(t)
        self.next_time = next_multiple(t, self.every)


class HealthCheck:
    """The run's health every HEALTH_EVERY steps (Solver.check_health: UnstableRun if it fails)."""

    def __init__(self, solver):
        self.solver = solver

    def steps_to_next(self):
        return HEALTH_EVERY - self.solver.steps % HEALTH_EVERY

    def due(self):
        return self.solver.steps % HEALTH_EVERY == 0

    def observe(self):
        self.solver.check_health()


class Checkpoints:
    """A checkpoint every `output.checkpoint_every` seconds of wall time (0: only at the end and
    on a signal); `write` takes the observers' parts of it."""

    def __init__(self, solver, fingerprint, observers):
        self.solver, self.fingerprint, self.observers = solver, fingerprint, observers
        self.every = solver.case.output.checkpoint_every
        self.last = wallclock.perf_counter()

    def due(self):
        """By this rank's clock (the driver lets rank 0's decide for all)."""
        return bool(self.every and wallclock.perf_counter() - self.last >= self.every)

    def write(self):
        """Save the full state (atomically; the newest two are kept); returns the file's path. Each
        rank writes its own particles (output/checkpoint.py)."""
        solver = self.solver
        solver.update_neighbours(step=False, force=True)  # drops excluded particles; sorted state
        bookkeeping = dict(solver.bookkeeping(), **{k: v for o in self.observers for k, v in o.save().items()})
        path = checkpoint.write(solver.case.output.dir, self.fingerprint, solver.state.save(), bookkeeping,
                                solver.steps, solver.domain)
        self.last = wallclock.perf_counter()
        return path


class ProgressLine:
    """The terminal line: simulated time, dt, steps/s, ETA, every `output.progress_every` seconds of
    wall time over one run() (and once at its end), on rank 0."""

    def __init__(self, sim, until):
        self.sim, self.until = sim, until
        self.every = sim.case.output.progress_every if sim.rank == 0 else 0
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
