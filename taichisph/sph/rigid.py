"""The floating bodies' time integration, a rule for each of the fluid's schemes (sph/integrate.py
calls them before it places the bodies' particles; bodies/floating.py holds the bodies' state and
loads). Translation as the fluid's particles are stepped; rotation through the angular momentum,
in 3D turned by Rodrigues' formula and kept orthonormal."""
import taichi as ti


@ti.func
def symplectic_predict(bodies: ti.template(), half, failure):
    """The symplectic predictor's half step of every body (loads at t^n); remembers t^n."""
    for k in range(bodies.n):
        if failure == 0:
            force, torque = bodies.force_and_torque(k)
            bodies.centre_n[k], bodies.velocity_n[k] = bodies.centre[k], bodies.velocity[k]
            bodies.centre[k] += half * bodies.velocity[k]
            bodies.velocity[k] += half * bodies.acceleration(k, force)
            if ti.static(bodies.dim == 2):
                bodies.angle_n[k], bodies.spin_n[k] = bodies.angle[k], bodies.spin[k]
                bodies.angle[k] += half * bodies.omega[k]
                bodies.spin[k] += half * torque[0]
                bodies.omega[k] = bodies.turns[k][0] * bodies.spin[k] / bodies.inertia[k]
            else:
                bodies.rotation_n[k], bodies.spin_n[k] = bodies.rotation[k], bodies.spin[k]
                bodies.rotation[k] = turn(bodies.omega[k], half) @ bodies.rotation[k]
                bodies.spin[k] += half * torque
                bodies.omega[k] = bodies.angular_velocity(k, bodies.rotation[k], bodies.spin[k])


@ti.func
def symplectic_correct(bodies: ti.template(), dt, failure):
    """The symplectic corrector's full step from t^n with the loads at t^{n+1/2}."""
    for k in range(bodies.n):
        if failure == 0:
            force, torque = bodies.force_and_torque(k)
            velocity = bodies.velocity_n[k] + dt * bodies.acceleration(k, force)
            bodies.centre[k] = bodies.centre_n[k] + 0.5 * dt * (bodies.velocity_n[k] + velocity)
            bodies.velocity[k] = velocity
            if ti.static(bodies.dim == 2):
                middle = bodies.turns[k][0] * (bodies.spin_n[k] + 0.5 * dt * torque[0]) / bodies.inertia[k]
                bodies.angle[k] = bodies.angle_n[k] + dt * middle
                bodies.spin[k] = bodies.spin_n[k] + dt * torque[0]
                bodies.omega[k] = bodies.turns[k][0] * bodies.spin[k] / bodies.inertia[k]
            else:
                middle = bodies.angular_velocity(k, bodies.rotation[k], bodies.spin_n[k] + 0.5 * dt * torque)
                bodies.rotation[k] = orthonormal(turn(middle, dt) @ bodies.rotation_n[k])
                bodies.spin[k] = bodies.spin_n[k] + dt * torque
                bodies.omega[k] = bodies.angular_velocity(k, bodies.rotation[k], bodies.spin[k])


@ti.func
def verlet_step(bodies: ti.template(), dt, failure):
    """One step with the loads at t^n (the verlet integrator's single PI): positions to second
    order in dt, the rotation through its half-step angular velocity."""
    for k in range(bodies.n):
        if failure == 0:
            force, torque = bodies.force_and_torque(k)
            a = bodies.acceleration(k, force)
            bodies.centre[k] += dt * bodies.velocity[k] + 0.5 * dt * dt * a
            bodies.velocity[k] += dt * a
            if ti.static(bodies.dim == 2):
                bodies.angle[k] += dt * bodies.turns[k][0] * (bodies.spin[k] + 0.5 * dt * torque[0]) / bodies.inertia[k]
                bodies.spin[k] += dt * torque[0]
                bodies.omega[k] = bodies.turns[k][0] * bodies.spin[k] / bodies.inertia[k]
            else:
                half_turned = turn(bodies.omega[k], 0.5 * dt) @ bodies.rotation[k]
                middle = bodies.angular_velocity(k, half_turned, bodies.spin[k] + 0.5 * dt * torque)
                bodies.rotation[k] = orthonormal(turn(middle, dt) @ bodies.rotation[k])
                bodies.spin[k] += dt * torque
                bodies.omega[k] = bodies.angular_velocity(k, bodies.rotation[k], bodies.spin[k])


@ti.func
def turn(omega, dt):
    """exp(dt [omega]x): the rotation by |omega| dt about omega (Rodrigues' formula)."""
    out = ti.Matrix.identity(ti.f64, 3)
    rate = omega.norm()
    if rate > 0:
        a = omega / rate
        k = ti.Matrix([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]], dt=ti.f64)
        theta = rate * dt
        out += ti.sin(theta) * k + (1.0 - ti.cos(theta)) * (k @ k)
    return out


@ti.func
def orthonormal(m):
    """The nearest rotation by Gram-Schmidt on the columns (rounding drift removed)."""
    c0 = ti.Vector([m[0, 0], m[1, 0], m[2, 0]], dt=ti.f64).normalized()
    c1 = ti.Vector([m[0, 1], m[1, 1], m[2, 1]], dt=ti.f64)
    c1 = (c1 - c0.dot(c1) * c0).normalized()
    c2 = c0.cross(c1)
    return ti.Matrix.cols([c0, c1, c2])
