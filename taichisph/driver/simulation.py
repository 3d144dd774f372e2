"""The driver of a run: the step loop with its events (outputs, gauges, health checks,
checkpoints, signals) around the steps that driver/solver.py makes.

`Simulation.run` advances in batches of steps that end at the next event, reading nothing back
from the device in between; at an output time the gauges are read and the writers (VTK, HDF5,
frames, the gauge table) get one snapshot. On several ranks every rank runs the same loop; the
reductions are global, each rank writes its own particles' parts of the VTK and HDF5 outputs and
of the checkpoints, and rank 0 writes the files that join them, the gauge tables and the frames
(an image of all particles, gathered).
"""
from __future__ import annotations

import errno
import json
import logging
import math
import os
import signal
import sys
import threading
import time as wallclock
from contextlib import contextmanager

import numpy as np

from .. import __version__
from ..bodies import report as body_report
from ..geometry.particles import still_water_height
from ..geometry.roles import moves
from ..output import atomic_path, checkpoint, remove_partials
from ..output.frames import FrameField, FrameWriter
from ..output.hdf5 import HDF5Writer
from ..output.table import GaugeTable
from ..output.vtk import VTKWriter
from .solver import Solver
from ..sph.integrate import UnstableRun

log = logging.getLogger("taichisph")
HEALTH_EVERY = 50  # steps between checks of boundary failures and the excluded count


class Simulation(Solver):
    """A case ready to run: the solver's particles and stages, and the run's outputs."""

    def __init__(self, case, outputs=True, resume=False, overwrite=False):
        """`resume`: continue from the newest valid checkpoint in the output folder. `overwrite`:
        write into an output folder that holds another case's results."""
        super().__init__(case)
        self.outputs = outputs
        self.writes = outputs and self.rank == 0  # rank 0 writes the run's tables, indices and frames
        self.frame_field = FrameField(case.output.frame_field, case.dim, case.physics.gravity,
                                      still_water_height(case), case.physics.rho0, case.output.frame_range)
        self.writers = self._make_writers() if outputs else []  # of this rank's particles
        self.gathers_frames = outputs and case.output.frames  # on every rank: rank 0 draws them all
        self.frame_writer = self._make_frame_writer() if self.writes and self.gathers_frames else None
        self.table = (GaugeTable(case.output.dir, [c for g in self.gauges for c in g.columns])
                      if self.writes and self.gauges else None)
        wanted = (case.output.bodies if case.output.bodies is not None
                  else self.motions.active or self.floating.active)
        self.track_bodies = bool(wanted and self.body_names)  # bodies.csv rows at gauge times
        self.body_table = (GaugeTable(case.output.dir, body_report.columns(case), "bodies.csv")
                           if self.writes and self.track_bodies else None)
        self.output_times = []      # simulated times of the outputs written so far
        self.outputs_started = False  # the writers have begun their files (or resumed them)
        self.next_output = 0.0
        self.next_gauge = 0.0
        self.last_gauge_row = -math.inf
        self.fingerprint = checkpoint.case_fingerprint(case)
        self.checkpoint_every = case.output.checkpoint_every
        self.last_checkpoint = wallclock.perf_counter()
        self._signal = None
        if outputs:
            self._claim_output_dir(overwrite or resume)
        if resume:
            self._resume()
        self.update_neighbours(step=False, force=True)
        log.info("%s: %d particles (%d fluid, %d boundary), dim %d, dp %g, h %.4g, c0 %.4g m/s, "
                 "arch %s, threads %d, %s%s", case.name, self.n_initial, self.n_fluid0,
                 self.n_initial - self.n_fluid0, case.dim, case.dp, self.params.h, self.params.c0,
                 self.arch, self.threads, case.solver.precision, self.domain.describe())

    def _steps_before_event(self, until):
        """Steps that certainly end before the next output, gauge or `until` (none is longer than
        the integrator's dt_cap) and at or before the next health check: 1 near an event."""
        next_event = min(until, self.next_output, self.next_gauge)
        fit = int((next_event - self.time) / (self.integrator.dt_cap * (1 + 1e-6)))
        return max(1, min(fit, HEALTH_EVERY - self.steps % HEALTH_EVERY))

    def run(self, until=None):
        """Advance to `until` (default the case's time.end), writing outputs, gauges and
        checkpoints. SIGINT or SIGTERM: finish the step, write a checkpoint, raise RunInterrupted."""
        until = self.case.time.end if until is None else until
        file_log = self._open_log() if self.writes else None
        progress = Progress(self, until)
        try:
            with self._signals_caught():
                if not self.outputs_started:  # the first run(), after any advance()
                    self._start_outputs()
                    self._observe()
                while self.time < until - 1e-12:
                    self.advance(self._steps_before_event(until))
                    if self.time >= self.next_output - 1e-12 or self.time >= self.next_gauge - 1e-12:
                        self._observe()
                    elif self.steps % HEALTH_EVERY == 0:
                        self.check_health()
                    progress.maybe_print()
                    stop, save = self._signal is not None, bool(
                        self.checkpoint_every
                        and wallclock.perf_counter() - self.last_checkpoint >= self.checkpoint_every)
                    # any rank's signal stops all; rank 0's clock saves
                    stop, save = self.domain.agree(stop, save)
                    if stop:
                        raise RunInterrupted(self._signal or signal.SIGTERM, self.write_checkpoint(), self.time)
                    if save:
                        self.write_checkpoint()
                if not self.output_times or self.time > self.output_times[-1] + 1e-12:
                    self._observe(force_output=True)
                if self.outputs:
                    self.write_checkpoint()  # the end state, to extend the run later (--resume)
            progress.done()
            log.info(self.timers.report(self.n_initial))
            for line in self.domain.gather_reports(self.steps):
                log.info(line)
            if self.writes:
                self.domain.write_balance_table(self.case.output.dir)
        except OSError as err:
            if err.errno != errno.ENOSPC:
                raise
            raise DiskFull(f"disk full while writing outputs at t = {self.time:.6g} s, step {self.steps} "
                           f"({err.filename or err}); every file written so far is complete "
                           "(written atomically); free space and continue with --resume") from err
        except UnstableRun as err:
            if self.rank == 0:
                log.error("unstable: %s", err)
            if self.outputs:  # leave the state for diagnosis
                self._record(force_output=True)
                log.error("final output at t = %.6g s and checkpoint %s written for diagnosis",
                          self.time, self.write_checkpoint())
            raise
        finally:
            if file_log is not None:
                log.removeHandler(file_log)
                file_log.close()
        return self

    def write_checkpoint(self):
        """Save the full state (atomically; the newest two are kept); returns the file's path.
        Each rank writes its own particles (output/checkpoint.py)."""
        self.update_neighbours(step=False, force=True)  # drops excluded particles; sorted state
        bookkeeping = dict(
            time=np.float64(self.time), steps=np.int64(self.steps),
            step_count=np.int64(self.integrator.step_count),
            excluded=np.int64(self.domain.sum(int(self.integrator.n_excluded[None]))),
            output_times=np.asarray(self.output_times, dtype=np.float64),
            next_output=np.float64(self.next_output), next_gauge=np.float64(self.next_gauge),
            **self.floating.save(), **self.domain.sharing())
        path = checkpoint.write(self.case.output.dir, self.fingerprint, self.state.save(), bookkeeping,
                                self.steps, self.domain)
        self.last_checkpoint = wallclock.perf_counter()
        if self.rank == 0:
            log.info("checkpoint at t = %.6g s, step %d: %s", self.time, self.steps, path)
        return path

    def _make_writers(self):
        """The writers to which each rank gives its own particles."""
        case, out = self.case, self.case.output
        os.makedirs(out.dir, exist_ok=True)
        writers = []
        if out.vtk:
            writers.append(VTKWriter(out.dir, case.name, self.domain))
        if out.hdf5:
            writers.append(HDF5Writer(out.dir, case.name, case.raw, __version__, self.domain))
        return writers

    def _make_frame_writer(self):
        case, out = self.case, self.case.output
        return FrameWriter(out.dir, case.name, self.view_lo, self.view_hi, case.dim, case.dp, self.frame_field,
                           out.frame_width, depth_range=(case.domain.min[1], case.domain.max[1]),
                           moving=[k for k, b in enumerate(case.geometry) if moves(b)])

    def _all_writers(self):
        return self.writers + ([self.frame_writer] if self.frame_writer else [])

    def _resume(self):
        path, arrays = checkpoint.newest_valid(self.case.output.dir, self.fingerprint, self.state.saved_keys,
                                               chosen=None if self.domain.size == 1 else self.domain.owns,
                                               adopt=self.domain.adopt_sharing)
        self.state.load(arrays)
        self.floating.load(arrays)
        self.time, self.steps = float(arrays["time"]), int(arrays["steps"])
        self.integrator.clock[None] = self.time
        self.integrator.step_count = int(arrays["step_count"])
        self.integrator.n_excluded[None] = self.domain.resume_excluded(int(arrays["excluded"]))
        self.output_times = [float(t) for t in arrays["output_times"]]
        self.domain.resume_balance_table(self.case.output.dir, self.steps)
        self.next_output, self.next_gauge = float(arrays["next_output"]), float(arrays["next_gauge"])
        for w in self._all_writers():
            w.resume(len(self.output_times), self.output_times)
        if self.writes:
            for table in (self.table, self.body_table):
                if table:
                    table.resume(self.time)
        self.outputs_started = True
        log.info("resumed from %s at t = %.6g s, step %d", path, self.time, self.steps)

    def _claim_output_dir(self, allow_other):
        """Refuse to mix this case's results with another case's in one folder (unless asked);
        rank 0 decides for all ranks."""
        refusal = None
        if self.rank == 0:
            try:
                self._claim_output_dir_here(allow_other)
            except OutputDirInUse as err:
                refusal = str(err)
        refusal = self.domain.bcast(refusal)
        if refusal:
            raise OutputDirInUse(refusal)

    def _claim_output_dir_here(self, allow_other):
        remove_partials(self.case.output.dir)  # what a killed run's interrupted writes left
        marker = os.path.join(self.case.output.dir, "run.json")
        if os.path.exists(marker) and not allow_other:
            with open(marker) as f:
                other = json.load(f)
            if other.get("fingerprint") != self.fingerprint:
                raise OutputDirInUse(f"output.dir {self.case.output.dir!r} holds results of case "
                                     f"{other.get('case')!r} (another case or resolution); choose "
                                     "another output.dir, or overwrite them with --overwrite")
        with atomic_path(marker) as tmp:
            with open(tmp, "w") as f:
                json.dump({"case": self.case.name, "fingerprint": self.fingerprint,
                           "source": self.case.source, "version": __version__}, f)

    @contextmanager
    def _signals_caught(self):
        """SIGINT/SIGTERM set a flag the step loop reads (main thread only; elsewhere, no-op)."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}

        def handler(signum, frame):
            self._signal = signum

        for sig in previous:
            signal.signal(sig, handler)
        try:
            yield
        finally:
            for sig, old in previous.items():
                signal.signal(sig, old)

    def _start_outputs(self):
        if self.writes:
            checkpoint.clear(self.case.output.dir)
        for w in self._all_writers():
            w.start()
        for table in (self.table, self.body_table):
            if table:
                table.start()
        self.outputs_started = True

    def _observe(self, force_output=False):
        with self.timers("output"):
            self.update_neighbours(step=False)  # current cells for probes; drops excluded particles
            self.check_health()
            self._record(force_output)

    def _record(self, force_output):
        t = self.time
        gauge_due = t >= self.next_gauge - 1e-12 or (force_output and t > self.last_gauge_row + 1e-12)
        if self.outputs and (self.gauges or self.track_bodies) and gauge_due:
            report = self.bodies() if self.track_bodies else None  # on every rank: the sums are global
            values = self.gauge_values(report)  # force gauges read the report's forces
            if self.table:
                self.table.write(t, [values[c] for c in self.table.columns])
            if self.body_table:
                self.body_table.write(t, body_report.row(self.case, report))
            self.next_gauge = _next_multiple(t, self.case.time.gauge_every)
            self.last_gauge_row = t  # a forced output at this time writes no second row
        if t >= self.next_output - 1e-12 or force_output:
            if self.writers or self.gathers_frames:  # the same on every rank
                own = self.own_particles(vorticity=self.gathers_frames and self.frame_field.needs_vorticity)
                for w in self.writers:
                    w.write(own, t, len(self.output_times))
                if self.gathers_frames:
                    snap = self.domain.gather_snapshot(own)
                    if self.frame_writer:
                        self.frame_writer.write(snap, t, len(self.output_times))
            self.output_times.append(t)
            self.next_output = _next_multiple(t, self.case.time.output_every)

    def _open_log(self):
        handler = logging.FileHandler(os.path.join(self.case.output.dir, "run.log"), mode="a")
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s"))
        log.addHandler(handler)
        if log.level == logging.NOTSET or log.level > logging.INFO:
            log.setLevel(logging.INFO)
        return handler


class RunInterrupted(RuntimeError):
    """A run stopped by SIGINT or SIGTERM after writing a checkpoint."""

    def __init__(self, signum, checkpoint_path, time):
        self.signum, self.checkpoint_path = signum, checkpoint_path
        name = signal.Signals(signum).name
        super().__init__(f"{name} at t = {time:.6g} s; checkpoint written to {checkpoint_path}; "
                         "continue with --resume")


class DiskFull(RuntimeError):
    """The disk filled up; the run stopped with its complete files in place."""


class OutputDirInUse(RuntimeError):
    """The output folder holds another case's results."""


def _next_multiple(t, every):
    return (math.floor(t / every + 1e-9) + 1) * every


class Progress:
    """The terminal line: simulated time, dt, steps/s, ETA, every `output.progress_every` seconds."""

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
