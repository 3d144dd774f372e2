"""SU stage: time integration, the variable time step and the exclusion of bad particles.

- Symplectic (Leimkuhler et al. 1996, as in DualSPHysics; docs/formulation.md), two PI
  evaluations a step:
  predictor rho, r, v over dt/2 with forces at n; corrector v^{n+1} = v^n + dt a^{n+1/2},
  r^{n+1} = r^n + dt (v^{n+1} + v^n)/2, rho^{n+1} = rho^n (2 - eps)/(2 + eps),
  eps = -(drho^{n+1/2}/rho^{n+1/2}) dt.
- Verlet (Verlet 1967, as in DualSPHysics), one PI a step: r^{n+1} = r^n + dt v^n + dt^2/2 a^n,
  v^{n+1} = v^{n-1} + 2 dt a^n, rho^{n+1} = rho^{n-1} + 2 dt drho^n; every N_s steps the Euler step
  v^{n+1} = v^n + dt a^n, rho^{n+1} = rho^n + dt drho^n keeps the two sequences coupled.
- Time step (Monaghan & Kos 1999): dt = CFL min(sqrt(h/max|a|), h/(c + max|mu_ab|)),
  c = max(c0, 10 v_max), and at most the viscosity model's limit (laminar: 0.125 h^2/nu, Morris et al. 1997);
  below dt_min = 0.05 h/c0 the run is unstable. dt and the clock live on the device (Domínguez
  et al. 2015, "Optimisation and SPH tricks", section 4: no host round trip per step); the host
  reads them when it needs to.
- Optional particle shifting (Lind et al. 2012): dr = A h |v| dt grad C added to the position update.
- Boundary particles do not move unless their body does (a prescribed motion, bodies/motion.py, or a
  floating body, bodies/floating.py: the bodies step first, then their particles are placed); their
  density follows continuity, kept >= rho0 (DBC), or with `physics.boundary: mdbc` the fluid at
  their mirror nodes (sph/boundary/mdbc.py, before the step's first PI).
- Ghosts (copies of another rank's particles, parallel/domain.py) are left to their owner.
- A buffer particle of an open boundary (sph/open_boundary.py) moves at the velocity its zone
  gives it, r^{n+1} = r^n + dt v^n, and keeps the density set there; its zone decides when it
  joins the water or leaves.
- Along a periodic axis a particle that leaves through one face comes back through the other.
- A fluid particle is excluded when it leaves the domain by more than half a particle spacing (past
  the first row of the walls a tank puts dp/2 outside its faces: under mDBC the water comes to
  the face itself, and an outermost particle may cross it by a little while the wall pushes it
  back), is not finite, leaves the density window
  (0.7-1.3 rho0) or moves more than 0.9 of a cell in one step; a boundary particle whose density
  is not finite or above the window is counted as failed (the run stops).
"""

import math

import numpy as np
import taichi as ti

from . import rigid
from .forces import ACC2, MU, VEL2


class UnstableRun(RuntimeError):
    """The simulation cannot go on (time step collapse, lost boundary particles)."""


FAIL_NOT_FINITE, FAIL_DT = 1, 2  # Integrator.failure codes


@ti.data_oriented
class Integrator:
    """What both schemes share: gravity, the exclusion test, the boundary density rule, dt."""

    def __init__(self, state, params, viscosity, domain_lo, domain_hi, motions, floating, damping=()):
        """`motions`: the moving bodies (bodies/motion.py); `floating`: the floating bodies (bodies/floating.py);
        `damping`: the case's damping zones."""
        self.state, self.p = state, params
        self.motions, self.floating = motions, floating
        self.zones = [_zone(z) for z in damping if z.velocity is None]  # (from, normal, length, strength)
        self.currents = [(*_zone(z), tuple(z.velocity)) for z in damping if z.velocity is not None]
        self.dim = params.dim
        self.gravity = list(params.gravity)
        self.lo, self.hi = [float(v) for v in domain_lo], [float(v) for v in domain_hi]
        self.keep_lo = [v - 0.5 * params.dp for v in self.lo]  # where a fluid particle is out
        self.keep_hi = [v + 0.5 * params.dp for v in self.hi]
        self.rho0, self.rho_min, self.rho_max = params.rho0, params.rho_min, params.rho_max
        self.max_move2 = (0.9 * params.cell_size) ** 2
        self.periodic = list(params.periodic)
        self.shift_coef = params.shift_coef * params.h
        self.shift_free_surface = params.shift_free_surface
        self.n_excluded = ti.field(ti.i32, ())
        self.n_boundary_failed = ti.field(ti.i32, ())
        self.failed_id = ti.field(ti.i32, ())  # id of one failed boundary particle (for the message)
        self.fixed_dt = params.dt_fixed is not None
        self.viscosity = viscosity  # its time-step limit (sph/viscosity/)
        self.dt = ti.field(state.real, ())      # this step's dt, set on the device
        self.clock = ti.field(ti.f64, ())       # simulated time, summed on the device
        self.failure = ti.field(ti.i32, ())     # 0, or what froze the run (FAIL_*)
        self.failure_step = ti.field(ti.i32, ())
        self.failure_values = ti.field(state.real, 3)  # max|a|^2, max|v|^2, dt at the failure
        self.step_count = 0

    def restart(self):
        """The state was set from outside (initial fields): forget any history."""

    @property
    def dt_cap(self):
        """No time step exceeds this: CFL h/c0 (the sound term's c is at least c0), or the fixed
        dt. The run loop takes as many steps as fit before its next event without looking."""
        p = self.p
        return p.dt_fixed if p.dt_fixed is not None else p.cfl * p.h / p.c0

    @ti.kernel
    def time_step(self, stats: ti.template(), step: ti.i32):
        """dt into `self.dt` from the PI maxima (Monaghan & Kos 1999), or the case's fixed dt, on
        the device: the host reads nothing per step. A non-finite maximum or a dt below dt_min
        records the failure (what, its values, the step) and freezes the state: the step kernels
        skip every particle from then on, and the host raises UnstableRun when it next looks."""
        dt = 0.0
        if ti.static(self.fixed_dt):
            dt = self.p.dt_fixed
        else:
            acc2, mu_max, vel2 = stats[ACC2], stats[MU], stats[VEL2]
            if not (self.finite(acc2) and self.finite(mu_max) and self.finite(vel2)):
                self.record_failure(FAIL_NOT_FINITE, step, acc2, vel2, 0.0)
            else:
                c = ti.max(self.p.c0, 10.0 * ti.sqrt(vel2))
                dt_force = 1e30
                if acc2 > 0:
                    dt_force = ti.sqrt(self.p.h / ti.sqrt(acc2))
                dt = self.p.cfl * ti.min(dt_force, self.p.h / (c + mu_max))
                dt = self.viscosity.limit_dt(dt)
                if dt < self.p.dt_min:
                    self.record_failure(FAIL_DT, step, acc2, vel2, dt)
        self.dt[None] = dt

    @ti.func
    def record_failure(self, code, step, acc2, vel2, dt):
        if self.failure[None] == 0:
            self.failure[None] = code
            self.failure_step[None] = step
            self.failure_values[0], self.failure_values[1], self.failure_values[2] = acc2, vel2, dt

    def failure_message(self):
        """What the device recorded as the failure that froze the run, or None (one flag read)."""
        code = int(self.failure[None])
        if not code:
            return None
        acc2, vel2, dt = (float(v) for v in self.failure_values.to_numpy())
        if code == FAIL_NOT_FINITE:
            return f"non-finite forces or velocities (max|a|^2={acc2}, max|v|^2={vel2})"
        return (f"time step {dt:.3e} s fell below dt_min = 0.05 h/c0 = {self.p.dt_min:.3e} s "
                f"(max|a| = {math.sqrt(acc2):.3e} m/s^2, max|v| = {math.sqrt(vel2):.3e} m/s)")

    @ti.func
    def live_count(self):
        """The particles a step kernel updates: all live ones, none once a failure froze the run."""
        n = self.state.n_live[None]
        if self.failure[None] != 0:
            n = 0
        return n

    @ti.func
    def advance_clock(self):
        if self.failure[None] == 0:
            self.clock[None] += ti.cast(self.dt[None], ti.f64)

    @ti.func
    def finite(self, x):
        """x is neither NaN nor infinite (an exponent test: fast-math may drop a plain x == x)."""
        ok = True
        if ti.static(self.state.real == ti.f64):
            ok = ((ti.bit_cast(x, ti.u64) >> 52) & 0x7FF) != 0x7FF
        else:
            ok = ((ti.bit_cast(x, ti.u32) >> 23) & 0xFF) != 0xFF
        return ok

    @ti.func
    def exclude_if_bad(self, i, moved):
        """Wrap the position on periodic axes, then exclude the particle if it is bad."""
        s = self.state
        p, rho = s.pos[i], s.rho[i]
        for a in ti.static(range(self.dim)):
            if ti.static(self.periodic[a]):
                p[a] -= (self.hi[a] - self.lo[a]) * ti.floor((p[a] - self.lo[a]) / (self.hi[a] - self.lo[a]))
        s.pos[i] = p
        bad = not (self.finite(rho) and self.rho_min <= rho <= self.rho_max)
        for a in ti.static(range(self.dim)):
            bad = bad or not (self.finite(p[a]) and self.keep_lo[a] <= p[a] <= self.keep_hi[a])
        bad = bad or not (moved.norm_sqr() <= self.max_move2)
        if bad:
            s.excluded[i] = 1
            ti.atomic_add(self.n_excluded[None], 1)

    @ti.func
    def shift(self, i, vel, dt):
        """Particle shifting (Lind et al. 2012, as in DualSPHysics): dr = A h |v| dt grad C, none
        at the free surface (div r below the threshold); keeps the particles evenly spread."""
        dr = ti.Vector.zero(self.state.real, self.dim)
        if ti.static(self.shift_coef != 0):
            s = self.state
            if s.div_r[i] >= self.shift_free_surface:
                dr = self.shift_coef * vel.norm() * dt * s.grad_c[i]
        return dr

    @ti.func
    def damp(self, pos, vel, dt):
        """The velocity after the damping zones (DualSPHysics' damping): v (1 - dt strength f^2),
        f the fraction of the way from a zone's `from` plane to its `to` plane (0 before, 1 past);
        a zone with a `velocity` V relaxes v towards it, V + (v - V) (1 - dt strength f^2), after
        the zones at rest."""
        factor = 1.0
        for start, normal, length, strength in ti.static(self.zones):
            factor *= self.damping_factor(pos, dt, start, normal, length, strength)
        vel = vel * factor
        for start, normal, length, strength, target in ti.static(self.currents):
            towards = ti.Vector(target, dt=self.state.real)
            vel = towards + (vel - towards) * self.damping_factor(pos, dt, start, normal, length, strength)
        return vel

    @ti.func
    def damping_factor(self, pos, dt, start: ti.template(), normal: ti.template(), length: ti.template(),
                       strength: ti.template()):
        depth = (pos - ti.Vector(start, dt=self.state.real)).dot(ti.Vector(normal, dt=self.state.real))
        f = ti.min(ti.max(depth / length, 0.0), 1.0)
        return ti.max(1.0 - dt * strength * f * f, 0.0)

    @ti.func
    def boundary_density(self, i, rho):
        """Continuity's density for a wall particle under DBC; one with a mirror node keeps what
        sph/boundary/mdbc.py set at the start of the step."""
        if not self.state.has_mirror(i):
            self.set_wall_density(i, rho)

    @ti.func
    def set_wall_density(self, i, rho):
        """rho for wall particle i, kept >= rho0; a density not finite or above the window is
        counted as a failure."""
        s = self.state
        if not (self.finite(rho) and rho <= self.rho_max):
            ti.atomic_add(self.n_boundary_failed[None], 1)
            self.failed_id[None] = s.pid[i]
        s.rho[i] = ti.max(rho, self.rho0)

    @ti.func
    def gravity_vector(self):
        return ti.Vector(self.gravity, dt=self.state.real)


@ti.data_oriented
class Symplectic(Integrator):
    def __init__(self, state, params, viscosity, domain_lo, domain_hi, motions, floating, damping=()):
        super().__init__(state, params, viscosity, domain_lo, domain_hi, motions, floating, damping)
        n, dim, real = state.capacity, params.dim, state.real
        self.pos_n = ti.Vector.field(dim, real, n)   # values at t^n, set in the predictor
        self.vel_n = ti.Vector.field(dim, real, n)
        self.rho_n = ti.field(real, n)

    def step(self, evaluate, stats):
        """One step, all on the device; `evaluate` runs PI (and, later, halo refreshes)."""
        evaluate()
        self.time_step(stats, self.step_count)
        self.predictor()
        evaluate()
        self.corrector()
        self.step_count += 1

    @ti.kernel
    def predictor(self):
        s = self.state
        half = 0.5 * self.dt[None]
        g = self.gravity_vector()
        if ti.static(self.floating.active):  # the bodies first: their particles follow below
            rigid.symplectic_predict(self.floating, half, self.failure[None])
        for i in range(self.live_count()):
            if s.is_ghost(i):  # another rank's particle: its owner integrates it
                continue
            self.rho_n[i] = s.rho[i]
            if i < s.n_fluid[None]:
                self.pos_n[i], self.vel_n[i] = s.pos[i], s.vel[i]
                s.pos[i] += half * s.vel[i]
                if not s.in_buffer(i):
                    s.vel[i] += half * (s.acc[i] + g)
                    s.rho[i] += half * s.drho[i]
            else:
                self.boundary_density(i, s.rho[i] + half * s.drho[i])
                self.motions.move(i, self.clock[None] + half)
                self.floating.place(i)

    @ti.kernel
    def corrector(self):
        s = self.state
        dt = self.dt[None]
        g = self.gravity_vector()
        if ti.static(self.floating.active):
            rigid.symplectic_correct(self.floating, dt, self.failure[None])
        for i in range(self.live_count()):
            if s.is_ghost(i):  # another rank's particle: its owner integrates it
                continue
            eps = -s.drho[i] / s.rho[i] * dt
            rho = self.rho_n[i] * (2.0 - eps) / (2.0 + eps)
            if s.in_buffer(i):  # at its zone's velocity and density (sph/open_boundary.py)
                s.pos[i] = self.pos_n[i] + dt * self.vel_n[i]
            elif i < s.n_fluid[None]:
                vel = self.vel_n[i] + dt * (s.acc[i] + g)
                moved = dt * 0.5 * (vel + self.vel_n[i]) + self.shift(i, vel, dt)
                s.pos[i] = self.pos_n[i] + moved
                s.vel[i] = self.damp(s.pos[i], vel, dt)
                s.rho[i] = rho
                self.exclude_if_bad(i, moved)
            else:
                self.boundary_density(i, rho)
                self.motions.move(i, self.clock[None] + dt)
                self.floating.place(i)
        self.advance_clock()


@ti.data_oriented
class Verlet(Integrator):
    def __init__(self, state, params, viscosity, domain_lo, domain_hi, motions, floating, damping=(), euler_every=40):
        super().__init__(state, params, viscosity, domain_lo, domain_hi, motions, floating, damping)
        n, dim, real = state.capacity, params.dim, state.real
        self.euler_every = euler_every
        self.vel_prev = ti.Vector.field(dim, real, n)   # v^{n-1}
        self.rho_prev = ti.field(real, n)               # rho^{n-1}
        self.restart()
        state.add_carried(vel_prev=self.vel_prev, rho_prev=self.rho_prev)

    def restart(self):
        self.vel_prev.copy_from(self.state.vel)
        self.rho_prev.copy_from(self.state.rho)

    def step(self, evaluate, stats):
        evaluate()
        self.time_step(stats, self.step_count)
        self.update(int(self.step_count % self.euler_every == 0))
        self.step_count += 1

    @ti.kernel
    def update(self, euler: ti.i32):
        s = self.state
        dt = self.dt[None]
        g = self.gravity_vector()
        if ti.static(self.floating.active):
            rigid.verlet_step(self.floating, dt, self.failure[None])
        for i in range(self.live_count()):
            if s.is_ghost(i):  # another rank's particle: its owner integrates it
                continue
            if s.in_buffer(i):  # at its zone's velocity and density (sph/open_boundary.py)
                self.vel_prev[i], self.rho_prev[i] = s.vel[i], s.rho[i]
                s.pos[i] += dt * s.vel[i]
                continue
            rho_base = s.rho[i] if euler else self.rho_prev[i]
            rho = rho_base + (1.0 if euler else 2.0) * dt * s.drho[i]
            self.rho_prev[i] = s.rho[i]
            if i < s.n_fluid[None]:
                a = s.acc[i] + g
                vel_base = s.vel[i] if euler else self.vel_prev[i]
                moved = dt * s.vel[i] + 0.5 * dt * dt * a + self.shift(i, s.vel[i], dt)
                self.vel_prev[i] = s.vel[i]
                s.pos[i] += moved
                s.vel[i] = self.damp(s.pos[i], vel_base + (1.0 if euler else 2.0) * dt * a, dt)
                s.rho[i] = rho
                self.exclude_if_bad(i, moved)
            else:
                self.boundary_density(i, rho)
                self.motions.move(i, self.clock[None] + dt)
                self.floating.place(i)
        self.advance_clock()


def make_integrator(case, state, params, viscosity, motions, floating):
    lo, hi = case.domain.min, case.domain.max
    if case.solver.integrator == "verlet":
        return Verlet(state, params, viscosity, lo, hi, motions, floating, case.damping, case.solver.verlet_euler_every)
    return Symplectic(state, params, viscosity, lo, hi, motions, floating, case.damping)


def _zone(spec):
    """A damping zone as (from, unit normal, length, strength)."""
    start, end = np.asarray(getattr(spec, "from"), dtype=float), np.asarray(spec.to, dtype=float)
    length = float(np.linalg.norm(end - start))
    return start.tolist(), ((end - start) / length).tolist(), length, float(spec.strength)
