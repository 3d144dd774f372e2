"""Molteni & Colagrossi's diffusion less its hydrostatic part (Fourtakas, Domínguez, Vacondio &
Rogers 2019, "Local uniform stencil (LUST) boundary condition for arbitrary 3-D boundaries in
parallel smoothed particle hydrodynamics (SPH) models", Computers & Fluids 190): the density jump
rho_a - rho_b less rho^H_a - rho^H_b = rho0 (g . r_ab) / c0^2, the Tait difference to first order
in rho0 |g| |r_ab| / B (below 1e-3 at any resolution of a water case), so that still water under
gravity gets no spurious flux."""
import taichi as ti

from .molteni import Molteni


@ti.data_oriented
class Fourtakas(Molteni):
    name = "fourtakas"
    doc = "Fourtakas et al. (2019): Molteni's without its hydrostatic part"

    def __init__(self, section, params, real):
        super().__init__(section, params, real)
        self.rho0_over_c02 = params.rho0 / params.c0 ** 2
        self.gravity = ti.Vector(list(params.gravity), dt=real)

    @ti.func
    def density_jump(self, rho_a, rho_b, r):
        return rho_a - rho_b - self.rho0_over_c02 * self.gravity.dot(r)
