"""Waves from a paddle: wavemaker theory (waves.py) against its known limits, and the bundled
flume at coarse resolution (tools/validate.py wave_flume2d runs it finer)."""
import math

import numpy as np
import pytest

import taichisph as ts
from taichisph import waves
from conftest import case_path


def test_the_dispersion_relation_has_its_deep_and_shallow_limits():
    assert waves.wavelength(1.0, 100.0) == pytest.approx(9.81 / (2 * math.pi), rel=1e-9)  # L = g T^2 / 2 pi
    assert waves.wavelength(20.0, 0.1) == pytest.approx(20.0 * math.sqrt(9.81 * 0.1), rel=2e-3)  # L = T sqrt(g d)
    k = waves.wavenumber(1.4, 0.4)
    assert 9.81 * k * math.tanh(k * 0.4) == pytest.approx((2 * math.pi / 1.4) ** 2, rel=1e-12)


def test_wavemaker_transfer_functions_have_their_limits():
    """Shallow water: a piston's H/S tends to kd, a flap's to kd/2; deep water: both to 2, the
    flap as 2 (1 - 1/kd) (Dean & Dalrymple 1991, section 6.3); for the same stroke at the surface a
    flap hinged higher displaces less water, and a piston the most."""
    for kd, piston, flap in ((1e-3, 1e-3, 0.5e-3), (30.0, 2.0, 2.0 * (1 - 1 / 30.0))):
        assert waves.height_over_stroke(kd, 1.0) == pytest.approx(piston, rel=2e-3)
        assert waves.height_over_stroke(kd, 1.0, 1.0) == pytest.approx(flap, rel=2e-3)
    k = waves.wavenumber(1.4, 0.4)
    assert waves.height_over_stroke(k, 0.4, 0.3) < waves.height_over_stroke(k, 0.4, 0.4) < waves.height_over_stroke(k, 0.4)


@pytest.fixture(scope="module")
def flume(tmp_path_factory):
    """cases/wave_flume2d.yaml at dp = 0.04 m (H/dp = 2.5) to t = 8.6 s."""
    out = tmp_path_factory.mktemp("flume")
    case = ts.load_case(case_path("wave_flume2d.yaml"),
                        {"dp": 0.04, "time.end": 8.6, "solver.arch": "cpu", "solver.threads": 2,
                         "output.progress_every": 0, "output.dir": str(out), "output.vtk": False,
                         "output.hdf5": False, "output.frames": False})
    ts.Simulation(case).run()
    return np.genfromtxt(out / "gauges.csv", delimiter=",", names=True), np.genfromtxt(
        out / "bodies.csv", delimiter=",", names=True)


def test_waves_one_wavelength_away_have_the_paddles_period_and_about_its_height(flume):
    """At one wavelength, once the ramp's front has passed (t >= 4.2 s): the mean period over the
    last two within 1 % of the paddle's 1.4 s (single periods jitter by 1.5 % at this coarse
    surface); the height between 0.88 and 1.05 of the target 0.1 m: at H/dp = 2.5 the waves lose
    some of it to numerical dissipation on the way (0.94 H was measured here with the case's
    coefh 1.5, 0.84 H with coefh 1; tools/validate.py wave_flume2d runs the finer resolutions)."""
    gauges, _ = flume
    late = gauges["time"] >= 4.2
    t, h = gauges["time"][late], gauges["H_1L"][late]
    up = waves.up_crossings(t, h)
    assert len(up) >= 3
    assert (up[-1] - up[-3]) / 2 == pytest.approx(1.4, rel=0.01)
    height = h.max() - h.min()
    assert 0.088 < height < 0.105, height


def test_the_paddle_moves_with_the_wavemakers_stroke(flume):
    """After the ramp the paddle swings by the stroke S = H / m1 of first-order theory."""
    _, bodies = flume
    late = bodies["time"] >= 2 * 1.4
    k = waves.wavenumber(1.4, 0.4)
    stroke = 0.1 / waves.height_over_stroke(k, 0.4)
    assert np.ptp(bodies["paddle_x"][late]) == pytest.approx(stroke, rel=0.01)
    assert np.abs(bodies["paddle_Fx"][late]).max() > 100  # the water pushes back on it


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
