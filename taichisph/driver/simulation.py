"""The driver of a run: a Solver (driver/solver.py) and, around its steps, the parts that each
say when they are next due (driver/observers.py: the gauge log and the snapshots by simulated
time, the health check by steps, the checkpoints and the progress line by wall time), and the
signals.

`Simulation.run` advances in batches of steps that end at the next observer's time, reading
nothing back from the device in between; then the neighbour list is brought up to date and each
observer takes its turn (the gauges, then the writers of VTK, HDF5 and frames, from one
snapshot). On several ranks every rank runs the same loop; the
reductions are global, each rank writes its own particles' parts of the VTK and HDF5 outputs and
of the checkpoints, and rank 0 writes the files that join them, the gauge tables and the frames
(an image of all particles, gathered).
"""
from __future__ import annotations

import errno
import json
import logging
import os
import signal
import threading
from contextlib import contextmanager

from .. import __version__
from ..files import atomic_path, remove_partials
from ..output import checkpoint, plots
from ..sph.integrate import UnstableRun
from .observers import EPS, Checkpoints, GaugeLog, HealthCheck, ProgressLine, Snapshots, steps_that_fit
from .solver import Solver

log = logging.getLogger("taichisph")


class Simulation:
    """A case ready to run: the solver (its particles and stages; `solver`) and what the run does
    around its steps (driver/observers.py: the gauge log and the snapshots, the health check, the
    checkpoints), with the signals and the progress line of the step loop."""

    def __init__(self, case, outputs=True, resume=False, overwrite=False):
        """`resume`: continue from the newest valid checkpoint in the output folder. `overwrite`:
        write into an output folder that holds another case's results."""
        self.solver = solver = Solver(case)
        self.case, self.rank = case, solver.rank
        self.outputs = outputs
        self.writes = outputs and self.rank == 0  # rank 0 writes the run's tables, indices and frames
        self.gauge_log = GaugeLog(solver, outputs, self.writes)
        self.snapshots = Snapshots(solver, outputs, self.writes)
        self.observers = (self.gauge_log, self.snapshots)  # in the order they take their turn
        self.health = HealthCheck(solver)
        self.fingerprint = checkpoint.case_fingerprint(case)
        self.checkpoints = Checkpoints(solver, self.fingerprint, self.observers)
        self.outputs_started = False  # the observers have begun their files (or resumed them)
        self._signal = None
        if outputs:
            self._claim_output_dir(overwrite or resume)
        if resume:
            self._resume()
        solver.update_neighbours(step=False, force=True)
        log.info("%s: %d particles (%d fluid, %d boundary), dim %d, dp %g, h %.4g, c0 %.4g m/s, "
                 "arch %s, threads %d, %s%s", case.name, solver.n_initial, solver.n_fluid0,
                 solver.n_initial - solver.n_fluid0, case.dim, case.dp, solver.params.h, solver.params.c0,
                 solver.arch, solver.threads, case.solver.precision, solver.domain.describe())

    # ------------------------------------------------------------------ the solver's, for users
    time = property(lambda self: self.solver.time, doc="simulated time [s]")
    steps = property(lambda self: self.solver.steps, doc="steps made")
    dt = property(lambda self: self.solver.dt, doc="the last step's dt [s]")
    excluded = property(lambda self: self.solver.excluded, doc="fluid particles excluded so far")
    output_times = property(lambda self: self.snapshots.times, doc="times of the outputs written")

    def particles(self, vorticity=False):
        """The live particles by id (Solver.particles)."""
        return self.solver.particles(vorticity)

    def bodies(self):
        """Every body's state and load now (Solver.bodies)."""
        return self.solver.bodies()

    def gauge_values(self, bodies=None):
        """{column: value} of every gauge now (Solver.gauge_values)."""
        return self.solver.gauge_values(bodies)

    def set_fluid(self, velocity=None, pressure=None):
        """Initial fields from functions of the positions (Solver.set_fluid)."""
        self.solver.set_fluid(velocity, pressure)

    def step(self):
        """One step, no outputs (Solver.step); returns its dt."""
        return self.solver.step()

    def advance(self, steps):
        """`steps` steps with no outputs (Solver.advance); returns the last dt."""
        return self.solver.advance(steps)

    # ------------------------------------------------------------------ the run
    def _steps_before_event(self, until):
        """Steps that certainly end before the next observer's time or `until` (none is longer
        than the integrator's dt_cap) and at or before the next health check: 1 near an event."""
        solver = self.solver
        next_event = min([until] + [o.next_time for o in self.observers])
        fit = steps_that_fit(solver.time, next_event, solver.integrator.dt_cap)
        return max(1, min(fit, self.health.steps_to_next()))

    def run(self, until=None):
        """Advance to `until` (default the case's time.end), writing outputs, gauges and
        checkpoints. SIGINT or SIGTERM: finish the step, write a checkpoint, raise RunInterrupted."""
        solver = self.solver
        until = self.case.time.end if until is None else until
        file_log = self._open_log() if self.writes else None
        progress = ProgressLine(self, until)
        try:
            with self._signals_caught():
                if not self.outputs_started:  # the first run(), after any advance()
                    self._start_outputs()
                    self._observe()
                while solver.time < until - 1e-12:
                    solver.advance(self._steps_before_event(until))
                    if any(solver.time >= o.next_time - EPS for o in self.observers):
                        self._observe()
                    elif self.health.due():
                        self.health.observe()
                    progress.maybe_print()
                    stop, save = self._signal is not None, self.checkpoints.due()
                    # any rank's signal stops all; rank 0's clock saves
                    stop, save = solver.domain.agree(stop, save)
                    if stop:
                        raise RunInterrupted(self._signal or signal.SIGTERM, self.write_checkpoint(), solver.time)
                    if save:
                        self.write_checkpoint()
                if self.snapshots.pending(solver.time):
                    self._observe(force_output=True)
                if self.outputs:
                    self.write_checkpoint()  # the end state, to extend the run later (--resume)
            progress.done()
            log.info(solver.timers.report(solver.n_initial))
            for line in solver.domain.gather_reports(solver.steps):
                log.info(line)
            if self.writes and self.case.output.plots:
                self._write_plots()
        except OSError as err:
            if err.errno != errno.ENOSPC:
                raise
            raise DiskFull(f"disk full while writing outputs at t = {solver.time:.6g} s, step {solver.steps} "
                           f"({err.filename or err}); every file written so far is complete "
                           "(written atomically); free space and continue with --resume") from err
        except UnstableRun as err:
            if self.rank == 0:
                log.error("unstable: %s", err)
            if self.outputs:  # leave the state for diagnosis
                self._record(force_output=True)
                log.error("final output at t = %.6g s and checkpoint %s written for diagnosis",
                          solver.time, self.write_checkpoint())
            raise
        finally:
            if file_log is not None:
                log.removeHandler(file_log)
                file_log.close()
        return self

    def _write_plots(self):
        """output.plots: the figures of the gauges and bodies (output/plots.py), if matplotlib is there."""
        try:
            paths, _ = plots.make_plots(self.case.output.dir)
        except plots.PlotsUnavailable as err:
            log.warning("output.plots: %s; no figures written", err)
            return
        log.info("figures: %s", ", ".join(os.path.basename(p) for p in paths) or "none (no gauges or bodies)")

    def write_checkpoint(self):
        """Save the full state now (Checkpoints.write), and balance.csv's rows so far (a run killed
        after it resumes with them); returns the checkpoint's path."""
        path = self.checkpoints.write()
        if self.writes:
            self.solver.domain.write_balance_table(self.case.output.dir)
        if self.rank == 0:
            log.info("checkpoint at t = %.6g s, step %d: %s", self.solver.time, self.solver.steps, path)
        return path

    def _resume(self):
        solver = self.solver
        path, arrays = checkpoint.newest_valid(self.case.output.dir, self.fingerprint, solver.state.saved_keys,
                                               chosen=None if solver.domain.size == 1 else solver.domain.owns,
                                               adopt=solver.domain.adopt_sharing)
        solver.restore(arrays)
        solver.domain.resume_balance_table(self.case.output.dir, solver.steps)
        for o in self.observers:
            o.resume(arrays, solver.time)
        self.outputs_started = True
        log.info("resumed from %s at t = %.6g s, step %d", path, solver.time, solver.steps)

    def _claim_output_dir(self, allow_other):
        """Refuse to mix this case's results with another case's in one folder (unless asked);
        rank 0 decides for all ranks."""
        refusal = None
        if self.rank == 0:
            try:
                self._claim_output_dir_here(allow_other)
            except OutputDirInUse as err:
                refusal = str(err)
        refusal = self.solver.domain.bcast(refusal)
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
                           "source": self.case.source, "version": __version__, "dim": self.case.dim,
                           "gauges": plots.gauge_metadata(self.solver.gauges),
                           "bodies": list(self.solver.body_names.values()) if self.gauge_log.track_bodies else []},
                          f, indent=1)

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
        for o in self.observers:
            o.start()
        self.outputs_started = True

    def _observe(self, force_output=False):
        with self.solver.timers("output"):
            self.solver.update_neighbours(step=False)  # current cells for probes; drops excluded particles
            self.health.observe()
            self._record(force_output)

    def _record(self, force_output):
        for o in self.observers:
            o.observe(self.solver.time, force_output)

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
