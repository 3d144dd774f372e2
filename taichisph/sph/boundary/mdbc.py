"""Modified dynamic boundaries: wall densities from the fluid at mirror nodes (part of PI).

English et al. 2022 ("Modified dynamic boundary conditions (mDBC) for general-purpose smoothed
particle hydrodynamics (SPH)", Computational Particle Mechanics 9; geometry/walls.py places the nodes). At
the start of each step, before the step's first PI, each wall particle b with a mirror node g
(its image across the wall face) takes the density the fluid has at g, extrapolated back to b:

    rho_b = rho_g + (r_b - r_g) . grad rho_g,

with rho_g and grad rho_g from the first-order consistent interpolation over the fluid j near g
(Liu & Liu 2006, "Restoring particle consistency in smoothed particle hydrodynamics", Applied
Numerical Mathematics 56), which stays exact for a linear field however truncated the kernel is
at a free surface or a corner: with d_j = r_j - r_g and V_j = m_j / rho_j, solve

    [ sum V W        sum V W d^T       ] [ rho_g      ]   [ sum m W      ]
    [ sum V grad W   sum V grad W d^T  ] [ grad rho_g ] = [ sum m grad W ]

(3 x 3 in 2D, 4 x 4 in 3D). Where the system is near singular (|det| < DET_LIMIT: few fluid
particles, all to one side) the Shepard average rho_g = sum m W / sum V W stands for both, and a
node with no fluid near gives rho0. The result is kept >= rho0, as the DBC density is, so a wall's
own pressure is never negative; water that is itself in tension is still pulled towards the wall,
since the pair's pressure sum in the momentum equation is then negative (docs/spheric2.md: the
face's upper half).

The velocity a wall particle shows the fluid in the viscous terms (`physics.wall_velocity`; the
continuity term keeps the body's velocity, as under DBC: the flow into the wall is the wall's
density's business, and a mirrored normal velocity there doubles the compression of water
striking a wall, which blew up a dam break's impact on a corner): its body's v_w (0, the
prescribed motion's or a floating body's rigid motion), as with DBC; or from the fluid's velocity
v_g at the node, by the same first-order interpolation (English et al.'s slip conditions):
no_slip, v_b = 2 v_w - v_g, so that the velocity halfway, at the wall face, is the wall's;
free_slip, v_g's part along the face with its normal part mirrored about the wall's,
v_b = v_g - 2 ((v_g - v_w) . n) n (n along the node's offset), so that the wall exerts no shear
and lets no water through. A node with no fluid near shows v_w.

Every live wall particle with a node is updated, another rank's copies too (the halo is wide
enough for their nodes' fluid, parallel/plan.py), so the copies equal their owners' bit for bit.
"""

import taichi as ti

from ..cells import FLUID_GROUP
from .model import WallModel

DET_LIMIT = 1e-3  # |det A| below which the first-order system gives way to Shepard (dimensionless)


@ti.data_oriented
class FirstOrderFit:
    """The first-order consistent interpolation's system at a point over the fluid near it, as
    one (dim + 1) x (dim + 2) matrix [A | b] (the module's docstring: rho_g and grad rho_g solve
    A u = b); with `velocity`, dim more columns b_v whose solutions are each velocity component
    and its gradient; with `in_front`, over the fluid on the side of the plane through the point
    that `normal` points to only (a sensor on a wall face near an edge, which the water round the
    corner does not touch). Its sums add over disjoint sets of fluid particles, so another rank's
    part of a node's fluid adds to it (the gauges' sums)."""

    def __init__(self, state, kernel, neighbours, velocity, in_front):
        self.state, self.kernel, self.neighbours = state, kernel, neighbours
        self.velocity, self.in_front = velocity, in_front
        self.columns = state.dim + 2 + (state.dim if velocity else 0)

    @ti.func
    def system(self, node, normal, behind):
        """[A | b] at `node`; with in_front, over the fluid in front of the plane `behind` the node
        along `normal` (0: the plane through the node)."""
        s = self.state
        fit = ti.Struct(matrix=ti.Matrix.zero(s.real, s.dim + 1, self.columns), normal=normal, behind=behind)
        self.neighbours.around(node, FLUID_GROUP, self.neighbours.support2, -1, self.pair, fit)
        return fit.matrix

    @ti.func
    def solve(self, system, offset, rho, vel):
        """(rho_g - offset . grad rho_g, v_g) from `system` (`offset` = r_g - r_b: the density
        extrapolated from a node to the point it mirrors; 0 for the node's own): the first-order
        solution, or where |det A| < DET_LIMIT the Shepard averages, or where no fluid is near
        `rho` and `vel` (v_g only with `velocity`; `vel` otherwise)."""
        s = self.state
        n = ti.static(s.dim + 1)
        a = ti.Matrix([[system[p, q] for q in range(n)] for p in range(n)])
        b = ti.Vector([system[p, n] for p in range(n)])
        if ti.abs(a.determinant()) >= DET_LIMIT:
            inverse = a.inverse()
            u = inverse @ b
            rho = u[0]
            for p in ti.static(range(s.dim)):
                rho -= u[1 + p] * offset[p]  # (r_b - r_g) . grad rho_g
            if ti.static(self.velocity):
                for c in ti.static(range(s.dim)):
                    vel[c] = 0.0
                    for p in ti.static(range(n)):
                        vel[c] += inverse[0, p] * system[p, n + 1 + c]
        elif a[0, 0] > 0:
            rho = b[0] / a[0, 0]
            if ti.static(self.velocity):
                for c in ti.static(range(s.dim)):
                    vel[c] = system[0, n + 1 + c] / a[0, 0]
        return rho, vel

    @ti.func
    def pair(self, group: ti.template(), i, j, r, r2, fit: ti.template()):
        """Fluid particle j's terms (r = r_g - r_j = -d_j)."""
        s = self.state
        n = ti.static(s.dim + 1)
        near = True
        if ti.static(self.in_front):
            near = r.dot(fit.normal) < fit.behind  # d_j . n > -behind
        if near:
            w = self.kernel.w(r2)
            grad = self.kernel.grad_factor(r2) * r  # grad_g W
            volume = s.mass[j] / s.rho[j]
            fit.matrix[0, n] += s.mass[j] * w
            fit.matrix[0, 0] += volume * w
            for p in ti.static(range(s.dim)):
                fit.matrix[1 + p, n] += s.mass[j] * grad[p]
                fit.matrix[1 + p, 0] += volume * grad[p]
                fit.matrix[0, 1 + p] -= volume * w * r[p]
                for q in ti.static(range(s.dim)):
                    fit.matrix[1 + p, 1 + q] -= volume * grad[p] * r[q]
            if ti.static(self.velocity):
                for c in ti.static(range(s.dim)):
                    fit.matrix[0, n + 1 + c] += volume * s.vel[j][c] * w
                    for p in ti.static(range(s.dim)):
                        fit.matrix[1 + p, n + 1 + c] += volume * s.vel[j][c] * grad[p]


@ti.data_oriented
class WallDensity:
    def __init__(self, state, forces, integrator):
        """`forces`: PI (sph/forces.py), whose kernel and neighbour walk this pass shares;
        `integrator`: its set_wall_density keeps the result >= rho0 and counts failures."""
        self.state, self.integrator = state, integrator
        self.dim = forces.dim
        self.rho0 = forces.rho0
        self.slip = forces.p.wall_velocity
        self.fit = FirstOrderFit(state, forces.kernel, forces.neighbours, state.has_slip, False)

    @ti.kernel
    def update(self):
        s = self.state
        for i in range(s.n_fluid[None], s.n_live[None]):
            if s.has_mirror(i):
                system = self.fit.system(s.pos[i] + s.wall[i], s.wall[i], 0.0)
                # the node's fluid velocity (with slip), the wall's where no fluid is near
                rho, v_g = self.fit.solve(system, s.wall[i], self.rho0, s.vel[i])
                self.integrator.set_wall_density(i, rho)
                if ti.static(s.has_slip):
                    s.wall_vel[i] = self.shown_velocity(s.vel[i], v_g, s.wall[i])

    @ti.func
    def shown_velocity(self, v_w, v_g, offset):
        """The velocity a wall particle moving at v_w shows the fluid, from the fluid's v_g at its
        node (`offset` from it): the module's docstring."""
        shown = 2.0 * v_w - v_g
        if ti.static(self.slip == "free_slip"):
            normal = offset.normalized()
            shown = v_g - 2.0 * (v_g - v_w).dot(normal) * normal
        return shown


class ModifiedDynamicBoundaries(WallModel):
    name = "mdbc"
    doc = ("extrapolated from the fluid at mirror nodes across the wall face (modified DBC, English et al. "
           "2022; boxes, tanks, meshes, terrain, floating bodies too)")
    mirror_nodes = True

    @classmethod
    def wall_pass(cls, state, forces, integrator):
        return WallDensity(state, forces, integrator)
