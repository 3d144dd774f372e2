"""Artificial viscosity (Monaghan 1992, "Smoothed particle hydrodynamics", Annu. Rev. Astron.
Astrophys. 30): a bulk viscosity in the pressure term,

    Pi_ab = -alpha cbar_ab mu_ab / rhobar_ab  where v_ab . r_ab < 0 (0 otherwise),

cbar and rhobar the pair's mean sound speed and density, mu_ab = h v_ab . r_ab / (r^2 + eta^2)."""
import taichi as ti

from ...config.schema import Number
from ..eos import Tait
from .model import ViscosityModel


@ti.data_oriented
class Artificial(ViscosityModel):
    name = "artificial"
    doc = "Monaghan (1992) artificial viscosity"
    keys = {"alpha": Number(0.1, low=0, doc="artificial viscosity coefficient")}

    def __init__(self, section, params, state):
        super().__init__(section, params, state)
        self.alpha = section.alpha
        self.eos = Tait(params)

    @ti.func
    def momentum(self, prs, r, r2, fac, v_ab, rho_a, rho_b, c_a, mu, mass_b, scale: ti.template()):
        visc = 0.0
        if ti.static(self.alpha > 0):
            c_b = self.eos.sound_speed(rho_b)
            visc = -scale * self.alpha * (c_a + c_b) * ti.min(mu, 0.0) / (rho_a + rho_b)  # /2 over /2
        return -mass_b * (prs + visc) * fac * r
