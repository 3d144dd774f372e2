"""Linear potential theory of a heaving box (validation/radiation.py), the reference for a floating body's
heave decay (tools/validate.py heave_decay2d), against its known limits and its own consistency."""
import math

import numpy as np
import pytest

from taichisph.validation import radiation
from taichisph.theory import waves

RHO, G = 1000.0, 9.81
BOX = (0.15, 0.1, 0.4)  # half-width, draft, depth of the validation's box


def test_radiated_waves_carry_off_the_power_the_damping_takes():
    """(1/2) B V^2 leaves as two waves of amplitude |eta|: B = 2 rho g c_g |eta|^2 per unit V^2,
    the damping from the pressure on the bottom against the far field's amplitude."""
    for omega in (1.0, 4.0, 7.0, 12.0):
        _, damping, wave = radiation.heave_radiation(omega, *BOX)
        assert damping > 0
        assert damping == pytest.approx(2 * RHO * G * waves.group_velocity(2 * math.pi / omega, BOX[2]) * wave ** 2,
                                        rel=1e-6)


def test_a_thin_plate_at_infinite_frequency_has_half_the_added_mass_of_a_plate_in_open_fluid():
    """A plate of half-width b in unbounded fluid has added mass rho pi b^2 (Lamb 1932,
    "Hydrodynamics"); with phi = 0 on the surface it drives half that fluid: a box of
    almost no draft in water 50 b deep tends to rho pi b^2 / 2 (within 1 %: the modes converge
    slowly at the plate's sharp edge)."""
    added, _, _ = radiation.heave_radiation(math.inf, 1.0, 1e-3, 50.0, modes=300)
    assert added == pytest.approx(RHO * math.pi / 2, rel=1e-2)


def test_in_shallow_water_the_box_radiates_long_waves_of_its_volume_flux():
    """Long waves (k h << 1, b << L): each side takes half the flux 2 b V as a wave of speed
    sqrt(g h), amplitude b V / sqrt(g h), so B = 2 rho b^2 sqrt(g / h)."""
    b, _, h = BOX
    _, damping, _ = radiation.heave_radiation(0.05, *BOX)
    assert damping == pytest.approx(2 * RHO * b * b * math.sqrt(G / h), rel=1e-3)


def test_added_mass_and_damping_are_one_causal_response():
    """Kramers-Kronig in Ogilvie's form (1964): A(omega) = A_inf - 1/omega integral_0^inf K(t)
    sin(omega t) dt, K the transform of B; A, A_inf and B come from separate solutions, so the
    relation checks all three (and the kernel Cummins' equation uses)."""
    dt = 0.002
    t = np.arange(0.0, 60.0, dt)
    kernel = radiation.retardation(t, *BOX)
    added_inf = radiation.heave_radiation(math.inf, *BOX)[0]
    for omega in (2.0, 6.0, 12.0):
        f = kernel * np.sin(omega * t)
        transform = dt * (f.sum() - 0.5 * f[0] - 0.5 * f[-1])
        assert radiation.heave_radiation(omega, *BOX)[0] == pytest.approx(added_inf - transform / omega, rel=1e-4)


def test_the_coefficients_converge_with_the_number_of_modes():
    for omega in (6.0, math.inf):
        coarse, fine = radiation.heave_radiation(omega, *BOX, modes=80), radiation.heave_radiation(omega, *BOX, modes=200)
        assert coarse[0] == pytest.approx(fine[0], rel=1e-3)
        assert coarse[1] == pytest.approx(fine[1], rel=1e-3, abs=1e-9)


def test_the_free_decay_starts_as_its_mass_and_stiffness_say_and_converges_in_time():
    """Let go from rest, x'' = -rho g 2b x0 / (M + A_inf) at first; halving the step changes the
    record by under 1e-3 of x0; it decays."""
    x0 = 0.02
    b, draft, h = BOX
    coarse = radiation.heave_decay(np.arange(0.0, 3.0, 0.004), x0, *BOX)
    fine = radiation.heave_decay(np.arange(0.0, 3.0, 0.002), x0, *BOX)
    assert np.abs(fine[::2] - coarse).max() < 1e-3 * x0
    mass = RHO * 2 * b * draft + radiation.heave_radiation(math.inf, *BOX)[0]
    curvature = (fine[2] - 2 * fine[1] + fine[0]) / 0.002 ** 2
    assert curvature == pytest.approx(-RHO * G * 2 * b * x0 / mass, rel=1e-2)
    assert np.abs(fine[len(fine) // 2:]).max() < 0.5 * x0


def test_in_long_waves_the_box_heaves_with_the_surface():
    """As omega -> 0 the exciting force (Haskind, from B) tends to the hydrostatic rho g 2b a and
    the response to the stiffness alone: the box rides the surface, RAO -> 1."""
    assert radiation.heave_response(0.05, *BOX) == pytest.approx(1.0, rel=1e-3)
    assert radiation.heave_response(30.0, *BOX) < 1e-3  # short waves pass beneath a body with draft
