"""The step loop: NL -> PI -> SU every step, observers (gauges, VTK, HDF5, frames) at output times.

The stages receive the state and return nothing but dt; PI is handed to the integrator as the
`evaluate` callable, the seam where a multi-process run refreshes its halo before each PI.
Started by mpiexec on several ranks, each process holds one slab (parallel/domain.py): NL adds
migration and halos, PI and dt are global, the gauges are reduced and rank 0 writes every file.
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

from . import __version__, backend
from .gauges import Probes, Readings, make_gauges
from .geometry import FLUID, build_particles, still_water_height
from .output import atomic_path, checkpoint, remove_partials
from .parallel import comm as mpi
from .parallel.slabs import plan_slabs
from .output.frames import FrameField, FrameWriter
from .output.hdf5 import HDF5Writer
from .output.table import GaugeTable
from .output.vtk import VTKWriter
from .sph.cells import CellGrid
from .sph.forces import Interaction
from .sph.verlet import VerletList
from .sph.vorticity import Vorticity
from .sph.integrate import UnstableRun, make_integrator
from .sph.params import grid_bounds, params_from_case
from .state import ParticleState

log = logging.getLogger("taichisph")
STAGES = ("NL", "PI", "SU", "output")
HEALTH_EVERY = 50  # steps between checks of boundary failures and the excluded count
STAGE_SAMPLE_EVERY = 10  # on CUDA, steps between the steps whose stages are timed (StageTimers)


class StageTimers:
    """Wall time per stage. A stage timed inside another (PI inside SU) is taken out of the outer one.

    Timing a stage honestly means waiting for the device at its end (`sync`). On CUDA, where
    kernels are queued and run asynchronously, that wait is a host round trip, so the stages of a
    step are timed only every `sample_every`-th step (synchronised at its start as well, so that
    it does not inherit the queue of the steps before it) and the totals are scaled to all steps:
    the other steps run without a round trip (none per step except outputs and gauges).
    On the CPU backend a kernel returns when done, the wait costs nothing and every step is
    timed. Outputs are always timed (they read the device anyway)."""

    def __init__(self, sync, sample_every=1):
        self.sync, self.sample_every = sync, sample_every
        self.reset()

    def reset(self):
        self.seconds = dict.fromkeys(STAGES, 0.0)  # measured, over the timed steps
        self.steps, self.timed_steps = 0, 0
        self._timing = True
        self._inner = []  # time spent in nested stages, one entry per open stage

    def begin_step(self):
        self._timing = self.steps % self.sample_every == 0
        self.steps += 1
        if self._timing:
            self.timed_steps += 1
            if self.sample_every > 1:
                self.sync()

    @contextmanager
    def __call__(self, stage):
        if stage != "output" and not self._timing:
            yield
            return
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

    def totals(self):
        """Seconds per stage over all steps: the timed steps' times scaled to every step."""
        scale = self.steps / self.timed_steps if self.timed_steps else 0.0
        return {k: v if k == "output" else v * scale for k, v in self.seconds.items()}

    def report(self, n_particles):
        seconds = self.totals()
        total = sum(seconds.values()) or 1e-12
        parts = ", ".join(f"{k} {v:.2f} s ({100 * v / total:.1f} %)" for k, v in seconds.items())
        rate = self.steps * n_particles / max(total - seconds["output"], 1e-12)
        sampled = f" (stages timed on one step in {self.sample_every})" if self.sample_every > 1 else ""
        return f"time per stage{sampled}: {parts}; {rate:,.0f} particle-steps/s"


class Simulation:
    """A case ready to run. Builds the particles, the Taichi runtime and every stage at once."""

    def __init__(self, case, outputs=True, resume=False, overwrite=False):
        """`resume`: continue from the newest valid checkpoint in the output folder. `overwrite`:
        write into an output folder that holds another case's results."""
        import taichi as ti

        self.case = case
        self.comm = mpi.world()
        self.rank = self.comm.Get_rank() if self.comm else 0
        threads = case.solver.threads
        if self.comm and not threads:  # the ranks on one machine share its cores
            threads = max(1, (os.cpu_count() or 1) // mpi.ranks_on_this_node(self.comm))
        if self.rank:
            log.setLevel(logging.WARNING)  # rank 0 speaks for the run
        self.arch, self.real, self.threads = backend.init(case.solver.arch, threads, case.solver.precision)
        self.params = params_from_case(case)
        particles = build_particles(case)
        self.n_initial, self.n_fluid0 = particles.n, particles.n_fluid
        lo, ncell, cell_sizes = grid_bounds(case, particles.pos, self.params.cell_size)
        self.grid_lo = lo
        shifting = self.params.shift_coef != 0
        self.plan = None
        if self.comm:
            self.plan = plan_slabs(case, self.params.h, self.comm.Get_size(), particles.pos,
                                   particles.kind == FLUID, lo, ncell, cell_sizes)
            mine = self.plan.owns(particles.pos, self.rank)
            self.state = ParticleState(particles.subset(mine), self.real, shifting, capacity=self.plan.capacity,
                                       ids=np.nonzero(mine)[0], roles=True, layout=case.solver.layout)
        else:
            self.state = ParticleState(particles, self.real, shifting, layout=case.solver.layout)
        self.integrator = make_integrator(case, self.state, self.params)
        self.grid = CellGrid(self.state, self.params, lo, ncell, cell_sizes)
        self.verlet = (VerletList(self.state, self.grid, self.params, self.integrator.n_excluded)
                       if self.params.verlet_skin > 0 else None)
        self.forces = Interaction(self.state, self.grid, self.params, self.verlet)
        self.domain = None
        if self.comm:
            from .parallel.domain import SlabDomain

            self.domain = SlabDomain(self.comm, self.state, self.grid, self.forces, self.plan,
                                     case.parallel.balance, case.parallel.balance_every)
        self.excluded_total = 0  # over all ranks, as of the last health check (multi-process)
        self.gauges, points = make_gauges(case)
        self.probes = Probes(self.state, self.grid, self.forces, points)
        self._vorticity = None  # made on first use (frames of the vorticity, particles(vorticity=True))
        self.timers = StageTimers(ti.sync, STAGE_SAMPLE_EVERY if self.arch == "cuda" else 1)
        self.time, self.steps, self.dt = 0.0, 0, float("nan")
        self.outputs = outputs
        self.view_lo = np.minimum(case.domain.min, particles.pos.min(axis=0) - case.dp / 2)
        self.view_hi = np.maximum(case.domain.max, particles.pos.max(axis=0) + case.dp / 2)
        self.writes = outputs and self.rank == 0  # rank 0 writes every file of the run
        self.frame_field = FrameField(case.output.frame_field, case.dim, case.physics.gravity,
                                      still_water_height(case), case.physics.rho0)
        self.writers = self._make_writers() if self.writes else []
        self.table = (GaugeTable(case.output.dir, [c for g in self.gauges for c in g.columns])
                      if self.writes and self.gauges else None)
        self.output_times = []      # simulated times of the outputs written so far
        self.outputs_started = False  # the writers have begun their files (or resumed them)
        self.next_output = 0.0
        self.next_gauge = 0.0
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
                 "arch %s, threads %d, %s%s", case.name, particles.n, particles.n_fluid,
                 particles.n - particles.n_fluid, case.dim, case.dp, self.params.h, self.params.c0,
                 self.arch, self.threads, case.solver.precision,
                 f", {self.comm.Get_size()} ranks: slabs along {'xyz'[self.plan.axis]}, faces "
                 f"{np.round(self.plan.faces, 4).tolist()}" if self.comm else "")

    # ------------------------------------------------------------------ public
    @property
    def excluded(self):
        """Fluid particles excluded so far (over all ranks: as of the last health check)."""
        if self.domain:
            return self.excluded_total
        return int(self.integrator.n_excluded[None])

    def particles(self, vorticity=False):
        """Live particles (excluded ones left out), ordered by id: pos, vel, rho, press, mass,
        kind (0 fluid, 1 boundary), id, body, as numpy arrays; with `vorticity`, also the curl of
        the velocity ((N,) in 2D, (N, 3) in 3D; 0 on boundary particles; sph/vorticity.py).
        Over several ranks: gathered on rank 0 (every rank must call it), None on the others."""
        extra = None
        if vorticity:
            self.update_neighbours(step=False)  # current cells (a no-op right after a step's NL)
            if self._vorticity is None:
                self._vorticity = Vorticity(self.state, self.grid, self.forces)
            extra = {"vorticity": self._vorticity.compute()}
        snap = self.state.snapshot(extra)
        if self.domain:
            snap = self.domain.gather_snapshot(snap)
            if snap is None:
                return None
        snap["press"] = self.params.pressure(snap["rho"])
        return snap

    def set_fluid(self, velocity=None, pressure=None):
        """Set the fluid's velocity and/or pressure from functions of the positions (an (N, dim)
        array) before a run starts; a pressure sets the density through the inverse of the Tait
        equation, rho = rho0 (1 + P/B)^(1/gamma). For initial fields no box can express (a vortex)."""
        state, p = self.state, self.params
        n_fluid = state.counts()[1]
        pos = state.pos.to_numpy()[:n_fluid].astype(np.float64)
        if velocity is not None:
            vel = state.vel.to_numpy()
            vel[:n_fluid] = velocity(pos)
            state.vel.from_numpy(vel.astype(state.np_real))
        if pressure is not None:
            rho = state.rho.to_numpy()
            rho[:n_fluid] = p.rho0 * (1.0 + np.asarray(pressure(pos)) / p.eos_b) ** (1.0 / p.gamma)
            state.rho.from_numpy(rho.astype(state.np_real))
        self.integrator.restart()

    def step(self):
        """One step; then the clock is read back (run() reads it once per batch of steps)."""
        return self.advance(1)

    def advance(self, steps):
        """`steps` steps with no outputs and nothing read back from the device in between; then
        the clock. Returns the last dt."""
        for _ in range(steps):
            self._advance()
        self._read_clock()
        return self.dt

    def _advance(self):
        """One step, queued on the device: nothing is read back."""
        self.timers.begin_step()
        with self.timers("NL"):
            self.update_neighbours()
        with self.timers("SU"):
            self.integrator.step(self._evaluate, self.forces.stats)
        self.steps += 1

    def _read_clock(self):
        """Time and dt from the device; UnstableRun if a failure froze the run, with its step."""
        self.time = float(self.integrator.clock[None])
        self.dt = float(self.integrator.dt[None])
        failure = self.integrator.failure_message()
        if failure:
            self.steps = self.integrator.step_count = int(self.integrator.failure_step[None])
            raise UnstableRun(f"{failure}, at t = {self.time:.6g} s, step {self.steps}; "
                              f"{self._fastest_particle()}")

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
                        self._check_health()
                    progress.maybe_print()
                    stop, save = self._signal is not None, bool(
                        self.checkpoint_every
                        and wallclock.perf_counter() - self.last_checkpoint >= self.checkpoint_every)
                    if self.domain:  # any rank's signal stops all; rank 0's clock saves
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
            if self.domain:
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
        """Save the full state (atomically; the newest two are kept); returns the file's path."""
        self.update_neighbours(step=False, force=True)  # drops excluded particles; sorted state
        arrays = self.state.save()
        excluded = int(self.integrator.n_excluded[None])
        if self.domain:
            arrays = self.domain.gather_state(arrays)
            excluded = self.domain.sum(excluded)
            if arrays is None:  # not rank 0: rank 0 writes
                return self.domain.comm.bcast(None, root=0)
        arrays.update(
            time=np.float64(self.time), steps=np.int64(self.steps),
            step_count=np.int64(self.integrator.step_count), excluded=np.int64(excluded),
            output_times=np.asarray(self.output_times, dtype=np.float64),
            next_output=np.float64(self.next_output), next_gauge=np.float64(self.next_gauge))
        path = checkpoint.write(self.case.output.dir, self.fingerprint, arrays, self.steps)
        self.last_checkpoint = wallclock.perf_counter()
        log.info("checkpoint at t = %.6g s, step %d: %s", self.time, self.steps, path)
        if self.domain:
            self.domain.comm.bcast(path, root=0)
        return path

    def boundary_forces(self):
        """{body index: net force (dim,)} that the fluid exerts on each boundary body now
        (summed over ranks: every rank must call it)."""
        self.forces.boundary_forces()
        n_live, n_fluid = self.state.counts()
        owned = self.state.owned()[n_fluid:n_live]
        acc = self.state.acc.to_numpy()[n_fluid:n_live][owned]
        mass = self.state.mass.to_numpy()[n_fluid:n_live][owned]
        body = self.state.body.to_numpy()[n_fluid:n_live][owned]
        force = acc * mass[:, None]
        if not self.domain:
            return {int(b): force[body == b].sum(axis=0) for b in np.unique(body)}
        bodies = [i for i, b in enumerate(self.case.geometry) if b.role == "boundary"]
        local = np.array([force[body == b].sum(axis=0) for b in bodies]).reshape(len(bodies), -1)
        return dict(zip(bodies, self.domain.sum_array(local)))

    def probe_sums(self):
        """The gauges' kernel sums at their points (sum V W, sum P V W, sum v V W), each point's
        from the rank that owns it (every rank must call it)."""
        weight, press, vel = self.probes.read()
        if self.domain:
            mine = self.domain.owns(self.probes.points_np)
            weight, press, vel = (self.domain.sum_array(a * mine.reshape(-1, *[1] * (a.ndim - 1)))
                                  for a in (weight, press, vel))
        return weight, press, vel

    def front(self):
        """The largest x of the fluid particles (NaN without fluid)."""
        n_fluid = self.state.counts()[1]
        x = self.state.pos.to_numpy()[:n_fluid][self.state.owned()[:n_fluid], 0]
        front = float(x.max()) if len(x) else -np.inf
        if self.domain:
            front = self.domain.max(front)
        return front if np.isfinite(front) else float("nan")

    def gauge_values(self):
        """{column: value} of every gauge now (the neighbour list must be current)."""
        readings = Readings(self)
        values = {}
        for g in self.gauges:
            values.update(zip(g.columns, g.values(readings)))
        return values

    def update_neighbours(self, step=True, force=False):
        """NL: the cell sort, or with Verlet lists a rebuild when due (sph/verlet.py) or forced
        (a checkpoint saves a freshly sorted state). Between steps (`step` False) the cells are
        fit for probes either way: Verlet-list cells cover 2h + skin, and no particle has moved
        half the skin since the last sort."""
        if self.domain:
            if (step and self.domain.balance != "none" and self.steps
                    and self.steps % self.domain.balance_every == 0):
                self.domain.rebalance(self.steps)
            self.domain.redistribute()
        elif self.verlet is None:
            self.grid.update()
        else:
            self.verlet.update(step, force)

    # ------------------------------------------------------------------ internals
    def _evaluate(self):
        with self.timers("PI"):
            if self.domain:
                self.domain.interact()
            else:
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
            writers.append(FrameWriter(out.dir, case.name, self.view_lo, self.view_hi, case.dim,
                                       case.dp, self.frame_field, out.frame_width,
                                       depth_range=(case.domain.min[1], case.domain.max[1])))
        return writers

    def _resume(self):
        path, arrays = checkpoint.newest_valid(self.case.output.dir, self.fingerprint)
        excluded = int(arrays["excluded"])
        if self.domain:  # this rank's share; rank 0 carries the count of the excluded
            arrays = self.domain.share_of(arrays)
            self.excluded_total = excluded
            excluded = excluded if self.rank == 0 else 0
        self.state.load(arrays)
        self.time, self.steps = float(arrays["time"]), int(arrays["steps"])
        self.integrator.clock[None] = self.time
        self.integrator.step_count = int(arrays["step_count"])
        self.integrator.n_excluded[None] = excluded
        self.output_times = [float(t) for t in arrays["output_times"]]
        self.next_output, self.next_gauge = float(arrays["next_output"]), float(arrays["next_gauge"])
        if self.writes:
            for w in self.writers:
                w.resume(len(self.output_times), self.output_times)
            if self.table:
                self.table.resume(self.time)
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
        if self.domain:
            refusal = self.domain.comm.bcast(refusal, root=0)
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
        for w in self.writers:
            w.start()
        if self.table:
            self.table.start()
        self.outputs_started = True

    def _observe(self, force_output=False):
        with self.timers("output"):
            self.update_neighbours(step=False)  # current cells for probes; drops excluded particles
            self._check_health()
            self._record(force_output)

    def _record(self, force_output):
        t = self.time
        if self.outputs and self.gauges and (t >= self.next_gauge - 1e-12 or force_output):
            values = self.gauge_values()  # on every rank: the sums are global
            if self.table:
                self.table.write(t, [values[c] for c in self.table.columns])
            self.next_gauge = _next_multiple(t, self.case.time.gauge_every)
        if t >= self.next_output - 1e-12 or force_output:
            if self.writers or (self.domain and self.outputs):  # a gather needs every rank
                snap = self.particles(vorticity=self.frame_field.needs_vorticity and self.case.output.frames)
                for w in self.writers:
                    w.write(snap, t, len(self.output_times))
            self.output_times.append(t)
            self.next_output = _next_multiple(t, self.case.time.output_every)

    def _check_health(self):
        """Stop (UnstableRun) on failed boundary particles or too many excluded fluid particles."""
        when = f"at t = {self.time:.6g} s, step {self.steps}"
        failed = int(self.integrator.n_boundary_failed[None])
        example = None
        if failed:
            pid = int(self.integrator.failed_id[None])
            slot = int(np.nonzero(self.state.pid.to_numpy() == pid)[0][0])
            example = (pid, np.round(self.state.pos.to_numpy()[slot], 4).tolist())
        if self.domain:
            failed = self.domain.sum(failed)
            example = next((e for e in self.domain.comm.allgather(example) if e is not None), None)
            self.excluded_total = self.domain.sum(int(self.integrator.n_excluded[None]))
        if failed:
            raise UnstableRun(f"{failed} boundary particle density updates were not finite or above "
                              f"{self.params.rho_max:g} kg/m^3 {when}; e.g. boundary particle id "
                              f"{example[0]} at {example[1]}")
        limit = self.case.solver.max_excluded * self.n_fluid0
        if self.excluded > limit:
            raise UnstableRun(f"{self.excluded} fluid particles excluded {when}, more than "
                              f"solver.max_excluded = {self.case.solver.max_excluded:g} of the fluid "
                              f"(out of the domain, not finite, density out of "
                              f"{self.params.rho_min:g}-{self.params.rho_max:g} kg/m^3, or too fast)")

    def _fastest_particle(self):
        """Where a blow-up starts: the fluid particle with the largest acceleration (of all ranks)."""
        n_fluid = self.state.counts()[1]
        acc = np.nan_to_num(self.state.acc.to_numpy()[:n_fluid], nan=np.inf)
        acc2 = np.where(self.state.owned()[:n_fluid], (acc * acc).sum(axis=1), -1.0)
        candidate = (-1.0, 0, [])
        if len(acc2):
            k = int(np.argmax(acc2))
            candidate = (float(acc2[k]), int(self.state.pid.to_numpy()[k]),
                         np.round(self.state.pos.to_numpy()[k], 4).tolist())
        if self.domain:
            candidate = max(self.domain.comm.allgather(candidate), key=lambda c: c[0])
        return f"largest acceleration at particle id {candidate[1]}, position {candidate[2]}"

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
