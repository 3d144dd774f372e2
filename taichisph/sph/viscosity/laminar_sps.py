"""Sub-particle scale (SPS) turbulence, with laminar viscosity (`physics.viscosity.type: laminar_sps`;
Dalrymple & Rogers 2006, "Numerical modeling of water waves with the SPH method", Coastal
Engineering 53; Gotoh et al. 2001 brought the large-eddy closure to particle methods).

PI measures each fluid particle's strain rate S = (G + G^T)/2 from the velocity gradient
G_ij = sum_b V_b (v_b - v_a)_i (grad_a W_ab)_j over its fluid and boundary neighbours (a wall with
the velocity it shows the viscous terms). After PI each fluid particle's stress follows: a
Smagorinsky (1963) eddy viscosity, and an isotropic part with Blin et al.'s constant C_I, as
Dalrymple & Rogers take it:

    tau_ij / rho = nu_t (2 S_ij - 2/3 S_kk delta_ij) - 2/3 C_I dp^2 |S|^2 delta_ij,
    nu_t = (C_s dp)^2 |S|,   |S| = sqrt(2 S_ij S_ij),

kept as tau / rho^2, which the next PI's momentum equation takes as it takes the pressure:
dv_a/dt += sum_b m_b (tau_a / rho_a^2 + tau_b / rho_b^2) . grad_a W_ab over fluid neighbours b; a
wall particle carries no stress (the fluid's own term alone), and a floating body's particle takes
its fluid neighbours' stress, so that the two forces of a pair balance. The stress lags one PI, as
in DualSPHysics (which also puts a factor 2/3 into its eddy viscosity: its C_s = 0.12 acts as
0.12 sqrt(2/3) = 0.098 here).

A symmetric tensor is stored as its independent components (sph/tensors.py).
"""
import taichi as ti

from ...config.schema import Number
from ..state import GHOST, ParticleField
from ..tensors import SYM_COMPONENTS, sym_size
from .laminar import Laminar


@ti.data_oriented
class LaminarSPS(Laminar):
    name = "laminar_sps"
    doc = "laminar with the sub-particle scale turbulence of Dalrymple & Rogers (2006)"
    keys = {**Laminar.keys,
            "smagorinsky": Number(0.12, low=0, doc="Smagorinsky constant C_s: eddy viscosity (C_s dp)^2 |S|"),
            "blin": Number(0.0066, low=0, doc="Blin et al.'s constant C_I of the isotropic stress (2/3) C_I dp^2 |S|^2")}
    stress = True

    @classmethod
    def fields(cls, dim):
        """tau/rho^2, which the next PI reads (carried, and a ghost's is its owner's), and the strain
        rate each PI measures for it (this PI's only)."""
        return (ParticleField("sps_tau", sym_size(dim), carried=True, halo=True),
                ParticleField("strain", sym_size(dim), carried=False, halo=False))

    def __init__(self, section, params, state):
        super().__init__(section, params, state)
        self.closure = SubParticleStress(state, params.dim, params.dp, section.smagorinsky, section.blin)

    def after_interaction(self):
        """The stress from the strain rate the PI just measured."""
        self.closure.update()


@ti.data_oriented
class SubParticleStress:
    def __init__(self, state, dim, dp, smagorinsky, blin):
        self.state, self.dim = state, dim
        self.smagorinsky2 = (smagorinsky * dp) ** 2
        self.blin = 2.0 / 3.0 * blin * dp ** 2  # the isotropic stress over |S|^2

    @ti.kernel
    def update(self):
        """tau / rho^2 of every owned fluid particle from the strain rate its last PI measured
        (ghosts get theirs from their owners)."""
        s = self.state
        pairs = ti.static(SYM_COMPONENTS[self.dim])
        for i in range(s.n_fluid[None]):
            take = True
            if ti.static(s.has_roles):
                take = (s.role[i] & GHOST) == 0
            if take:
                e = s.strain[i]
                norm2, trace = 0.0, 0.0  # |S|^2 = 2 S_ij S_ij, S_kk
                for k in ti.static(range(len(pairs))):
                    a, b = ti.static(pairs[k])
                    norm2 += (2.0 if ti.static(a == b) else 4.0) * e[k] * e[k]
                    if ti.static(a == b):
                        trace += e[k]
                nu_t = self.smagorinsky2 * ti.sqrt(norm2)
                isotropic = -2.0 / 3.0 * nu_t * trace - self.blin * norm2
                tau = 2.0 * nu_t * e
                for k in ti.static(range(len(pairs))):
                    a, b = ti.static(pairs[k])
                    if ti.static(a == b):
                        tau[k] += isotropic
                s.sps_tau[i] = tau / s.rho[i]
