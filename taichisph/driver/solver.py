"""The step: the particle state and the three stages NL -> PI -> SU, on one rank or many.

A `Solver` builds the particles, the Taichi runtime and every stage at once, and advances them;
what happens around the steps (outputs, gauges, checkpoints, signals) is the driver's, in
driver/simulation.py. The stages receive the state and return nothing but dt; PI is handed to the
integrator as the `evaluate` callable, the seam where a multi-process run refreshes its halo
before each PI. The domain (parallel/local.py for one process, parallel/domain.py for a box of an
MPI run) does what differs between one rank and many: NL's migration and halos, the reductions
and the gathers; on one rank each of them is the identity.
"""
from __future__ import annotations

import logging

import numpy as np

from . import backend
from ..geometry.roles import names
from ..bodies.floating import FloatingBodies
from ..config.schema import CaseError
from ..measure.gauges import Probes, Readings, make_gauges
from ..bodies.motion import Motions
from ..parallel import comm as mpi
from ..parallel import make_domain
from ..measure.body_loads import BodyLoads
from ..sph.boundary import MODELS as WALL_MODELS
from ..sph.cells import CellGrid
from ..sph.diffusion import make_diffusion
from ..sph.forces import Interaction
from ..sph.integrate import UnstableRun, make_integrator
from ..sph.open_boundary import OpenBoundaries
from ..sph.params import params_from_case
from ..sph.verlet_lists import ListTooLarge, VerletList
from ..sph.viscosity import make_viscosity
from ..sph.vorticity import Vorticity
from .absorption import PaddleAbsorption
from .particles import partition
from .timers import STAGE_SAMPLE_EVERY, StageTimers

log = logging.getLogger("taichisph")


class Solver:
    """A case's particles and stages, ready to step."""

    def __init__(self, case):
        import taichi as ti

        self.case = case
        self.comm = mpi.world()
        self.rank = self.comm.Get_rank() if self.comm else 0
        if self.rank:
            log.setLevel(logging.WARNING)  # rank 0 speaks for the run
        self.arch, self.real, self.threads = backend.init(case.solver.arch, mpi.threads_for(self.comm, case),
                                                          case.solver.precision, mpi.rank_on_this_node(self.comm))
        self.params = params_from_case(case)
        self.state, self.plan, summary, (lo, ncell, cell_sizes) = partition(self.comm, case, self.params, self.real)
        self.n_initial, self.n_fluid0 = summary.n, summary.n_fluid
        self.grid_lo = lo
        self.body_names = names(case)
        self.centroids = {k: summary.centroids[k] for k in self.body_names}
        self.motions = Motions(case, self.state, self.centroids)
        if self.motions.active:
            self.motions.place_all(0.0)  # velocities of the moving bodies at t = 0
        self.floating = FloatingBodies(case, self.state, summary.floating, self.params.rho0)
        if self.floating.active:
            self.floating.place_all()  # their initial velocities
        self.viscosity = make_viscosity(case.physics.viscosity, self.params, self.state)
        self.integrator = make_integrator(case, self.state, self.params, self.viscosity, self.motions, self.floating)
        self.grid = CellGrid(self.state, self.params, lo, ncell, cell_sizes)
        self.verlet = self._verlet_lists() if self.params.verlet_skin > 0 else None
        self.forces = Interaction(self.state, self.grid, self.params, self.viscosity,
                                  make_diffusion(case.physics.density_diffusion, self.params, self.real),
                                  self.verlet, self.floating)
        self.body_loads = BodyLoads(self.state, list(self.body_names), len(case.geometry))
        self.walls = WALL_MODELS[case.physics.boundary].wall_pass(self.state, self.forces, self.integrator)
        self.open = OpenBoundaries(case, self.state, self.params, self.forces, self.integrator.clock)
        self.domain = make_domain(self.comm, self.plan, case, self.state, self.grid, self.forces, self.verlet,
                                  self.integrator)
        self.gauges, points, normals = make_gauges(case)
        self.probes = Probes(self.state, self.forces, points, normals)
        self.absorption = PaddleAbsorption(self)
        self._vorticity = None  # made on first use (frames of the vorticity, particles(vorticity=True))
        self.timers = StageTimers(ti.sync, STAGE_SAMPLE_EVERY if self.arch == "cuda" else 1)
        self.time, self.steps, self.dt = 0.0, 0, float("nan")
        self.view_lo = np.minimum(case.domain.min, summary.lo - case.dp / 2)
        self.view_hi = np.maximum(case.domain.max, summary.hi + case.dp / 2)

    # ------------------------------------------------------------------ public
    @property
    def excluded(self):
        """Fluid particles excluded so far (over all ranks: as of the last health check)."""
        return self.domain.excluded()

    def particles(self, vorticity=False):
        """Live particles (excluded ones left out), ordered by id: pos, vel, rho, press, mass,
        kind (0 fluid, 1 boundary or floating), id, body, as numpy arrays; with `vorticity`, also
        the curl of the velocity ((N,) in 2D, (N, 3) in 3D; 0 on boundary particles;
        sph/vorticity.py).
        Over several ranks: gathered on rank 0 (every rank must call it), None on the others."""
        return self.domain.gather_snapshot(self.own_particles(vorticity))

    def own_particles(self, vorticity=False):
        """This rank's particles as `particles` gives them (every rank must call it)."""
        extra = None
        if vorticity:
            self.update_neighbours(step=False)  # current cells (a no-op right after a step's NL)
            if self._vorticity is None:
                self._vorticity = Vorticity(self.state, self.forces)
            extra = {"vorticity": self._vorticity.compute()}
        snap = self.state.snapshot(extra)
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
        """`steps` steps with no outputs and nothing read back from the device in between, except
        at an absorbing paddle's updates (driver/absorption.py: the batch ends at the first step
        past each); then the clock. Returns the last dt."""
        absorption = self.absorption
        while steps > 0:
            batch = min(steps, absorption.steps_before(self.time, self.integrator.dt_cap)) if absorption.active \
                else steps
            for _ in range(batch):
                self._advance()
            steps -= batch
            self._read_clock()
            if absorption.due(self.time):
                absorption.update()
        return self.dt

    def boundary_forces(self):
        """{body index: net force (dim,)} that the fluid exerts on each boundary body now
        (summed over ranks: every rank must call it)."""
        indices = list(self.body_names)
        force, _ = self._body_loads(np.array([self.centroids[k] for k in indices]))
        return dict(zip(indices, force))

    def bodies(self):
        """{name: {centre, velocity, rotation, omega, force, torque}} of every boundary and floating
        body now, as numpy (bodies/report.py; over ranks: every rank must call it)."""
        dim, indices = self.case.dim, list(self.body_names)
        moving = {**self.motions.states(self.time), **self.floating.states()}
        still = (np.zeros(dim), 0.0, 0.0) if dim == 2 else (np.zeros(3), np.eye(3), np.zeros(3))
        states = {k: moving.get(k, (np.asarray(self.centroids[k], dtype=float), *still)) for k in indices}
        force, torque = self._body_loads(np.array([states[k][0] for k in indices]))
        report = {}
        for n, k in enumerate(indices):
            centre, velocity, rotation, omega = states[k]
            report[self.body_names[k]] = {"centre": centre, "velocity": velocity, "rotation": rotation,
                                          "omega": omega, "force": force[n], "torque": torque[n]}
        return report

    def _body_loads(self, centres):
        """(force, torque about `centres`) of the fluid on every boundary and floating body, in
        body_names' order, summed on the device (measure/body_loads.py), then over ranks."""
        self.forces.boundary_forces()
        force, torque = self.body_loads.loads(centres)
        return self.domain.sum_array(force), self.domain.sum_array(torque)

    def probe_sums(self, probes=None):
        """The gauges' (or other `probes`') kernel sums at their points (sum V W, sum P V W, sum v V W,
        the first-order system [A | b], and in front of a face point the walls' sum V W and sum V W d),
        each point's from the rank that owns it (every rank must call it)."""
        probes = self.probes if probes is None else probes
        mine = self.domain.owns(probes.points_np)
        return tuple(self.domain.sum_array(a * mine.reshape(-1, *[1] * (a.ndim - 1))) for a in probes.read())

    def front(self):
        """The largest x of the fluid particles (NaN without fluid)."""
        front = self.domain.max(self.state.largest_fluid_x())
        return front if np.isfinite(front) else float("nan")

    def gauge_values(self, bodies=None):
        """{column: value} of every gauge now (the neighbour list must be current); `bodies`, what
        self.bodies() returned now, spares the force gauges a second pass over the boundary."""
        readings = Readings(self, bodies)
        values = {}
        for g in self.gauges:
            values.update(zip(g.columns, g.values(readings)))
        return values

    def update_neighbours(self, step=True, force=False):
        """NL: the cell sort (with migration and halos over ranks), or with Verlet lists a rebuild
        when due (sph/verlet_lists.py) or forced (a checkpoint saves a freshly sorted state). Between
        steps (`step` False) the cells are fit for probes either way: Verlet-list cells cover
        2h + skin, and no particle has moved half the skin since the last sort."""
        self.domain.update_neighbours(self.steps, step, force)

    def check_health(self):
        """Stop (UnstableRun) on failed boundary particles or too many excluded fluid particles."""
        when = f"at t = {self.time:.6g} s, step {self.steps}"
        failed = int(self.integrator.n_boundary_failed[None])
        example = None
        if failed:
            pid = int(self.integrator.failed_id[None])
            slot = int(np.nonzero(self.state.pid.to_numpy() == pid)[0][0])
            example = (pid, np.round(self.state.pos.to_numpy()[slot], 4).tolist())
        failed = self.domain.sum(failed)
        example = next((e for e in self.domain.allgather(example) if e is not None), None)
        excluded = self.domain.count_excluded()
        if failed:
            raise UnstableRun(f"{failed} boundary particle density updates were not finite or above "
                              f"{self.params.rho_max:g} kg/m^3 {when}; e.g. boundary particle id "
                              f"{example[0]} at {example[1]}")
        self._check_floating_in_domain(when)
        limit = self.case.solver.max_excluded * self.n_fluid0
        if excluded > limit:
            raise UnstableRun(f"{excluded} fluid particles excluded {when}, more than "
                              f"solver.max_excluded = {self.case.solver.max_excluded:g} of the fluid "
                              f"(out of the domain, not finite, density out of "
                              f"{self.params.rho_min:g}-{self.params.rho_max:g} kg/m^3, or too fast)")

    def bookkeeping(self):
        """What a checkpoint keeps of the solver besides the particles: the clock, the step
        counts, the excluded count (over all ranks), the floating bodies, how the particles are
        shared out over ranks."""
        return dict(time=np.float64(self.time), steps=np.int64(self.steps),
                    step_count=np.int64(self.integrator.step_count),
                    excluded=np.int64(self.domain.sum(int(self.integrator.n_excluded[None]))),
                    **self.floating.save(), **self.absorption.save(), **self.domain.sharing())

    def restore(self, arrays):
        """The particles and `bookkeeping` from a checkpoint's arrays."""
        self.state.load(arrays)
        self.floating.load(arrays)
        self.absorption.load(arrays)
        self.time, self.steps = float(arrays["time"]), int(arrays["steps"])
        self.integrator.clock[None] = self.time
        self.integrator.step_count = int(arrays["step_count"])
        self.integrator.n_excluded[None] = self.domain.resume_excluded(int(arrays["excluded"]))

    def _check_floating_in_domain(self, when):
        """Stop (UnstableRun) when a floating body's centre has left the domain along an axis
        that does not wrap: nothing would bring it back (its water is excluded there)."""
        lo, hi, periodic = self.case.domain.min, self.case.domain.max, self.params.periodic
        for index, (centre, *_rest) in self.floating.states().items():
            out = [a for a in range(self.case.dim) if not periodic[a] and not lo[a] <= centre[a] <= hi[a]]
            if out:
                raise UnstableRun(f"floating body '{self.body_names[index]}' left the domain {when}: its centre "
                                  f"{np.round(centre, 4).tolist()} is past the domain's {'xyz'[out[0]]} range "
                                  f"[{lo[out[0]]:g}, {hi[out[0]]:g}]")

    # ------------------------------------------------------------------ internals
    def _verlet_lists(self):
        try:
            return VerletList(self.state, self.grid, self.params, self.integrator.n_excluded, self.floating)
        except ListTooLarge as error:
            raise CaseError("solver.neighbour_list", "verlet", str(error)) from None

    def _advance(self):
        """One step, queued on the device: nothing is read back."""
        self.timers.begin_step()
        if self.open.active:
            with self.timers("SU"):
                self.open.exchange()  # water in and out of the zones, before the sort
                self.domain.max_field(self.open.level)  # the surfaces in front of them, over ranks
        with self.timers("NL"):
            self.update_neighbours()
        if self.open.active:
            with self.timers("PI"):
                self.open.impose()  # the zones' velocities and densities, before the walls read them
                self.domain.refresh_ghosts()  # ... and before other ranks' copies are read
        if self.walls is not None:
            with self.timers("PI"):
                self.walls.update()  # before the step's first PI, with this step's cells and ghosts
        with self.timers("SU"):
            self.integrator.step(self._evaluate, self.forces.stats)
        self.steps += 1

    def _evaluate(self):
        with self.timers("PI"):
            self.domain.interact()
            self.floating.gather_loads(self.domain)

    def _read_clock(self):
        """Time and dt from the device; UnstableRun if a failure froze the run, with its step."""
        self.time = float(self.integrator.clock[None])
        self.dt = float(self.integrator.dt[None])
        if self.open.active and self.domain.max(int(self.open.overflowed())):
            raise UnstableRun(f"the open boundaries needed more than the {self.state.capacity} particle slots "
                              f"planned, at t = {self.time:.6g} s, step {self.steps}: raise solver.max_particles "
                              "(more water comes in than goes out)")
        failure = self.integrator.failure_message()
        if failure:
            self.steps = self.integrator.step_count = int(self.integrator.failure_step[None])
            raise UnstableRun(f"{failure}, at t = {self.time:.6g} s, step {self.steps}; "
                              f"{self._fastest_particle()}")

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
        candidate = max(self.domain.allgather(candidate), key=lambda c: c[0])
        return f"largest acceleration at particle id {candidate[1]}, position {candidate[2]}"
