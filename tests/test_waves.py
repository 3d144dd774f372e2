"""Waves from a paddle: wavemaker theory (theory/waves.py) against its known limits, and the bundled
flume at coarse resolution (tools/validate.py wave_flume2d runs it finer)."""
import math

import numpy as np
import pytest

import taichisph as ts
from taichisph.theory import waves
from conftest import case_path, validation


def test_the_dispersion_relation_has_its_deep_and_shallow_limits():
    assert waves.wavelength(1.0, 100.0) == pytest.approx(9.81 / (2 * math.pi), rel=1e-9)  # L = g T^2 / 2 pi
    assert waves.wavelength(20.0, 0.1) == pytest.approx(20.0 * math.sqrt(9.81 * 0.1), rel=2e-3)  # L = T sqrt(g d)
    k = waves.wavenumber(1.4, 0.4)
    assert 9.81 * k * math.tanh(k * 0.4) == pytest.approx((2 * math.pi / 1.4) ** 2, rel=1e-12)


def test_group_velocity_is_half_the_phase_speed_in_deep_water_and_all_of_it_in_shallow():
    assert waves.group_velocity(1.0, 100.0) == pytest.approx(9.81 / (4 * math.pi), rel=1e-9)  # c / 2 = g T / 4 pi
    assert waves.group_velocity(20.0, 0.1) == pytest.approx(math.sqrt(9.81 * 0.1), rel=2e-3)


def test_wavemaker_transfer_functions_have_their_limits():
    """Shallow water: a piston's H/S tends to kd, a flap's to kd/2; deep water: both to 2, the
    flap as 2 (1 - 1/kd) (Dean & Dalrymple 1991, section 6.3); for the same stroke at the surface a
    flap hinged higher displaces less water, and a piston the most."""
    for kd, piston, flap in ((1e-3, 1e-3, 0.5e-3), (30.0, 2.0, 2.0 * (1 - 1 / 30.0))):
        assert waves.height_over_stroke(kd, 1.0) == pytest.approx(piston, rel=2e-3)
        assert waves.height_over_stroke(kd, 1.0, 1.0) == pytest.approx(flap, rel=2e-3)
    k = waves.wavenumber(1.4, 0.4)
    assert waves.height_over_stroke(k, 0.4, 0.3) < waves.height_over_stroke(k, 0.4, 0.4) < waves.height_over_stroke(k, 0.4)


def test_a_jonswap_sea_has_its_significant_height_and_gamma_shapes_its_peak():
    """The components' m0 makes Hm0 = 4 sqrt(m0) the asked Hs; gamma multiplies the spectrum at
    the peak by gamma and leaves it far from the peak; with gamma = 1 and a band wide enough to
    hold all its energy the components are the Pierson-Moskowitz spectrum
    S(f) = 5/16 Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4) (whose m0 is Hs^2 / 16 exactly)."""
    hs, tp, n = 0.08, 1.4, 200
    omega, a, phase = waves.sea_components(hs, tp, 3.3, n, [0.5, 2.5], seed=7)
    f, df = omega / (2 * math.pi), (2.5 - 0.5) / tp / n
    assert 4 * math.sqrt(np.sum(a ** 2 / 2)) == pytest.approx(hs, rel=1e-12)
    assert np.all(np.diff(f) > 0) and 0.5 / tp < f[0] <= 0.5 / tp + df and f[-1] <= 2.5 / tp + 1e-12
    assert np.all((phase >= 0) & (phase < 2 * math.pi))
    fp = 1 / tp
    enhanced = waves.jonswap_shape([fp, 2.5 * fp], fp, 3.3) / waves.jonswap_shape([fp, 2.5 * fp], fp, 1.0)
    assert enhanced == pytest.approx([3.3, 1.0], rel=1e-9)
    n, band = 2000, [0.3, 10.0]
    omega, a, _ = waves.sea_components(hs, tp, 1.0, n, band, seed=7)
    f, df = omega / (2 * math.pi), (band[1] - band[0]) * fp / n
    pierson_moskowitz = 5 / 16 * hs ** 2 * fp ** 4 * f ** -5 * np.exp(-1.25 * (fp / f) ** 4)
    np.testing.assert_allclose(a ** 2 / (2 * df), pierson_moskowitz, rtol=2e-3)


def test_the_sea_repeats_and_its_surface_holds_its_energy_over_a_repeat():
    """Equal bins of width df make a sea that repeats after 1 / df; over one repeat the variance of
    the linear surface at any place is m0 = Hs^2 / 16 (Parseval); the seed fixes the phases."""
    hs, tp, n = 0.05, 1.2, 32
    omega, a, phase = waves.sea_components(hs, tp, 2.0, n, [0.6, 2.0], seed=3)
    repeat = n * tp / (2.0 - 0.6)
    t = np.linspace(0, repeat, 4096, endpoint=False)
    eta = waves.linear_surface(t, 1.5, omega, a, phase, 0.5)
    assert 4 * math.sqrt(np.mean(eta ** 2)) == pytest.approx(hs, rel=1e-9)
    later = waves.linear_surface(t + repeat, 1.5, omega, a, phase, 0.5)
    np.testing.assert_allclose(later, eta, rtol=0, atol=1e-12)
    assert np.array_equal(waves.sea_components(hs, tp, 2.0, n, [0.6, 2.0], seed=3)[2], phase)
    assert not np.array_equal(waves.sea_components(hs, tp, 2.0, n, [0.6, 2.0], seed=4)[2], phase)


def test_a_focused_groups_components_meet_at_its_place_and_time():
    """The components' linear sum (crest 0.03 m, Tp 1 s, focus 2 m from the paddle at 8 s, d = 0.2 m)
    reaches its crest, the sum of the amplitudes, there and then, and is lower a wavelength away
    or a period earlier; the amplitudes keep the JONSWAP shape, the same bins as a sea's."""
    omega, a, phase = waves.focused_components(0.03, 1.0, 3.3, 32, [0.5, 2.5], 2.0, 8.0, 0.2)
    assert a.sum() == pytest.approx(0.03, rel=1e-12)
    f, energy = waves.spectrum_bins(1.0, 3.3, 32, [0.5, 2.5])
    np.testing.assert_allclose(omega, 2 * math.pi * f, rtol=1e-15)
    np.testing.assert_allclose(a / a.max(), energy / energy.max(), rtol=1e-12)
    t = np.linspace(6.0, 10.0, 4001)
    at_focus = waves.linear_surface(t, 2.0, omega, a, phase, 0.2)
    assert at_focus.max() == pytest.approx(0.03, rel=1e-12) and t[np.argmax(at_focus)] == pytest.approx(8.0, abs=1e-9)
    assert waves.linear_surface([7.0], 2.0, omega, a, phase, 0.2)[0] < 0.5 * 0.03
    assert waves.linear_surface(t, 3.0, omega, a, phase, 0.2).max() < 0.9 * 0.03


def test_the_second_order_crest_has_stokes_deep_water_limit_and_grows_in_shallow_water():
    """a + k a^2 / 2 in deep water (kd = 12); at kd = 1.05 (T = 1.4 s, d = 0.4 m) 2.5 times that
    increment; the increment goes as a^2."""
    a, period = 0.01, 1.0
    k = waves.wavenumber(period, 20.0)
    assert waves.second_order_crest(a, period, 20.0) == pytest.approx(a + k * a ** 2 / 2, rel=1e-9)
    k = waves.wavenumber(1.4, 0.4)
    rise = waves.second_order_crest(0.04, 1.4, 0.4) - 0.04
    assert rise == pytest.approx(2.5 * k * 0.04 ** 2 / 2, rel=0.01)
    assert waves.second_order_crest(0.02, 1.4, 0.4) - 0.02 == pytest.approx(rise / 4, rel=1e-9)


def test_the_peak_period_of_a_jonswap_record_is_its_tp():
    """A whole repeat of a JONSWAP sea (Tp 1.4 s, 128 components over 0.5-2 fp) gives back Tp
    within 2 % (1.388 s); a sine over whole periods gives its own period. (A 12 s piece of the
    same sea gives 1.22-1.34 s, the spread of a short record: tools/validate.py irregular_flume2d
    compares a record's with linear theory's over the same window.)"""
    omega, a, phase = waves.sea_components(0.08, 1.4, 3.3, 128, [0.5, 2.0], seed=1)
    repeat = 128 * 1.4 / 1.5
    t = np.arange(0, repeat, 0.01)
    eta = waves.linear_surface(t, 2.39, omega, a, phase, 0.4)
    assert waves.peak_period(t, eta) == pytest.approx(1.4, rel=0.02)
    t = np.arange(0, 14, 0.01)
    assert waves.peak_period(t, np.sin(2 * math.pi * t / 1.4)) == pytest.approx(1.4, rel=1e-3)


def test_wave_heights_are_crest_to_trough_of_each_whole_wave():
    """Waves of heights 0.1, 0.08, 0.12 (a sine each, half a period up, half down, on a level of
    0.4): the zero up-crossing method cuts three whole waves and gives their heights, not the
    record's highest crest less its lowest trough (0.11)."""
    heights = np.array([0.1, 0.08, 0.12])
    t = np.arange(-0.001, 3.001, 0.001)  # from just below the level to just above it at the end
    wave = np.clip(np.floor(t), 0, 2).astype(int)
    eta = 0.4 + heights[wave] / 2 * np.sin(2 * math.pi * t)
    np.testing.assert_allclose(waves.wave_heights(t, eta), heights, atol=2e-4)


def test_harmonic_amplitudes_recover_a_known_record():
    """0.02 + 0.05 cos(w t + 0.3) + 0.008 sin(2 w t) + 0.001 cos(3 w t - 1) over 4.5 periods:
    each amplitude to rounding, whatever the phases and the record's partial last period."""
    w = 2 * math.pi / 1.4
    t = np.arange(0, 4.5 * 1.4, 0.01)
    eta = 0.02 + 0.05 * np.cos(w * t + 0.3) + 0.008 * np.sin(2 * w * t) + 0.001 * np.cos(3 * w * t - 1)
    np.testing.assert_allclose(waves.harmonic_amplitudes(t, eta, w, 3), [0.05, 0.008, 0.001], rtol=1e-9)


def test_a_solitary_pistons_stroke_holds_the_waves_volume():
    """Goring's piston displaces S d, the volume of the wave H sech^2(kappa x) it makes, 2 H / kappa
    (S = sqrt(16 H d / 3)); the wave's crest travels at sqrt(g (d + H)) and stands at t_c over
    the mid-stroke, at 3.8 / kappa + S/2 tanh(3.8) from the paddle's start at t = 0."""
    height, depth = 0.04, 0.2
    kappa, c, stroke, t_crest = waves.solitary_piston(height, depth)
    assert stroke == pytest.approx(math.sqrt(16 * height * depth / 3), rel=1e-12)
    x = np.linspace(-40, 40, 400001) * depth
    volume = waves.solitary_surface(t_crest, x, height, depth).sum() * (x[1] - x[0])  # its tails are 1e-27 H
    assert volume == pytest.approx(stroke * depth, rel=1e-6)
    assert waves.solitary_surface(t_crest + 1.0, c, height, depth) == pytest.approx(height, rel=1e-12)
    assert c * t_crest == pytest.approx(3.8 / kappa + stroke / 2 * math.tanh(3.8), rel=1e-12)


@pytest.mark.slow
def test_a_solitary_wave_keeps_its_height_and_celerity(tmp_path):
    """cases/validation/solitary2d.yaml's first 3 m at H/dp = 2 and coefsound 10 (tools/validate.py
    solitary2d runs the whole flume at H/dp = 4 and 8): the crest's height at 5 and 10 depths from the
    paddle, and its celerity between them against sqrt(g (d + H)) (measured 2.4 % high at 10 depths,
    0.8 % slow; taichisph/validation/specs/solitary.py)."""
    validation("solitary2d", tmp_path)


@pytest.mark.slow
def test_a_focused_group_focuses_at_its_place_and_time(tmp_path):
    """cases/validation/focused2d.yaml at dp 0.04 m and coefsound 10: where and when its crest is
    highest, within 2 % of 3 m and 7 s (measured 1.6 % and 0.2 %; tools/validate.py focused2d judges
    the crest itself, at crest/dp = 2 and 4; here it is one dp)."""
    validation("focused2d", tmp_path, unjudged={"crest"})


@pytest.fixture(scope="module")
def flume(tmp_path_factory):
    """cases/wave_flume2d.yaml at dp = 0.04 m (H/dp = 2.5) to t = 8.6 s, in the flume's first 5.6 m
    with its damping zone in the last 2 m (the waves at one wavelength are within 0.5 % of the
    whole flume's height and period, for 17 % less time), at coefsound 10 (c0 = 19.8 m/s, 10 times
    the waves' celerity; half the steps of the case's 20: at one wavelength the height 0.0939 m
    and the period 1.393 s there, 0.0934 m and 1.395 s at 20)."""
    out = tmp_path_factory.mktemp("flume")
    case = ts.load_case(case_path("wave_flume2d.yaml"),
                        {"dp": 0.04, "time.end": 8.6, "physics.coefsound": 10, "solver.arch": "cpu", "solver.threads": 2,
                         "domain.max": [5.6, 0.8], "geometry.0.fluid.box.max": [5.6, 0.4],
                         "geometry.1.boundary.tank.max": [5.6, 0.8], "damping.0.from": [3.6, 0], "damping.0.to": [5.6, 0],
                         "output.progress_every": 0, "output.dir": str(out), "output.vtk": False,
                         "output.hdf5": False, "output.frames": False})
    ts.Simulation(case).run()
    return np.genfromtxt(out / "gauges.csv", delimiter=",", names=True), np.genfromtxt(
        out / "bodies.csv", delimiter=",", names=True)


@pytest.mark.slow
def test_waves_one_wavelength_away_have_the_paddles_period_and_about_its_height(flume):
    """At one wavelength, once the ramp's front has passed (t >= 4.2 s): the mean period over the
    last two within 1 % of the paddle's 1.4 s (single periods jitter by 1.5 % at this coarse
    surface); the record's highest crest less its lowest trough between 0.88 and 1.05 of the
    target 0.1 m: at H/dp = 2.5 the waves lose some of it to numerical dissipation on the way (0.94 H
    was measured here with the case's coefh 1.5, 0.84 H with coefh 1). A coarse check: the extremes
    of different waves overstate the height, so tools/validate.py wave_flume2d, which runs the finer
    resolutions, takes the mean height of the whole waves and the first harmonic's."""
    gauges, _ = flume
    late = gauges["time"] >= 4.2
    t, h = gauges["time"][late], gauges["H_1L"][late]
    up = waves.up_crossings(t, h)
    assert len(up) >= 3
    assert (up[-1] - up[-3]) / 2 == pytest.approx(1.4, rel=0.01)
    height = h.max() - h.min()
    assert 0.088 < height < 0.105, height


@pytest.mark.slow
def test_the_paddle_moves_with_the_wavemakers_stroke(flume):
    """After the ramp the paddle swings by the stroke S = H / m1 of first-order theory."""
    _, bodies = flume
    late = bodies["time"] >= 2 * 1.4
    k = waves.wavenumber(1.4, 0.4)
    stroke = 0.1 / waves.height_over_stroke(k, 0.4)
    assert np.ptp(bodies["paddle_x"][late]) == pytest.approx(stroke, rel=0.01)
    assert np.abs(bodies["paddle_Fx"][late]).max() > 100  # the water pushes back on it


def test_a_line_of_gauges_splits_the_bound_and_the_free_second_harmonic():
    """A wave of amplitude 0.05 with a bound harmonic of 8 mm and a free one of 3 mm (each its own
    phase), sampled over 4 periods at gauges every 0.1 m from 0.5 to 2 m (0.7 of a beat length):
    the least squares give both back, the first harmonic kept out."""
    period, depth = 1.4, 0.4
    omega = 2 * math.pi / period
    k, k2 = waves.wavenumber(period, depth), waves.wavenumber(period / 2, depth)
    t = np.arange(0, 4 * period, 0.01)[:, None]
    x = np.arange(0.5, 2.05, 0.1)
    eta = (0.05 * np.cos(omega * t - k * x) + 0.008 * np.cos(2 * omega * t - 2 * k * x + 0.4)
           + 0.003 * np.cos(2 * omega * t - k2 * x - 1.1))
    bound, free = waves.bound_and_free_second_harmonic(t[:, 0], eta.T, x, period, depth)
    assert bound == pytest.approx(0.008, rel=0.02) and free == pytest.approx(0.003, rel=0.05)


def test_two_gauges_split_a_known_standing_pattern():
    """Incident amplitude 0.05 and reflected 0.01 (20 %), sampled over 5 periods at two gauges
    L/4 apart: the two-gauge method gives both back."""
    period, depth = 1.4, 0.4
    k, omega = waves.wavenumber(period, depth), 2 * math.pi / period
    t = np.arange(0.0, 7.0, 0.01)
    eta = lambda x: 0.05 * np.cos(k * x - omega * t) + 0.01 * np.cos(k * x + omega * t + 0.7)  # noqa: E731
    x_a, x_b = 2.0, 2.0 + math.pi / (2 * k)
    incident, reflected = waves.incident_and_reflected(t, eta(x_a), eta(x_b), x_a, x_b, period, k)
    assert incident == pytest.approx(0.05, rel=1e-3) and reflected == pytest.approx(0.01, rel=1e-2)
