"""PI stage: momentum and continuity over neighbours (docs/formulation.md; Crespo et al. 2015).

As Domínguez et al. 2015 ("Optimisation and SPH tricks") do on GPU, fluid particles run one
kernel over fluid and boundary neighbours (momentum, continuity, density diffusion), and boundary
particles a separate, simpler one (continuity from fluid neighbours only: DBC, Crespo et al.
2007; under mDBC the walls' densities come from sph/boundary/mdbc.py instead, and the velocity a wall
shows the viscous terms may too: `physics.wall_velocity`). Both gather (no atomics on
pair terms), so a step does not depend on thread timing: `solver.pairs: gather`, the default.
`solver.pairs: symmetric` evaluates each fluid-fluid pair once, from its lower slot, and adds the
partner's share with atomics (their symmetric CPU evaluation, section 3; the fluid's share on a
boundary particle, its continuity term, likewise): half the pair work, but sums in thread-timing
order, so not bit-reproducible.

- Momentum: dv_a/dt = -sum_b m_b ((P_a + P_b)/(rho_a rho_b) + Pi_ab) grad_a W_ab
  (+ the tensile correction of Monaghan 2000 for the cubic spline)
- The viscous term: the viscosity model's (sph/viscosity/: Monaghan's artificial viscosity Pi_ab in
  the bracket above, or Morris et al.'s laminar term); a model that carries a sub-particle stress
  adds + sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W_ab, and PI measures the strain rate it
  needs (sph/viscosity/laminar_sps.py says which)
- Continuity: drho_a/dt = rho_a sum_b (m_b/rho_b) v_ab . grad_a W_ab
  + 2 delta h c0 sum_b (rho_a - rho_b) (r_ab . grad_a W_ab)/(r^2 + eta^2) m_b/rho_b (Molteni &
  Colagrossi 2009; fluid-fluid pairs only), optionally less its hydrostatic part (Fourtakas et al. 2019)
- Tait: P = B ((rho/rho0)^gamma - 1), c = c0 (rho/rho0)^((gamma-1)/2)
- With particle shifting on, also grad C_a = sum_b V_b grad_a W_ab and div r_a = -sum_b V_b
  r_ab . grad_a W_ab (over fluid and boundary neighbours) for SU.
The kernels also reduce max |dv/dt|^2, max |mu_ab| and max |v|^2 for the time step (SU).
"""

import taichi as ti

from .state import GHOST, SEND
from .cells import BOUNDARY_GROUP, FLUID_GROUP
from .kernels import make_kernel
from .neighbours import Neighbours
from .eos import Tait
from .tensors import sym_dot, sym_outer, sym_size

ACC2, MU, VEL2 = 0, 1, 2  # slots of Interaction.stats
ALL, INTERIOR, FACE = 0, 1, 2  # which owned particles `compute` evaluates (parallel/domain.py)


@ti.data_oriented
class Interaction:
    def __init__(self, state, grid, params, viscosity, diffusion, verlet=None, floating=None):
        """`viscosity`, `diffusion`: the viscosity and density diffusion models (sph/viscosity/,
        sph/diffusion/); `verlet`: a VerletList to walk instead
        of the cell rows (sph/verlet_lists.py), or None; `floating`: the floating bodies
        (bodies/floating.py), whose particles get forces every PI."""
        self.state, self.grid, self.p = state, grid, params
        self.floating = floating
        self.has_floating = floating is not None and floating.active
        self.dim = params.dim
        self.kernel = make_kernel(params.kernel, params.dim, params.h)
        self.support2 = (2.0 * params.h) ** 2
        self.neighbours = Neighbours(state, grid, self.support2, verlet)
        self.h, self.eta2 = params.h, params.eta2
        self.rho0 = params.rho0
        self.eos = Tait(params)
        self.viscosity = viscosity
        self.sps = viscosity.stress  # PI measures the strain rate and applies the model's stress
        self.n_sym = sym_size(params.dim)
        self.visc_boundary = params.visc_boundary
        self.shifting = params.shift_coef != 0
        self.diffusion = diffusion
        self.tensile = params.kernel == "cubic"
        self.inv_w_dp = 1.0
        if self.tensile:
            self.inv_w_dp = 1.0 / self._kernel_value(params.dp ** 2)
        self.stats = ti.field(state.real, 3)
        self.symmetric = params.pairs == "symmetric"
        self.block_dim = params.block_dim or None  # CUDA only: Taichi's CPU loops chunk adaptively

    def _kernel_value(self, r2):
        out = ti.field(self.state.real, ())
        self._eval_w(r2, out)
        return float(out[None])

    @ti.kernel
    def _eval_w(self, r2: float, out: ti.template()):
        out[None] = self.kernel.w(r2)

    # ------------------------------------------------------------------ pair terms
    @ti.func
    def tensile_term(self, press, inv_rho):
        """Monaghan (2000) R_a: 0.2|P|/rho^2 in tension, 0.01 P/rho^2 in compression."""
        return (0.01 if press > 0 else -0.2) * press * inv_rho * inv_rho

    # ------------------------------------------------------------------ one pair
    @ti.func
    def momentum_pair(self, r, r2, fac, v_ab, rho_a, press_a, c_a, j, visc_scale: ti.template()):
        """dv_a/dt from neighbour j (the pressure term, and the viscosity model's), and mu_ab (for
        the time step); `visc_scale` multiplies the viscous term (DualSPHysics' ViscoBoundFactor for
        fluid-boundary pairs). 1/rho_b is taken
        once: the divisions by rho_a rho_b and rho_b^2 become products (and the caller's m_b/rho_b
        shares it), a few percent of PI on the comparison case."""
        s = self.state
        rho_b = s.rho[j]
        inv_rho_a, inv_rho_b = 1.0 / rho_a, 1.0 / rho_b
        press_b = self.eos.pressure(rho_b)
        vr = v_ab.dot(r)
        mu = self.h * vr / (r2 + self.eta2)
        prs = (press_a + press_b) * inv_rho_a * inv_rho_b
        if ti.static(self.tensile):
            fab = self.kernel.w(r2) * self.inv_w_dp
            fab = fab * fab
            prs += fab * fab * (self.tensile_term(press_a, inv_rho_a) + self.tensile_term(press_b, inv_rho_b))
        dv = self.viscosity.momentum(prs, r, r2, fac, v_ab, rho_a, rho_b, c_a, mu, s.mass[j], visc_scale)
        return dv, mu

    # ------------------------------------------------------------------ kernels
    @ti.func
    def continuity_pair(self, rho_a, rho_b, volume_b, fac, v_ab, r, r2, diffusion: ti.template()):
        """drho_a/dt from neighbour b: rho_a V_b v_ab . grad W, plus the density diffusion term
        on fluid-fluid pairs."""
        drho = rho_a * volume_b * fac * v_ab.dot(r)
        if ti.static(diffusion and self.diffusion.active):
            drho += self.diffusion.continuity(rho_a, rho_b, r, r2, fac, volume_b)
        return drho

    @ti.func
    def stress_term(self, tau, j, fac, r):
        """dv_a/dt from neighbour j's side of the sub-particle stress: m_b tau . grad_a W_ab, with
        tau the pair's sum of tau/rho^2 (sph/viscosity/laminar_sps.py)."""
        return self.state.mass[j] * sym_dot(tau, fac * r, self.dim)

    def compute(self, part=ALL):
        """Evaluate dv/dt and drho/dt for the live particles (ghosts aside): all of them, or in a
        multi-process run the INTERIOR ones (no ghost within reach) while the halo is in flight,
        then the FACE ones (parallel/domain.py). The time-step maxima restart unless part is FACE."""
        if self.symmetric:
            self._compute_symmetric()
            if self.has_floating:
                self._floating_particles()
        else:
            self._compute(part)
        if part != INTERIOR:  # after every part: the stresses this PI read stay as they were
            self.viscosity.after_interaction()

    @ti.func
    def takes(self, i, part):
        """Whether particle i is evaluated in `part` (in a single-process run: every particle)."""
        take = True
        if ti.static(self.state.has_roles):
            role = self.state.role[i]
            take = (role & GHOST) == 0
            if part == INTERIOR:
                take = take and (role & SEND) == 0
            elif part == FACE:
                take = take and (role & SEND) != 0
        return take

    @ti.kernel
    def _compute(self, part: ti.i32):
        """Top-level loops are separate parallel tasks (separate kernels on CUDA): fluid
        particles over all neighbours, then boundary particles over fluid neighbours."""
        s = self.state
        if part != FACE:
            for k in range(3):
                self.stats[k] = 0.0
        ti.loop_config(block_dim=self.block_dim)
        for i in range(s.n_fluid[None]):
            if self.takes(i, part):
                self.fluid_particle(i)
        ti.loop_config(block_dim=self.block_dim)
        for i in range(s.n_fluid[None], s.n_live[None]):
            if self.takes(i, part):
                if ti.static(self.has_floating):
                    if self.floating.body_of(i) >= 0:
                        self.floating_particle(i)
                    else:
                        self.boundary_particle(i)
                else:
                    self.boundary_particle(i)

    @ti.func
    def fluid_particle(self, i):
        s = self.state
        vel_i, rho_i = s.vel[i], s.rho[i]
        sums = ti.Struct(vel=vel_i, rho=rho_i, press=self.eos.pressure(rho_i), c=self.eos.sound_speed(rho_i),
                         acc=ti.Vector.zero(s.real, self.dim), grad_c=ti.Vector.zero(s.real, self.dim),
                         strain=ti.Vector.zero(s.real, self.n_sym), drho=0.0, mu_max=0.0, div_r=0.0)
        for group in ti.static((FLUID_GROUP, BOUNDARY_GROUP)):
            self.neighbours.of_particle(i, group, self.fluid_pair, sums)
        s.acc[i] = sums.acc
        s.drho[i] = sums.drho
        if ti.static(self.sps):
            s.strain[i] = sums.strain
        if ti.static(self.shifting):
            s.grad_c[i] = sums.grad_c
            s.div_r[i] = sums.div_r
        ti.atomic_max(self.stats[ACC2], sums.acc.norm_sqr())
        ti.atomic_max(self.stats[MU], sums.mu_max)
        ti.atomic_max(self.stats[VEL2], vel_i.norm_sqr())

    @ti.func
    def fluid_momentum(self, group: ti.template(), j, r, r2, sums: ti.template()):
        """A fluid particle's momentum term from neighbour j: (grad W factor, v_ab, the velocity
        difference the viscous term sees, dv, mu_ab). A wall shows the viscous term the velocity
        its model gives it (state.viscous_velocity), its viscosity scaled by boundary_factor."""
        s = self.state
        fac = self.kernel.grad_factor(r2)
        v_ab = sums.vel - s.vel[j]
        visc_scale = ti.static(1.0 if group == FLUID_GROUP else self.visc_boundary)
        shown = v_ab if ti.static(group == FLUID_GROUP) else sums.vel - s.viscous_velocity(j)
        dv, mu = self.momentum_pair(r, r2, fac, shown, sums.rho, sums.press, sums.c, j, visc_scale)
        return fac, v_ab, shown, dv, mu

    @ti.func
    def fluid_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """Fluid particle i's momentum, continuity (and SPS strain, shifting) terms from j."""
        s = self.state
        fac, v_ab, shown, dv, mu = self.fluid_momentum(group, j, r, r2, sums)
        sums.acc += dv
        sums.mu_max = ti.max(sums.mu_max, ti.abs(mu))
        volume_b = s.mass[j] * (1.0 / s.rho[j])  # the 1/rho_b of momentum_pair
        sums.drho += self.continuity_pair(sums.rho, s.rho[j], volume_b, fac, v_ab, r, r2, group == FLUID_GROUP)
        if ti.static(self.sps):
            tau = s.sps_tau[i] + (s.sps_tau[j] if ti.static(group == FLUID_GROUP) else 0.0)
            sums.acc += self.stress_term(tau, j, fac, r)
            sums.strain -= volume_b * sym_outer(shown, fac * r, self.dim)
        if ti.static(self.shifting):
            sums.grad_c += volume_b * fac * r
            sums.div_r -= volume_b * fac * r2

    @ti.func
    def boundary_particle(self, i):
        """Continuity from the fluid (DBC); none for a particle whose density its mirror node
        gives (sph/boundary/mdbc.py)."""
        s = self.state
        sums = ti.Struct(vel=s.vel[i], rho=s.rho[i], drho=0.0)
        if self.takes_continuity(i, False):
            self.neighbours.of_particle(i, FLUID_GROUP, self.wall_continuity_pair, sums)
        s.drho[i] = sums.drho

    @ti.func
    def wall_continuity_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """A boundary particle's continuity term from fluid particle j (no diffusion)."""
        s = self.state
        fac = self.kernel.grad_factor(r2)
        sums.drho += self.continuity_pair(sums.rho, s.rho[j], s.mass[j] / s.rho[j], fac, sums.vel - s.vel[j],
                                          r, r2, False)

    @ti.func
    def floating_particle(self, i):
        """A floating body's particle: the momentum equation from its fluid neighbours and from
        the boundary particles of other bodies (so walls push it as they push the water: the
        dynamic boundary condition), and continuity from both (a wall it closes in on raises its
        density, hence its pressure), with density diffusion from the fluid (as DualSPHysics
        does for floating particles: what a body's entry pumps into its particles' density
        relaxes towards the water's). Its own body's particles move with it and are left out."""
        s = self.state
        vel_i, rho_i = s.vel[i], s.rho[i]
        sums = ti.Struct(vel=vel_i, rho=rho_i, press=self.eos.pressure(rho_i), c=self.eos.sound_speed(rho_i),
                         body=s.body[i], acc=ti.Vector.zero(s.real, self.dim), drho=0.0)
        for group in ti.static((FLUID_GROUP, BOUNDARY_GROUP)):
            self.neighbours.of_particle(i, group, self.floating_pair, sums)
        s.acc[i] = sums.acc
        s.drho[i] = sums.drho
        ti.atomic_max(self.stats[VEL2], vel_i.norm_sqr())  # the body's speed bounds the time step too

    @ti.func
    def floating_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """Floating particle i's momentum and continuity terms from j, unless j is of its body."""
        s = self.state
        if s.body[j] != sums.body:
            fac = self.kernel.grad_factor(r2)
            v_ab = sums.vel - s.vel[j]
            shown = (s.viscous_velocity(i) if ti.static(group == FLUID_GROUP) else sums.vel) - s.vel[j]
            dv, _ = self.momentum_pair(r, r2, fac, shown, sums.rho, sums.press, sums.c, j, self.visc_boundary)
            sums.acc += dv
            if ti.static(self.sps and group == FLUID_GROUP):  # the water's stress, in balance
                sums.acc += self.stress_term(s.sps_tau[j], j, fac, r)
            sums.drho += self.continuity_pair(sums.rho, s.rho[j], s.mass[j] / s.rho[j], fac, v_ab, r, r2,
                                              group == FLUID_GROUP)

    @ti.kernel
    def _floating_particles(self):
        """With `pairs: symmetric`, the floating particles after the pair loop: they gather their
        own terms (overwriting the continuity shares the fluid added to them)."""
        s = self.state
        for i in range(s.n_fluid[None], s.n_live[None]):
            if self.floating.body_of(i) >= 0:
                self.floating_particle(i)

    @ti.kernel
    def _compute_symmetric(self):
        """`solver.pairs: symmetric`: each fluid particle takes its fluid neighbours in later
        slots (every fluid-fluid pair once) and all its boundary neighbours; the partner's share
        goes by atomics. dv_b = -(m_a/m_b) dv_a; drho_b = rho_b V_a v_ab . grad_a W (+ diffusion
        with a and b swapped)."""
        s = self.state
        for k in range(3):
            self.stats[k] = 0.0
        for i in range(s.n_live[None]):
            s.acc[i] = ti.Vector.zero(s.real, self.dim)
            s.drho[i] = 0.0
            if ti.static(self.sps):
                s.strain[i] = ti.Vector.zero(s.real, self.n_sym)
            if ti.static(self.shifting):
                s.grad_c[i] = ti.Vector.zero(s.real, self.dim)
                s.div_r[i] = 0.0
        ti.loop_config(block_dim=self.block_dim)
        for i in range(s.n_fluid[None]):
            self.fluid_particle_symmetric(i)
        for i in range(s.n_fluid[None]):
            ti.atomic_max(self.stats[ACC2], s.acc[i].norm_sqr())
            ti.atomic_max(self.stats[VEL2], s.vel[i].norm_sqr())

    @ti.func
    def fluid_particle_symmetric(self, i):
        s = self.state
        vel_i, rho_i, mass_i = s.vel[i], s.rho[i], s.mass[i]
        sums = ti.Struct(vel=vel_i, rho=rho_i, mass=mass_i, press=self.eos.pressure(rho_i), c=self.eos.sound_speed(rho_i),
                         volume=mass_i / rho_i, acc=ti.Vector.zero(s.real, self.dim),
                         grad_c=ti.Vector.zero(s.real, self.dim), drho=0.0, mu_max=0.0, div_r=0.0)
        for group in ti.static((FLUID_GROUP, BOUNDARY_GROUP)):
            self.neighbours.of_particle(i, group, self.symmetric_pair, sums, True)
        ti.atomic_add(s.acc[i], sums.acc)
        ti.atomic_add(s.drho[i], sums.drho)
        if ti.static(self.shifting):
            ti.atomic_add(s.grad_c[i], sums.grad_c)
            ti.atomic_add(s.div_r[i], sums.div_r)
        ti.atomic_max(self.stats[MU], sums.mu_max)

    @ti.func
    def takes_continuity(self, j, fluid: ti.template()):
        """Whether particle j's density follows the continuity equation: not a wall particle
        whose density its mirror node gives (sph/boundary/mdbc.py)."""
        takes = True
        if ti.static(not fluid and self.state.has_walls):
            takes = not self.state.has_mirror(j)
        return takes

    @ti.func
    def symmetric_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """The pair (i, j) once: i's terms into `sums`, j's share (a fluid j) by atomics."""
        s = self.state
        fac, v_ab, shown, dv, mu = self.fluid_momentum(group, j, r, r2, sums)
        rho_j = s.rho[j]
        volume_j = s.mass[j] / rho_j
        fluid_pair = ti.static(group == FLUID_GROUP)
        if ti.static(self.sps):  # in dv, so that the partner's share balances it
            dv += self.stress_term(s.sps_tau[i] + (s.sps_tau[j] if fluid_pair else 0.0), j, fac, r)
            ti.atomic_add(s.strain[i], -volume_j * sym_outer(shown, fac * r, self.dim))
            if ti.static(fluid_pair):
                ti.atomic_add(s.strain[j], -sums.volume * sym_outer(v_ab, fac * r, self.dim))
        sums.acc += dv
        sums.mu_max = ti.max(sums.mu_max, ti.abs(mu))
        sums.drho += self.continuity_pair(sums.rho, rho_j, volume_j, fac, v_ab, r, r2, fluid_pair)
        if self.takes_continuity(j, fluid_pair):
            ti.atomic_add(s.drho[j], self.continuity_pair(rho_j, sums.rho, sums.volume, fac, -v_ab, -r, r2,
                                                          fluid_pair))
        if ti.static(fluid_pair):
            ti.atomic_add(s.acc[j], -dv * (sums.mass / s.mass[j]))
        if ti.static(self.shifting):
            sums.grad_c += volume_j * fac * r
            sums.div_r -= volume_j * fac * r2
            if ti.static(fluid_pair):
                ti.atomic_add(s.grad_c[j], -sums.volume * fac * r)
                ti.atomic_add(s.div_r[j], -sums.volume * fac * r2)

    @ti.kernel
    def boundary_forces(self):
        """Force per unit mass that the fluid exerts on each boundary particle, into `acc`
        (the momentum equation with a = the boundary particle: Newton's third law of the fluid's
        own boundary term). Run at gauge times only; PI leaves boundary `acc` alone."""
        s = self.state
        for i in range(s.n_fluid[None], s.n_live[None]):
            rho_i = s.rho[i]
            sums = ti.Struct(vel=s.viscous_velocity(i), rho=rho_i, press=self.eos.pressure(rho_i),
                             c=self.eos.sound_speed(rho_i), acc=ti.Vector.zero(s.real, self.dim))
            self.neighbours.of_particle(i, FLUID_GROUP, self.wall_load_pair, sums)
            s.acc[i] = sums.acc

    @ti.func
    def wall_load_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """The force per unit mass fluid particle j exerts on boundary particle i."""
        s = self.state
        fac = self.kernel.grad_factor(r2)
        dv, _ = self.momentum_pair(r, r2, fac, sums.vel - s.vel[j], sums.rho, sums.press, sums.c, j,
                                   self.visc_boundary)
        sums.acc += dv
        if ti.static(self.sps):  # the water's stress on the wall (none on the water from it)
            sums.acc += self.stress_term(s.sps_tau[j], j, fac, r)
