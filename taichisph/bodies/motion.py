"""Prescribed motion of boundary bodies, evaluated on the device from the simulated time.

A moving body's particle sits at
    x(t) = c + D(t) + R(theta(t)) (x_ref - c),     v(t) = D'(t) + theta'(t) a x (x(t) - c - D(t)),
x_ref its place at t = 0, c the centre of the body's rotations, a their unit axis (z in 2D), D the
sum of the body's translations and theta the sum of its rotation angles (config/motion.py: each
motion acts during [start, stop) and holds what it did afterwards). Positions follow the law
exactly (to the rounding of the run's precision: its constants are of that precision, the clock and
the law's arithmetic f64), never integrated from forces; velocities are the law's derivative, so the
pair terms see v_a - v_wall. SU places the particles at the times of its stages (symplectic:
t + dt/2, then t + dt); nothing is read back from the device.

Wavemakers make first-order regular waves: the paddle's surface displacement is
X(t) = r(t) S/2 sin(omega t + phase), S = H / (H/S) from theory/waves.py, r(t) = (1 - cos(pi t / T_r)) / 2
for t < T_r = ramp x period (then 1), plus Madsen's second harmonic for `order: 2` (piston); for
an irregular sea (`piston_spectrum`, `flap_spectrum`) X is the sum of such motions over the
spectrum's components, T_r in peak periods; a focused group (`piston_focused`, `flap_focused`)
is such a sum whose phases bring every crest to one place at one time. A flap turns about its hinge by atan(X / l), l the
hinge's depth below the still-water surface. A `solitary` piston pushes out one solitary wave
by Goring's law (theory/waves.py) and stays where its stroke ends. An absorbing piston
(`absorb: true`) adds the correction of bodies/absorption.py, X_c(t0) + U_c (t - t0), which the
driver sets from the water between steps (the one state a motion reads besides the clock).
"""

import math

import numpy as np
import taichi as ti

from ..sph.series import Series
from ..theory import waves


@ti.data_oriented
class Segment:
    """One motion of a body: its translation D(tau) and angle theta(tau), tau = t - start while
    active, with their derivatives. Subclasses give `law(tau)` -> (D, D', theta, theta')."""

    def __init__(self, spec, dim):
        self.dim = dim
        self.start = float(spec.start)
        self.stop = float(spec.stop) if spec.stop is not None else 1e30

    @ti.func
    def evaluate(self, t):
        tau = ti.min(ti.max(t, self.start), self.stop) - self.start
        d, v, angle, omega = self.law(tau)
        if t < self.start or t >= self.stop:  # before: at rest; after: held where it stopped
            v = ti.Vector.zero(ti.f64, self.dim)
            omega = ti.cast(0.0, ti.f64)
        return d, v, angle, omega


@ti.data_oriented
class Linear(Segment):
    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.velocity, self.acceleration = list(spec.velocity), list(spec.acceleration)

    @ti.func
    def law(self, tau):
        v0 = ti.Vector(self.velocity, dt=ti.f64)
        a = ti.Vector(self.acceleration, dt=ti.f64)
        return v0 * tau + 0.5 * a * tau * tau, v0 + a * tau, 0.0, 0.0


@ti.data_oriented
class Rotation(Segment):
    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.omega, self.alpha = float(spec.omega), float(spec.acceleration)

    @ti.func
    def law(self, tau):
        zero = ti.Vector.zero(ti.f64, self.dim)
        return zero, zero, self.omega * tau + 0.5 * self.alpha * tau * tau, self.omega + self.alpha * tau


@ti.data_oriented
class Sinusoidal(Segment):
    """A sin(omega tau + phase) - A sin(phase): no jump at the start."""

    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.w, self.phase = 2 * math.pi / spec.period, float(spec.phase)
        self.rotates = spec.angle is not None
        self.amplitude = [0.0] * dim if self.rotates else list(spec.amplitude)
        self.angle = float(spec.angle) if self.rotates else 0.0

    @ti.func
    def law(self, tau):
        s = ti.sin(self.w * tau + self.phase) - ti.sin(self.phase)
        c = self.w * ti.cos(self.w * tau + self.phase)
        amp = ti.Vector(self.amplitude, dt=ti.f64)
        return amp * s, amp * c, self.angle * s, self.angle * c


@ti.data_oriented
class Table(Segment):
    """Linear interpolation in a table of (time, displacement) or (time, angle), relative to the
    first row; held at the last row."""

    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.rotates = spec.of == "angle"
        values = np.asarray(spec.values, dtype=np.float64)
        self.series = Series(spec.times, values - values[0])

    @ti.func
    def law(self, tau):
        value, slope = self.series.at(self.start + tau)
        d = ti.Vector.zero(ti.f64, self.dim)
        v = ti.Vector.zero(ti.f64, self.dim)
        angle, omega = ti.cast(0.0, ti.f64), ti.cast(0.0, ti.f64)
        if ti.static(self.rotates):
            angle, omega = value[0], slope[0]
        else:
            d, v = value, slope
        return d, v, angle, omega


@ti.data_oriented
class Wavemaker(Segment):
    """A piston (a translation along x) or a flap (a rotation about its hinge) for regular waves.
    Subclasses give other surface displacements through `paddle(tau)`."""

    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.flap = spec.type.startswith("flap")
        self.hinge_depth = (spec.hinge_depth or spec.depth) if self.flap else None
        period = self.ramp_period(spec)
        self.ramp_time = spec.ramp * period
        self.ramp_rate = math.pi / self.ramp_time if self.ramp_time > 0 else 0.0
        # a flap's positive surface displacement (towards +x) turns it clockwise seen along +z in 2D
        self.turn = -1.0 if dim == 2 else 1.0
        self.absorbs = spec.absorb
        self.correction = ti.field(ti.f64, 3) if self.absorbs else None  # X_c(t0), U_c, t0
        self.prepare_paddle(spec)

    def correct(self, displacement, velocity, since):
        """The absorbing correction from time `since` on (bodies/absorption.py)."""
        self.correction.from_numpy(np.array([displacement, velocity, since], dtype=np.float64))

    def ramp_period(self, spec):
        """The period `ramp` counts in."""
        return spec.period

    def prepare_paddle(self, spec):
        """The constants of the paddle's displacement."""
        k = waves.wavenumber(spec.period, spec.depth)
        ratio = waves.height_over_stroke(k, spec.depth, self.hinge_depth)
        self.stroke = spec.wave_height / ratio
        self.w, self.phase = 2 * math.pi / spec.period, float(spec.phase)
        self.second = (waves.madsen_second_order(spec.wave_height, k, spec.depth, ratio)
                       if not self.flap and spec.order == 2 else 0.0)

    @ti.func
    def paddle(self, tau):
        """The paddle's surface displacement before the ramp, and its rate."""
        arg = self.w * tau + self.phase
        x = 0.5 * self.stroke * ti.sin(arg) + self.second * ti.sin(2.0 * arg)
        dx = 0.5 * self.stroke * self.w * ti.cos(arg) + 2.0 * self.w * self.second * ti.cos(2.0 * arg)
        return x, dx

    @ti.func
    def ramp(self, tau):
        r, dr = ti.cast(1.0, ti.f64), ti.cast(0.0, ti.f64)
        if tau < self.ramp_time:
            x = self.ramp_rate
            r = 0.5 * (1.0 - ti.cos(x * tau))
            dr = 0.5 * x * ti.sin(x * tau)
        return r, dr

    @ti.func
    def law(self, tau):
        r, dr = self.ramp(tau)
        x, dx = self.paddle(tau)
        surface, speed = r * x, dr * x + r * dx
        if ti.static(self.absorbs):
            u = self.correction[1]
            surface += self.correction[0] + u * (self.start + tau - self.correction[2])
            speed += u
        d = ti.Vector.zero(ti.f64, self.dim)
        v = ti.Vector.zero(ti.f64, self.dim)
        angle, omega = ti.cast(0.0, ti.f64), ti.cast(0.0, ti.f64)
        if ti.static(self.flap):
            l = self.hinge_depth
            angle = self.turn * ti.atan2(surface, l)
            omega = self.turn * l * speed / (l * l + surface * surface)
        else:
            d[0], v[0] = surface, speed
        return d, v, angle, omega


@ti.data_oriented
class SpectrumWavemaker(Wavemaker):
    """A piston or flap for an irregular sea from a JONSWAP spectrum (waves.sea_components) or a
    focused wave group (waves.focused_components): the surface displacement is the sum over the
    components of a / (H/S)(k) sin(omega tau + phase)."""

    def ramp_period(self, spec):
        return spec.peak_period

    def prepare_paddle(self, spec):
        if spec.type.endswith("_focused"):
            omega, amplitude, phase = waves.focused_components(
                spec.focus_amplitude, spec.peak_period, spec.gamma, spec.components, spec.frequency_range,
                spec.focus_distance, spec.focus_time, spec.depth)
        else:
            omega, amplitude, phase = waves.sea_components(spec.significant_height, spec.peak_period, spec.gamma,
                                                           spec.components, spec.frequency_range, spec.seed)
        ratio = [waves.height_over_stroke(waves.wavenumber(2 * math.pi / w, spec.depth), spec.depth,
                                          self.hinge_depth) for w in omega]
        self.n = len(omega)
        self.components = ti.Vector.field(3, ti.f64, self.n)  # (paddle amplitude, omega, phase) of each
        self.components.from_numpy(np.column_stack([amplitude / np.array(ratio), omega, phase]))

    @ti.func
    def paddle(self, tau):
        x, dx = ti.cast(0.0, ti.f64), ti.cast(0.0, ti.f64)
        for j in range(self.n):
            a, w, phase = self.components[j][0], self.components[j][1], self.components[j][2]
            x += a * ti.sin(w * tau + phase)
            dx += a * w * ti.cos(w * tau + phase)
        return x, dx


@ti.data_oriented
class SolitaryPiston(Segment):
    """Goring's piston for a solitary wave (theory/waves.py): X = S/2 (1 + tanh(kappa u)) less its
    value at the start, u from c (tau - t_c) = u + S/2 tanh(kappa u) by Newton's method (its
    derivative lies between 1 and 1 + H/d), dX/dt = c eta / (d + eta), eta = H sech^2(kappa u)."""

    NEWTON = 12  # iterations: from u = c (tau - t_c) the error shrinks below 1e-15 of the stroke

    def __init__(self, spec, dim):
        super().__init__(spec, dim)
        self.kappa, self.c, stroke, self.t_crest = waves.solitary_piston(spec.wave_height, spec.depth)
        self.half, self.height, self.depth = 0.5 * stroke, float(spec.wave_height), float(spec.depth)
        self.x0 = self.half * (1.0 - math.tanh(waves.SOLITARY_TAIL))

    @ti.func
    def law(self, tau):
        target = self.c * (tau - self.t_crest)
        u = target
        for _ in range(self.NEWTON):
            th = ti.tanh(self.kappa * u)
            u -= (u + self.half * th - target) / (1.0 + self.half * self.kappa * (1.0 - th * th))
        th = ti.tanh(self.kappa * u)
        eta = self.height * (1.0 - th * th)
        d = ti.Vector.zero(ti.f64, self.dim)
        v = ti.Vector.zero(ti.f64, self.dim)
        d[0] = self.half * (1.0 + th) - self.x0
        v[0] = self.c * eta / (self.depth + eta)
        return d, v, ti.cast(0.0, ti.f64), ti.cast(0.0, ti.f64)


SEGMENTS = {"linear": Linear, "rotation": Rotation, "sinusoidal": Sinusoidal, "table": Table,
            "piston": Wavemaker, "flap": Wavemaker,
            "piston_spectrum": SpectrumWavemaker, "flap_spectrum": SpectrumWavemaker,
            "piston_focused": SpectrumWavemaker, "flap_focused": SpectrumWavemaker,
            "solitary": SolitaryPiston}


@ti.data_oriented
class BodyMotion:
    """The motion of one body (geometry entry `index`): its segments, centre and axis."""

    def __init__(self, index, body, dim):
        self.index, self.dim = index, dim
        self.segments = [SEGMENTS[m.type](m, dim) for m in body.motion]
        rotation = next((m for m in body.motion if m.rotates), None)
        self.rotates = rotation is not None
        self.centre = list(rotation.centre) if rotation else [0.0] * dim
        self.axis = list(rotation.axis) if rotation else [0.0, 0.0, 1.0]

    @ti.func
    def state(self, t):
        """(D, D', theta, theta') at time t: the sums over the segments."""
        d = ti.Vector.zero(ti.f64, self.dim)
        v = ti.Vector.zero(ti.f64, self.dim)
        angle, omega = ti.cast(0.0, ti.f64), ti.cast(0.0, ti.f64)
        for seg in ti.static(self.segments):
            sd, sv, sa, so = seg.evaluate(t)
            d += sd
            v += sv
            angle += sa
            omega += so
        return d, v, angle, omega

    @ti.func
    def rotate(self, r, angle):
        """R(angle) r about the body's axis (Rodrigues' formula; in 2D about z)."""
        c, s = ti.cos(angle), ti.sin(angle)
        out = r
        if ti.static(self.dim == 2):
            out = ti.Vector([c * r[0] - s * r[1], s * r[0] + c * r[1]], dt=ti.f64)
        else:
            a = ti.Vector(self.axis, dt=ti.f64)
            out = r * c + a.cross(r) * s + a * a.dot(r) * (1.0 - c)
        return out

    @ti.func
    def spin(self, omega, r):
        """omega a x r (in 2D, omega z x r)."""
        out = r
        if ti.static(self.dim == 2):
            out = ti.Vector([-omega * r[1], omega * r[0]], dt=ti.f64)
        else:
            out = omega * ti.Vector(self.axis, dt=ti.f64).cross(r)
        return out

    @ti.func
    def place(self, ref, t):
        """(position, velocity) at time t of the body point whose place at t = 0 is `ref`."""
        d, v, angle, omega = self.state(t)
        c = ti.Vector(self.centre, dt=ti.f64)
        arm = self.rotate(ti.cast(ref, ti.f64) - c, angle)
        return c + d + arm, v + self.spin(omega, arm)


@ti.data_oriented
class Motions:
    """Every moving body of a case; `move(i, t)` places particle i if it belongs to one.
    `centroids`: {geometry index: the body's centroid at t = 0}, the point `states` reports."""

    def __init__(self, case, state, centroids):
        self.state, self.dim = state, case.dim
        self.bodies = [BodyMotion(k, b, case.dim) for k, b in enumerate(case.geometry) if b.motion]
        self.active = bool(self.bodies)
        self.centroids = [list(map(float, centroids[body.index])) for body in self.bodies]
        d = case.dim
        self.columns = 2 * d + 2 + d * d  # centre, velocity, angle, angular velocity, rotation matrix
        self.reported = ti.field(ti.f64, (max(1, len(self.bodies)), self.columns))

    @ti.func
    def move(self, i, t):
        """Set the position and velocity of particle i (a boundary particle) at time t, if its
        body moves."""
        if ti.static(self.active):
            s = self.state
            b = s.body[i]
            for body in ti.static(self.bodies):
                if b == body.index:
                    pos, vel = body.place(s.pos_ref[i], t)
                    s.pos[i] = ti.cast(pos, s.real)
                    s.vel[i] = ti.cast(vel, s.real)
                    if ti.static(s.has_walls and body.rotates):  # its mirror nodes turn with it
                        _, _, angle, _ = body.state(t)
                        s.wall[i] = ti.cast(body.rotate(ti.cast(s.wall_ref[i], ti.f64), angle), s.real)

    @ti.kernel
    def place_all(self, t: ti.f64):
        """Every moving particle at time t (the start of a run)."""
        s = self.state
        for i in range(s.n_fluid[None], s.n_live[None]):
            self.move(i, t)

    @ti.kernel
    def _report(self, t: ti.f64):
        d = ti.static(self.dim)
        for k in ti.static(range(len(self.bodies))):
            body = self.bodies[k]
            centre, velocity = body.place(ti.Vector(self.centroids[k], dt=ti.f64), t)
            _, _, angle, omega = body.state(t)
            for a in ti.static(range(d)):
                self.reported[k, a] = centre[a]
                self.reported[k, d + a] = velocity[a]
            self.reported[k, 2 * d] = angle
            self.reported[k, 2 * d + 1] = omega
            for col in ti.static(range(d)):
                unit = ti.Vector.zero(ti.f64, d)
                unit[col] = 1.0
                turned = body.rotate(unit, angle)
                for row in ti.static(range(d)):
                    self.reported[k, 2 * d + 2 + row * d + col] = turned[row]

    def states(self, t):
        """{geometry index: (centre, velocity, rotation, omega)} of every moving body at time t, as
        numpy: the centre is where the body's initial centroid is now, the velocity that point's;
        rotation an angle in 2D, a 3x3 matrix in 3D; omega a number in 2D, a vector in 3D."""
        if not self.active:
            return {}
        self._report(t)
        table, d = self.reported.to_numpy(), self.dim
        out = {}
        for k, body in enumerate(self.bodies):
            angle, omega = float(table[k, 2 * d]), float(table[k, 2 * d + 1])
            rotation = angle if d == 2 else table[k, 2 * d + 2:].reshape(d, d)
            out[body.index] = (table[k, :d], table[k, d:2 * d], rotation,
                               omega if d == 2 else omega * np.asarray(body.axis))
        return out
