"""Active wave absorption at a piston (bodies/absorption.py, driver/absorption.py): the control
law on a known surface, and a closed flume whose paddle absorbs the waves its far wall sends
back (cases/validation/absorbing_flume2d.yaml)."""
import math
import os
from types import SimpleNamespace

import h5py
import numpy as np
import pytest

import taichisph as ts
from taichisph.bodies.absorption import PistonAbsorber
from taichisph.theory import waves
from conftest import case_path, validation

G = 9.81


def piston(period=1.4, depth=0.4, wave_height=0.1):
    return SimpleNamespace(period=period, depth=depth, wave_height=wave_height, start=0.0, phase=0.3, ramp=2.0)


def test_the_paddle_moves_with_a_returning_wave_as_it_reaches_the_paddle():
    """Fed a level of 0.403 m (any datum) plus the target wave and a wave of amplitude a travelling
    back towards the paddle, a cos(omega t + k x + 1), the correction's velocity is -G a cos(omega t + 1):
    the returning wave at the paddle (x = 0), G = omega / (H/S) per metre of elevation, once two periods
    of history are in (measured: within 0.3 % of G a, the linear interpolation's error at 40 samples a
    period). Without the delay x_m / c it is off by the phase k x_m (39 % of G a here), without the mean
    level taken off by the datum (20 G a), and with the wrong sign by 2 G a."""
    motion = piston()
    law = PistonAbsorber(motion, face=0.0, h=0.05)
    k, omega, a = law.k, law.omega, 0.02
    assert law.gain == pytest.approx(omega / waves.height_over_stroke(k, motion.depth))
    worst = 0.0
    for n in range(10 * 40):
        t = n * law.every
        level = 0.403 + law.target(t) + a * math.cos(omega * t + k * law.line_x + 1.0)
        _, velocity = law.update(t, level)
        if t > 2 * motion.period:
            wanted = -law.gain * a * math.cos(omega * t + 1.0)
            worst = max(worst, abs(velocity + law.displacement / law.tau - wanted) / (law.gain * a))
    assert worst < 0.01


def test_the_gain_is_shallow_waters_in_long_waves():
    """G = omega / (H/S)(k) tends to sqrt(g/d) as kd -> 0 (Altomare et al. 2017's gain), and the target
    is the wave at the measuring line after the ramp, its bound second harmonic with it."""
    law = PistonAbsorber(piston(period=40.0, depth=0.4), face=0.0, h=0.05)
    assert law.gain == pytest.approx(math.sqrt(G / 0.4), rel=2e-3)
    law = PistonAbsorber(piston(), face=0.0, h=0.05)
    t = 5 * law.period
    theta = law.omega * t + 0.3 - law.k * law.line_x
    bound = waves.bound_second_harmonic(0.05, 1.4, 0.4)
    assert law.target(t) == pytest.approx(0.05 * math.cos(theta) + bound * math.cos(2 * theta))
    assert law.target(0.0) == 0.0


def test_the_absorber_carries_on_from_its_saved_state():
    """save() then load() into a fresh absorber: the next corrections are the same bits."""
    motion = piston()
    first, second = PistonAbsorber(motion, 0.0, 0.05), PistonAbsorber(motion, 0.0, 0.05)
    levels = 0.4 + 0.01 * np.sin(np.arange(200) * 0.37)
    for n in range(100):
        first.update(n * first.every, levels[n])
    second.load(first.save())
    for n in range(100, 200):
        assert first.update(n * first.every, levels[n]) == second.update(n * second.every, levels[n])


@pytest.mark.slow
def test_an_absorbing_paddle_keeps_the_incident_wave_in_a_closed_flume(tmp_path):
    """The absorbing piston of cases/validation/absorbing_flume2d.yaml at dp = 0.04 m (H/dp 2.5) in a
    flume one wavelength long, closed by a wall, to 12.2 s (three two-period windows;
    validation/specs/absorption.py's test tier): the incident wave at the gauge pair stays within
    10 % of its height in the first window (measured: 3.7 %; the wall sends back 0.078 m of the
    0.09 m; with the paddle not absorbing the incident wave grows to 2.1 times its first window's,
    and with a target that left out the bound second harmonic it strayed by 17 %). Against the
    target itself (10 %) the height is judged from H/dp 4 on, by the quick tier (dp 0.02): at this
    resolution the wave has lost 11 % of it by the pair."""
    validation("absorbing_flume2d", tmp_path, unjudged=("incident",))


# the absorbing flume one wavelength long at dp = 0.08 m, f64, a frame at 0.2 s and 0.4 s
SHORT = {"dp": 0.08, "domain.max": [2.4, 0.8], "geometry.0.fluid.box.max": [2.4, 0.4],
         "geometry.1.boundary.tank.max": [2.4, 0.8], "gauges.0.at": [1.2], "gauges.1.at": [1.8],
         "solver.precision": "f64", "time.output_every": 0.2, "output.frames": False, "output.vtk": False,
         "output.progress_every": 0}


def frame_at_end(out):
    with h5py.File(os.path.join(out, "absorbing_flume2d.h5")) as f:
        last = f["frames"][sorted(f["frames"])[-1]]
        arrays = {k: last[k][()] for k in ("pos", "vel", "rho", "id")}
    order = np.argsort(arrays["id"])
    return {k: v[order] for k, v in arrays.items()}


@pytest.mark.slow
def test_an_absorbing_paddle_resumes_to_the_same_bits(tmp_path):
    """0 -> 0.4 s against 0 -> 0.2 s and a resume: the absorber's state and history are in the
    checkpoint (without them the resumed run strays). The correction is under way by then
    (|U_c| > 1 mm/s). Two ranks against one: test_mpi.py's moving paddle, which absorbs."""
    case = case_path("validation/absorbing_flume2d.yaml")
    quiet = {**SHORT, "solver.arch": "cpu", "solver.threads": 2}
    whole = ts.Simulation(ts.load_case(case, {**quiet, "output.dir": str(tmp_path / "whole")})).run(until=0.4)
    assert abs(whole.solver.absorption.law.velocity) > 1e-3
    half = ts.load_case(case, {**quiet, "output.dir": str(tmp_path / "half")})
    ts.Simulation(half).run(until=0.2)
    ts.Simulation(half, resume=True).run(until=0.4)
    a, b = frame_at_end(tmp_path / "whole"), frame_at_end(tmp_path / "half")
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
