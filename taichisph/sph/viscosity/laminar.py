"""Laminar viscosity (Morris, Fox & Zhu 1997, "Modeling low Reynolds number incompressible flows
using SPH", J. Comput. Phys. 136):

    dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) v_ab / ((rho_a + rho_b)(r^2 + eta^2)),

stable for time steps up to 0.125 h^2/nu."""
import math

import taichi as ti

from ...config.schema import Number
from .model import ViscosityModel


@ti.data_oriented
class Laminar(ViscosityModel):
    name = "laminar"
    doc = "Morris et al. (1997) laminar viscosity"
    keys = {"nu": Number(1e-6, low=0, doc="kinematic viscosity [m^2/s]")}

    def __init__(self, section, params, state):
        super().__init__(section, params, state)
        self.nu, self.h, self.eta2 = section.nu, params.h, params.eta2
        self.four_nu = 4.0 * self.nu

    @classmethod
    def time_step_limit(cls, section, h):
        return 0.125 * h * h / section.nu if section.nu > 0 else math.inf

    @ti.func
    def limit_dt(self, dt):
        limited = dt
        if ti.static(self.nu > 0):
            limited = ti.min(dt, 0.125 * self.h * self.h / self.nu)  # Morris et al. 1997
        return limited

    @ti.func
    def momentum(self, prs, r, r2, fac, v_ab, rho_a, rho_b, c_a, mu, mass_b, scale: ti.template()):
        dv = -mass_b * prs * fac * r
        if ti.static(self.four_nu > 0):
            dv += scale * mass_b * self.four_nu * fac * r2 / ((rho_a + rho_b) * (r2 + self.eta2)) * v_ab
        return dv
