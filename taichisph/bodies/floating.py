"""Floating bodies: rigid blocks of boundary particles that the water and gravity move.

Every PI gives each floating particle the force per unit mass of its fluid neighbours and of the
other bodies' boundary particles (sph/forces.py: the momentum equation with a = the floating
particle, so walls push a body as they push the water, the dynamic boundary condition of Crespo
et al. 2007, as DualSPHysics does). The body's force and torque about its centre of mass c,
    F = sum_i m_i a_i,    T = sum_i (x_i - c) x m_i a_i,
are summed on the device in fixed point: each particle's share is rounded to a whole number of
quanta (2^-30 of a particle's weight; times the domain's diagonal for torques) and the integers
added. Integer sums do not depend on the order of the additions, so a run repeats bit for bit and
R ranks sum to one rank's result exactly. Then, with M the body's mass and L its angular momentum,
    M dV/dt = F + M g,    dL/dt = T,    omega = R I_b^-1 R^T L  (omega = L / I in 2D),
integrated with the case's integrator: symplectic, a half step with the loads at t^n (predictor)
and a full step with those at t^{n+1/2} (corrector); verlet, one step with the loads at t^n. The
rotation turns by R <- exp(dt [omega_mid]x) R (Rodrigues' formula), omega_mid at the half step,
and is re-orthonormalised; integrating L, not omega, keeps it exact when no torque acts.
Constraints zero the acceleration along the locked axes and the rotation about them (3D: omega
from the inertia restricted to the free axes). The particles are then placed rigidly,
    x_i = c + R (x_i^0 - c^0),    v_i = V + omega x (x_i - c),
so the fluid sees v_a - v_body in its pair terms. The body state is f64 whatever the precision.

Mass: `mass`, or `density` times the volume the body's particles stand for (a filled box's own, its
rows spanning it evenly, shapes.even_rows; dp^dim each otherwise); centre: `centre` or the
particles' centroid; I_b: `inertia`, or from the particles about the centre, each particle a cell
of side dp (its own m dp^2 / 6 added): exact for a filled box whose sides are whole numbers of dp.
"""

import math

import numpy as np
import taichi as ti

from ..geometry.roles import FLOATING_ROLE
QUANTUM_BITS = 30  # a load quantum is 2^-30 of a particle's weight


def mass_properties(body, pos, dp, dim):
    """(mass, centre of mass, inertia about it: a number in 2D, 3x3 in 3D) of a floating body
    from its particles `pos` (N, dim), unless the case gives them."""
    n = len(pos)
    mass = body.mass if body.mass is not None else body.density * particle_volume(body.shape, n, dp, dim)
    centre = np.asarray(body.centre if body.centre is not None else pos.mean(axis=0), dtype=np.float64)
    if body.inertia is not None:
        return mass, centre, (float(body.inertia) if dim == 2 else np.asarray(body.inertia, dtype=np.float64))
    m = mass / n
    r = pos - centre
    own = m * dp * dp / 6.0  # a square (cube) of side dp about its own centre, about any axis
    if dim == 2:
        return mass, centre, float(m * (r * r).sum() + n * own)
    inertia = m * ((r * r).sum() * np.eye(3) - r.T @ r) + n * own * np.eye(3)
    return mass, centre, inertia


def particle_volume(shape, n, dp, dim):
    """The volume that the n particles of a solid `shape` stand for: a filled box's own (its rows
    span each side evenly, and the fluid keeps clear of its faces), dp^dim each otherwise. A mesh's
    particles are the nodes inside it of the case's lattice, the fluid's too where its boxes' corners
    lie on it (shapes.MeshShape), so their cells are the very room the fluid leaves it: a body of
    the water's density then displaces its own mass, where the surface's volume would differ from
    that room by the staircase of the lattice."""
    if shape.kind == "box" and not shape.layers:
        return float(np.prod(np.subtract(shape.max, shape.min)))
    return n * dp ** dim


@ti.data_oriented
class FloatingBodies:
    """Every floating body of a case: its state on the device, the per-body loads, the rigid-body
    steps the integrators call and the placement of its particles."""

    def __init__(self, case, state, points, rho0):
        """`points`: {geometry index: its particles' initial positions} of every floating body."""
        self.state, self.dim = state, case.dim
        self.indices = [k for k, b in enumerate(case.geometry) if b.role == FLOATING_ROLE]
        self.active = bool(self.indices)
        self.n = n = max(1, len(self.indices))
        dim = self.dim
        self.rot = 1 if dim == 2 else 3  # components of a torque, an angular velocity
        f64 = ti.f64
        self.slot = ti.field(ti.i32, max(1, len(case.geometry)))   # geometry index -> body, or -1
        self.mass = ti.field(f64, n)
        self.origin = ti.Vector.field(dim, f64, n)                  # centre of mass at t = 0
        self.free = ti.Vector.field(dim, f64, n)                    # 1 along the axes it may move
        self.turns = ti.Vector.field(self.rot, f64, n)              # 1 about the axes it may turn
        self.centre = ti.Vector.field(dim, f64, n)
        self.velocity = ti.Vector.field(dim, f64, n)
        self.centre_n = ti.Vector.field(dim, f64, n)               # the symplectic step's t^n values
        self.velocity_n = ti.Vector.field(dim, f64, n)
        if dim == 2:
            self.inertia = ti.field(f64, n)
            self.angle = ti.field(f64, n)
            self.angle_n = ti.field(f64, n)
            self.spin = ti.field(f64, n)          # angular momentum L
            self.spin_n = ti.field(f64, n)
            self.omega = ti.field(f64, n)
        else:
            self.inertia = ti.Matrix.field(3, 3, f64, n)            # I_b, in the initial orientation
            self.inv_inertia = ti.Matrix.field(3, 3, f64, n)
            self.rotation = ti.Matrix.field(3, 3, f64, n)
            self.rotation_n = ti.Matrix.field(3, 3, f64, n)
            self.spin = ti.Vector.field(3, f64, n)
            self.spin_n = ti.Vector.field(3, f64, n)
            self.omega = ti.Vector.field(3, f64, n)
        self.loads = ti.field(ti.i64, (n, dim + self.rot))         # force and torque, in quanta
        weight = rho0 * case.dp ** dim * max(math.sqrt(sum(g * g for g in case.physics.gravity)), 1.0)
        diagonal = math.sqrt(sum((b - a) ** 2 for a, b in zip(case.domain.min, case.domain.max)))
        self.force_quantum = weight * 2.0 ** -QUANTUM_BITS
        self.torque_quantum = self.force_quantum * diagonal
        self.gravity = [float(g) for g in case.physics.gravity]
        self.properties = {}
        self._set_up(case, points)

    def _set_up(self, case, points):
        slot = np.full(self.slot.shape[0], -1, np.int32)
        dim = self.dim
        for k, index in enumerate(self.indices):
            body = case.geometry[index]
            slot[index] = k
            mass, centre, inertia = mass_properties(body, points[index], case.dp, dim)
            self.properties[index] = (mass, centre, inertia)
            self.mass[k] = mass
            self.origin[k] = centre.tolist()
            self.centre[k] = centre.tolist()
            self.velocity[k] = body.velocity or [0.0] * dim
            self.free[k] = body.translate
            self.turns[k] = body.rotate
            if dim == 2:
                self.inertia[k] = inertia
                self.angle[k] = 0.0
                omega = body.omega * body.rotate[0]
                self.omega[k] = omega
                self.spin[k] = inertia * omega
            else:
                self.inertia[k] = inertia.tolist()
                self.inv_inertia[k] = np.linalg.inv(inertia).tolist()
                self.rotation[k] = np.eye(3).tolist()
                omega = np.asarray(body.omega) * np.asarray(body.rotate)
                self.omega[k] = omega.tolist()
                self.spin[k] = (inertia @ omega).tolist()
        self.slot.from_numpy(slot)

    # ------------------------------------------------------------------ the body's rules
    @ti.func
    def body_of(self, i):
        """The body slot of particle i, or -1 when it is not a floating particle."""
        return self.slot[self.state.body[i]]

    @ti.func
    def force_and_torque(self, k):
        """The loads of body k, from quanta to N and N m (2D torque: a number)."""
        f = ti.Vector.zero(ti.f64, self.dim)
        t = ti.Vector.zero(ti.f64, self.rot)
        for a in ti.static(range(self.dim)):
            f[a] = ti.cast(self.loads[k, a], ti.f64) * self.force_quantum
        for a in ti.static(range(self.rot)):
            t[a] = ti.cast(self.loads[k, self.dim + a], ti.f64) * self.torque_quantum * self.turns[k][a]
        return f, t

    @ti.func
    def acceleration(self, k, force):
        return (force / self.mass[k] + ti.Vector(self.gravity, dt=ti.f64)) * self.free[k]

    @ti.func
    def angular_velocity(self, k, rotation, spin):
        """omega from the angular momentum: R I_b^-1 R^T L, or with locked axes the inertia
        restricted to the free ones (a locked axis then has unit inertia and no momentum)."""
        free = self.turns[k]
        w = rotation @ self.inv_inertia[k] @ rotation.transpose() @ spin
        if free.sum() < 3:
            lock = ti.Matrix.identity(ti.f64, 3) - _diagonal(free)
            restricted = _diagonal(free) @ rotation @ self.inertia[k] @ rotation.transpose() @ _diagonal(free) + lock
            w = free * (restricted.inverse() @ (free * spin))
        return w

    @ti.func
    def place(self, i):
        """Put particle i where its body's state says, if it belongs to a floating body."""
        if ti.static(self.active):
            k = self.body_of(i)
            if k >= 0:
                s = self.state
                arm = self.turned(k, ti.cast(s.pos_ref[i], ti.f64) - self.origin[k])
                spun = ti.Vector.zero(ti.f64, self.dim)
                if ti.static(self.dim == 2):
                    spun = self.omega[k] * ti.Vector([-arm[1], arm[0]], dt=ti.f64)
                else:
                    spun = self.omega[k].cross(arm)
                s.pos[i] = ti.cast(self.centre[k] + arm, s.real)
                s.vel[i] = ti.cast(self.velocity[k] + spun, s.real)
                if ti.static(s.has_walls):  # its mirror nodes turn with it (modified dynamic boundaries)
                    s.wall[i] = ti.cast(self.turned(k, ti.cast(s.wall_ref[i], ti.f64)), s.real)

    @ti.func
    def turned(self, k, r):
        """r (f64) turned by body k's rotation."""
        out = r
        if ti.static(self.dim == 2):
            c, sn = ti.cos(self.angle[k]), ti.sin(self.angle[k])
            out = ti.Vector([c * r[0] - sn * r[1], sn * r[0] + c * r[1]], dt=ti.f64)
        else:
            out = self.rotation[k] @ r
        return out

    # ------------------------------------------------------------------ kernels
    @ti.kernel
    def place_all(self):
        """Every floating particle from its body's state (a run's start: their initial velocities)."""
        s = self.state
        for i in range(s.n_fluid[None], s.n_live[None]):
            self.place(i)

    @ti.kernel
    def reduce_loads(self):
        """Each body's force and torque about its centre, from its particles' PI forces (m_i a_i),
        in whole quanta (the sum is then independent of the order of the additions)."""
        s = self.state
        for k, c in self.loads:
            self.loads[k, c] = 0
        for i in range(s.n_fluid[None], s.n_live[None]):
            k = self.body_of(i)
            if k >= 0 and not s.is_ghost(i):
                f = ti.cast(s.mass[i] * s.acc[i], ti.f64)
                r = ti.cast(s.pos[i], ti.f64) - self.centre[k]
                torque = ti.Vector.zero(ti.f64, self.rot)
                if ti.static(self.dim == 2):
                    torque[0] = r[0] * f[1] - r[1] * f[0]
                else:
                    torque = r.cross(f)
                for a in ti.static(range(self.dim)):
                    ti.atomic_add(self.loads[k, a], ti.cast(ti.round(f[a] / self.force_quantum), ti.i64))
                for a in ti.static(range(self.rot)):
                    ti.atomic_add(self.loads[k, self.dim + a],
                                  ti.cast(ti.round(torque[a] / self.torque_quantum), ti.i64))

    def gather_loads(self, domain):
        """The loads of this PI on every body, summed over ranks (exact: integers)."""
        if self.active:
            self.reduce_loads()
            domain.sum_field(self.loads)

    # ------------------------------------------------------------------ host side
    def states(self):
        """{geometry index: (centre, velocity, rotation, omega)} of every floating body as numpy:
        rotation an angle in 2D, a 3x3 matrix in 3D; omega a number in 2D, a vector in 3D."""
        if not self.active:
            return {}
        centre, velocity, omega = self.centre.to_numpy(), self.velocity.to_numpy(), self.omega.to_numpy()
        rotation = self.angle.to_numpy() if self.dim == 2 else self.rotation.to_numpy()
        out = {}
        for k, index in enumerate(self.indices):
            turn = float(rotation[k]) if self.dim == 2 else rotation[k]
            spin = float(omega[k]) if self.dim == 2 else omega[k]
            out[index] = (centre[k], velocity[k], turn, spin)
        return out

    def save(self):
        """The bodies' state for a checkpoint (f64 arrays, exact)."""
        if not self.active:
            return {}
        rotation = self.angle if self.dim == 2 else self.rotation
        return {f"floating_{name}": field.to_numpy() for name, field in
                (("centre", self.centre), ("velocity", self.velocity), ("rotation", rotation),
                 ("spin", self.spin), ("omega", self.omega))}

    def load(self, arrays):
        """Inverse of `save`."""
        if not self.active:
            return
        rotation = self.angle if self.dim == 2 else self.rotation
        for name, field in (("centre", self.centre), ("velocity", self.velocity), ("rotation", rotation),
                            ("spin", self.spin), ("omega", self.omega)):
            field.from_numpy(arrays[f"floating_{name}"])


@ti.func
def _diagonal(v):
    return ti.Matrix([[v[0], 0.0, 0.0], [0.0, v[1], 0.0], [0.0, 0.0, v[2]]], dt=ti.f64)
