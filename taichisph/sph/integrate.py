"""SU stage: time integration, the variable time step and the exclusion of bad particles.

- Symplectic (Leimkuhler et al. 1996, as in DualSPHysics; PHYSICS.md), two PI evaluations a step:
  predictor rho, r, v over dt/2 with forces at n; corrector v^{n+1} = v^n + dt a^{n+1/2},
  r^{n+1} = r^n + dt (v^{n+1} + v^n)/2, rho^{n+1} = rho^n (2 - eps)/(2 + eps),
  eps = -(drho^{n+1/2}/rho^{n+1/2}) dt.
- Verlet (Verlet 1967, as in DualSPHysics), one PI a step: r^{n+1} = r^n + dt v^n + dt^2/2 a^n,
  v^{n+1} = v^{n-1} + 2 dt a^n, rho^{n+1} = rho^{n-1} + 2 dt drho^n; every N_s steps the Euler step
  v^{n+1} = v^n + dt a^n, rho^{n+1} = rho^n + dt drho^n keeps the two sequences coupled.
- Time step (Monaghan & Kos 1999): dt = CFL min(sqrt(h/max|a|), h/(c + max|mu_ab|)),
  c = max(c0, 10 v_max), and with laminar viscosity at most 0.125 h^2/nu (Morris et al. 1997);
  below dt_min = 0.05 h/c0 the run is unstable.
- Optional particle shifting (Lind et al. 2012): dr = A h |v| dt grad C added to the position update.
- Boundary particles do not move; their density follows continuity, kept >= rho0 (DBC).
- Along a periodic axis a particle that leaves through one face comes back through the other.
- A fluid particle is excluded when it leaves the domain, is not finite, leaves the density window
  (0.7-1.3 rho0) or moves more than 0.9 of a cell in one step; a boundary particle whose density
  is not finite or above the window is counted as failed (the run stops).
"""

import math

import taichi as ti

from .forces import ACC2, MU, VEL2


class UnstableRun(RuntimeError):
    """The simulation cannot go on (time step collapse, lost boundary particles)."""


@ti.data_oriented
class Integrator:
    """What both schemes share: gravity, the exclusion test, the boundary density rule, dt."""

    def __init__(self, state, params, domain_lo, domain_hi):
        self.state, self.p = state, params
        self.dim = params.dim
        self.gravity = list(params.gravity)
        self.lo, self.hi = [float(v) for v in domain_lo], [float(v) for v in domain_hi]
        self.rho0, self.rho_min, self.rho_max = params.rho0, params.rho_min, params.rho_max
        self.max_move2 = (0.9 * params.cell_size) ** 2
        self.periodic = list(params.periodic)
        self.shift_coef = params.shift_coef * params.h
        self.shift_free_surface = params.shift_free_surface
        self.n_excluded = ti.field(ti.i32, ())
        self.n_boundary_failed = ti.field(ti.i32, ())
        self.failed_id = ti.field(ti.i32, ())  # id of one failed boundary particle (for the message)
        self.step_count = 0

    def restart(self):
        """The state was set from outside (initial fields): forget any history."""

    def time_step(self, stats):
        """dt from the PI maxima (Monaghan & Kos 1999), or the case's fixed dt."""
        p = self.p
        if p.dt_fixed is not None:
            return p.dt_fixed
        acc2, mu_max, vel2 = (float(v) for v in stats.to_numpy()[[ACC2, MU, VEL2]])
        if not all(math.isfinite(v) for v in (acc2, mu_max, vel2)):
            raise UnstableRun(f"non-finite forces or velocities (max|a|^2={acc2}, max|v|^2={vel2})")
        c = max(p.c0, 10.0 * math.sqrt(vel2))
        dt_force = math.sqrt(p.h / math.sqrt(acc2)) if acc2 > 0 else math.inf
        dt_cv = p.h / (c + mu_max)
        dt = p.cfl * min(dt_force, dt_cv)
        if p.viscosity == "laminar" and p.nu > 0:
            dt = min(dt, 0.125 * p.h * p.h / p.nu)  # viscous diffusion limit (Morris et al. 1997)
        if dt < p.dt_min:
            raise UnstableRun(f"time step {dt:.3e} s fell below dt_min = 0.05 h/c0 = {p.dt_min:.3e} s "
                              f"(max|a| = {math.sqrt(acc2):.3e} m/s^2, max|v| = {math.sqrt(vel2):.3e} m/s)")
        return dt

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
            bad = bad or not (self.finite(p[a]) and self.lo[a] <= p[a] <= self.hi[a])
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
    def boundary_density(self, i, rho):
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
    def __init__(self, state, params, domain_lo, domain_hi):
        super().__init__(state, params, domain_lo, domain_hi)
        n, dim, real = state.capacity, params.dim, state.real
        self.pos_n = ti.Vector.field(dim, real, n)   # values at t^n, set in the predictor
        self.vel_n = ti.Vector.field(dim, real, n)
        self.rho_n = ti.field(real, n)

    def step(self, evaluate, stats):
        """One step; `evaluate` runs PI (and, later, halo refreshes); returns dt."""
        evaluate()
        dt = self.time_step(stats)
        self.predictor(dt)
        evaluate()
        self.corrector(dt)
        self.step_count += 1
        return dt

    @ti.kernel
    def predictor(self, dt: float):
        s = self.state
        half = 0.5 * dt
        g = self.gravity_vector()
        for i in range(s.n_live[None]):
            self.rho_n[i] = s.rho[i]
            if i < s.n_fluid[None]:
                self.pos_n[i], self.vel_n[i] = s.pos[i], s.vel[i]
                s.pos[i] += half * s.vel[i]
                s.vel[i] += half * (s.acc[i] + g)
                s.rho[i] += half * s.drho[i]
            else:
                self.boundary_density(i, s.rho[i] + half * s.drho[i])

    @ti.kernel
    def corrector(self, dt: float):
        s = self.state
        g = self.gravity_vector()
        for i in range(s.n_live[None]):
            eps = -s.drho[i] / s.rho[i] * dt
            rho = self.rho_n[i] * (2.0 - eps) / (2.0 + eps)
            if i < s.n_fluid[None]:
                vel = self.vel_n[i] + dt * (s.acc[i] + g)
                moved = dt * 0.5 * (vel + self.vel_n[i]) + self.shift(i, vel, dt)
                s.pos[i] = self.pos_n[i] + moved
                s.vel[i] = vel
                s.rho[i] = rho
                self.exclude_if_bad(i, moved)
            else:
                self.boundary_density(i, rho)


@ti.data_oriented
class Verlet(Integrator):
    def __init__(self, state, params, domain_lo, domain_hi, euler_every=40):
        super().__init__(state, params, domain_lo, domain_hi)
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
        dt = self.time_step(stats)
        self.update(dt, int(self.step_count % self.euler_every == 0))
        self.step_count += 1
        return dt

    @ti.kernel
    def update(self, dt: float, euler: ti.i32):
        s = self.state
        g = self.gravity_vector()
        for i in range(s.n_live[None]):
            rho_base = s.rho[i] if euler else self.rho_prev[i]
            rho = rho_base + (1.0 if euler else 2.0) * dt * s.drho[i]
            self.rho_prev[i] = s.rho[i]
            if i < s.n_fluid[None]:
                a = s.acc[i] + g
                vel_base = s.vel[i] if euler else self.vel_prev[i]
                moved = dt * s.vel[i] + 0.5 * dt * dt * a + self.shift(i, s.vel[i], dt)
                self.vel_prev[i] = s.vel[i]
                s.vel[i] = vel_base + (1.0 if euler else 2.0) * dt * a
                s.pos[i] += moved
                s.rho[i] = rho
                self.exclude_if_bad(i, moved)
            else:
                self.boundary_density(i, rho)


def make_integrator(case, state, params):
    lo, hi = case.domain.min, case.domain.max
    if case.solver.integrator == "verlet":
        return Verlet(state, params, lo, hi, case.solver.verlet_euler_every)
    return Symplectic(state, params, lo, hi)
