"""The delta-SPH density diffusion of Molteni & Colagrossi (2009, "A simple procedure to improve
the pressure evaluation in hydrodynamic context using the SPH", Comput. Phys. Commun. 180):

    drho_a/dt += 2 delta h c0 sum_b (rho_a - rho_b) (r_ab . grad_a W_ab) / (r^2 + eta^2) m_b/rho_b

over fluid neighbours b."""
import taichi as ti

from ...config.schema import Number
from .model import DiffusionModel


@ti.data_oriented
class Molteni(DiffusionModel):
    name = "molteni"
    doc = "delta-SPH of Molteni & Colagrossi (2009)"
    keys = {"delta": Number(0.1, low=0, high=1, doc="diffusion coefficient delta")}

    def __init__(self, section, params, real):
        super().__init__(section, params, real)
        self.coefficient = 2.0 * section.delta * params.h * params.c0
        self.active = self.coefficient > 0
        self.eta2 = params.eta2

    @ti.func
    def density_jump(self, rho_a, rho_b, r):
        return rho_a - rho_b

    @ti.func
    def continuity(self, rho_a, rho_b, r, r2, fac, volume_b):
        return self.coefficient * self.density_jump(rho_a, rho_b, r) * fac * r2 / (r2 + self.eta2) * volume_b
