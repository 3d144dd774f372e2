"""Vorticity of the fluid, for frames and outputs (not part of the step).

omega_a = (curl v)_a = sum_b V_b grad_a W_ab x (v_b - v_a) over fluid and boundary neighbours
(Monaghan 1992, "Smoothed particle hydrodynamics", the SPH curl), with V_b = m_b / rho_b; walls
take part at rest, so the no-slip shear at a wall shows. In 2D omega is the scalar out-of-plane
component; in 3D a vector. Walks the current neighbour list (which must be current, as at any
output time).
"""
import taichi as ti

from .cells import BOUNDARY_GROUP, FLUID_GROUP


@ti.data_oriented
class Vorticity:
    def __init__(self, state, interaction):
        self.state = state
        self.kernel, self.neighbours = interaction.kernel, interaction.neighbours
        self.components = 1 if state.dim == 2 else 3
        self.omega = (ti.field(state.real, state.capacity) if self.components == 1
                      else ti.Vector.field(3, state.real, state.capacity))

    def compute(self):
        """omega of the live fluid particles into `omega` (slot order); boundary slots get 0."""
        self._compute()
        return self.omega

    @ti.func
    def cross(self, a, b):
        out = ti.Vector.zero(self.state.real, self.components)
        if ti.static(self.components == 1):
            out[0] = a[0] * b[1] - a[1] * b[0]
        else:
            out = a.cross(b)
        return out

    @ti.kernel
    def _compute(self):
        s = self.state
        for i in range(s.n_live[None]):
            sums = ti.Struct(vel=s.vel[i], omega=ti.Vector.zero(s.real, self.components))
            if i < s.n_fluid[None]:
                for group in ti.static((FLUID_GROUP, BOUNDARY_GROUP)):
                    self.neighbours.of_particle(i, group, self.pair, sums)
            if ti.static(self.components == 1):
                self.omega[i] = sums.omega[0]
            else:
                self.omega[i] = sums.omega

    @ti.func
    def pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        s = self.state
        grad = self.kernel.grad_factor(r2) * r
        sums.omega += s.mass[j] / s.rho[j] * self.cross(grad, s.vel[j] - sums.vel)
