"""The equation of state (Tait; Monaghan 1994, Batchelor 1967; docs/formulation.md):

    P = B ((rho/rho0)^gamma - 1),   c = c0 (rho/rho0)^((gamma-1)/2),   B = c0^2 rho0 / gamma,

with gamma = 7 by multiplication, not pow."""
import taichi as ti


@ti.data_oriented
class Tait:
    def __init__(self, params):
        self.inv_rho0, self.gamma = 1.0 / params.rho0, params.gamma
        self.c0, self.eos_b = params.c0, params.eos_b

    @ti.func
    def density_ratio_power(self, rho, exponent: ti.template()):
        x = rho * self.inv_rho0
        value = 0.0
        if ti.static(self.gamma == 7.0):  # (rho/rho0)^7 and ^3 by multiplication
            x2 = x * x
            value = x2 * x if ti.static(exponent == 3) else x2 * x2 * x2 * x
        else:
            value = ti.pow(x, (self.gamma - 1.0) * 0.5 if ti.static(exponent == 3) else self.gamma)
        return value

    @ti.func
    def pressure(self, rho):
        return self.eos_b * (self.density_ratio_power(rho, 7) - 1.0)

    @ti.func
    def sound_speed(self, rho):
        return self.c0 * self.density_ratio_power(rho, 3)
