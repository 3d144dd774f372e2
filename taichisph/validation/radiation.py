"""Linear potential theory of a 2D rectangular box heaving at the free surface in water of finite
depth (pure numpy): its added mass and radiation damping against frequency, and its free heave
decay. The reference for a floating body's heave in tools/validate.py and the tests.

A box of half-width b and draft T floats in water of depth h (floor z = -h, still surface z = 0)
and heaves with velocity Re(V e^{-i omega t}). The radiation potential is found by matched
eigenfunction expansions (the method of Black, Mei & Bray 1971, "Radiation and scattering of
water waves by rigid bodies", Journal of Fluid Mechanics 46; see Mei, Stiassnie & Yue 2005,
"Theory and Applications of Ocean Surface Waves"), on the half x >= 0 of a flow
symmetric about the box's centre:

- under the box (0 < x < b, -h < z < -T, gap s = h - T), with u = z + h,
      phi = V [(u^2 - x^2) / (2 s) + a_0 + sum_n a_n cosh(l_n x) / cosh(l_n b) cos(l_n u)],
  l_n = n pi / s, whose first term meets the box's bottom moving at V and the still floor;
- beside it (x > b), phi = V sum_m c_m cos(q_m u) e^{-p_m (x - b)}: the outgoing wave
  (q_0 = i k_0, p_0 = -i k_0, omega^2 = g k_0 tanh(k_0 h)) and the evanescent modes
  (q_m = p_m = k_m, omega^2 = -g k_m tan(k_m h), (m - 1/2) pi < k_m h < m pi);
- at x = b the potentials agree under the box and the horizontal velocities agree there, with
  none through the box's side above: the first projected on the cos(l_n u), the second on the
  cos(q_m u), truncated to as many modes each, give a linear system for a_n and c_m.

The pressure i omega rho phi on the bottom gives the force (i omega A - B) V: the added mass
A = 2 rho Re(I) and the damping B = 2 rho omega Im(I), I = integral_0^b phi(x, -T) dx / V. At
infinite frequency the surface condition becomes phi = 0, the modes cos(q_m u) with
q_m h = (m - 1/2) pi, all evanescent; that gives A_inf.

In regular waves of amplitude a the box heaves with amplitude |X| a / |C - omega^2 (M + A) - i omega B|,
C = rho g 2b, M = rho 2b T, the exciting force per unit amplitude |X| = sqrt(2 rho g c_g B) by the
Haskind relation (Newman 1962, "The exciting forces on fixed bodies in waves", Journal of Ship
Research 6) for a body symmetric about x = 0: the wave it radiates is the wave it feels.

The free decay follows Cummins' equation (Cummins 1962, "The impulse response function and ship
motions", Schiffstechnik 9):
    (M + A_inf) x'' + integral_0^t K(t - tau) x'(tau) dtau + rho g 2b x = 0,
    K(t) = 2 / pi integral_0^inf B(omega) cos(omega t) domega,
with M = rho 2b T, the box floating freely, let go from rest at x = x0 (x: its height above its
equilibrium).
"""
import math

import numpy as np

from ..theory import waves


def evanescent_wavenumbers(omega, depth, n, g=waves.G):
    """The first n roots k_m of omega^2 = -g k tan(k h), by bisection on (m - 1/2, m) pi / h, where
    k h tan(k h) rises from -inf to 0; at omega = inf, the limits (m - 1/2) pi / h."""
    m = np.arange(1, n + 1)
    if math.isinf(omega):
        return (m - 0.5) * math.pi / depth
    sigma = omega * omega * depth / g
    lo, hi = (m - 0.5) * math.pi, m * math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = mid * np.tan(mid) + sigma < 0
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi) / depth


def _overlap(q, l, s):
    """integral_0^s cos(l u) cos(q u) du for l = n pi / s and complex q (q^2 != l^2)."""
    sign = np.where(np.round(l * s / math.pi) % 2 == 0, 1.0, -1.0)
    return sign * q * np.sin(q * s) / (q * q - l * l)


def heave_radiation(omega, half_width, draft, depth, modes=80, rho=1000.0, g=waves.G):
    """(added mass A [kg/m], damping B [kg/(m s)], far-field wave amplitude per unit heave velocity
    on each side [s]) of the heaving box; omega = math.inf gives (A_inf, 0, 0)."""
    b, h = half_width, depth
    s = h - draft
    l = np.arange(modes + 1) * math.pi / s
    if math.isinf(omega):
        q = evanescent_wavenumbers(omega, h, modes + 1, g).astype(complex)
        p = q
    else:
        k0 = waves.wavenumber(2 * math.pi / omega, h, g)
        k = evanescent_wavenumbers(omega, h, modes, g)
        q = np.concatenate([[1j * k0], k]).astype(complex)
        p = np.concatenate([[-1j * k0], k]).astype(complex)
    norm = 0.5 * (h + np.sin(2 * q * h) / (2 * q))  # N_m = integral_0^h cos^2(q_m u) du
    overlap = _overlap(q[None, :], l[:, None], s)  # L_nm = integral_0^s cos(l_n u) cos(q_m u) du
    ln = l[1:]
    slope = ln * np.tanh(ln * b)  # d/dx of cosh(l x) / cosh(l b) at x = b
    sign = np.where(np.arange(1, modes + 1) % 2 == 0, 1.0, -1.0)  # cos(n pi)
    # horizontal velocity at x = b on cos(q_m u) gives each c_m from the a_n:
    #   -p_m N_m c_m = -b / s L_0m + sum_n a_n l_n tanh(l_n b) L_nm,
    # and the potential at x = b on cos(l_n u) then an equation in the a_n alone:
    #   sum_m c_m L_nm - a_n ||cos(l_n u)||^2 = integral of the first term against cos(l_n u)
    from_a = (slope[:, None] * overlap[1:, :]) / (-p * norm)  # [n >= 1, m]: c_m per a_n
    c_free = (-b / s * overlap[0, :]) / (-p * norm)
    system = -np.diag(np.concatenate([[s], np.full(modes, 0.5 * s)])).astype(complex)
    system[:, 1:] += overlap @ from_a.T
    rhs = np.concatenate([[s * s / 6 - b * b / 2], sign / ln ** 2]) - overlap @ c_free
    a = np.linalg.solve(system, rhs)
    c = c_free + a[1:] @ from_a
    integral = (s * s * b - b ** 3 / 3) / (2 * s) + a[0] * b + np.sum(a[1:] * sign * np.tanh(ln * b) / ln)
    if math.isinf(omega):
        return 2 * rho * integral.real, 0.0, 0.0
    wave = omega / g * abs(c[0] * np.cosh(k0 * h))  # eta = i omega phi(z = 0) / g far away
    return 2 * rho * integral.real, 2 * rho * omega * integral.imag, wave


def _mass_and_stiffness(half_width, draft, rho, g):
    """M = rho 2b T of the box floating at its draft, and the hydrostatic C = rho g 2b."""
    return rho * 2 * half_width * draft, rho * g * 2 * half_width


def heave_response(omega, half_width, draft, depth, modes=80, rho=1000.0, g=waves.G):
    """The heave amplitude per unit amplitude of the regular waves of frequency omega (the RAO)."""
    added, damping, _ = heave_radiation(omega, half_width, draft, depth, modes, rho, g)
    force = math.sqrt(2 * rho * g * waves.group_velocity(2 * math.pi / omega, depth, g) * damping)
    mass, stiffness = _mass_and_stiffness(half_width, draft, rho, g)
    return force / abs(stiffness - omega * omega * (mass + added) - 1j * omega * damping)


def retardation(t, half_width, draft, depth, modes=80, frequencies=600, rho=1000.0, g=waves.G):
    """Cummins' kernel K(t) = 2 / pi integral_0^inf B(omega) cos(omega t) domega, by the trapezoidal
    rule on `frequencies` points up to where k_0 T = 12 (B falls as e^{-2 k_0 T}); B tends to a
    constant as omega -> 0 in finite depth, which the first bin takes."""
    t = np.asarray(t, float)
    top = math.sqrt(g * 12 / draft)
    omega = np.linspace(top / frequencies, top, frequencies)
    damping = np.array([heave_radiation(w, half_width, draft, depth, modes, rho, g)[1] for w in omega])
    dw = omega[1] - omega[0]
    return 2 / math.pi * dw * (np.cos(np.outer(t, omega)) @ damping
                               + 0.5 * damping[0] - 0.5 * damping[-1] * np.cos(top * t))


def heave_decay(t, x0, half_width, draft, depth, modes=80, frequencies=600, rho=1000.0, g=waves.G):
    """The box's height above equilibrium at times t (from 0, evenly spaced) after it is let go
    from rest at x0, by Cummins' equation: the convolution by the trapezoidal rule, the motion by
    velocity Verlet."""
    t = np.asarray(t, float)
    dt = t[1] - t[0]
    kernel = retardation(t, half_width, draft, depth, modes, frequencies, rho, g)
    mass, stiffness = _mass_and_stiffness(half_width, draft, rho, g)
    mass += heave_radiation(math.inf, half_width, draft, depth, modes, rho, g)[0]
    x, v = np.zeros(len(t)), np.zeros(len(t))
    x[0] = x0

    def acceleration(i):
        memory = dt * (np.dot(kernel[i::-1], v[:i + 1]) - 0.5 * kernel[i] * v[0] - 0.5 * kernel[0] * v[i])
        return -(stiffness * x[i] + memory) / mass

    a = acceleration(0)
    for i in range(len(t) - 1):
        half = v[i] + 0.5 * dt * a
        x[i + 1] = x[i] + dt * half
        v[i + 1] = half  # the memory term at i + 1 sees this estimate of v, then v is completed
        a = acceleration(i + 1)
        v[i + 1] = half + 0.5 * dt * a
    return x
