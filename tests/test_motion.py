"""Prescribed motion (bodies/motion.py, config/motion.py): moving particles sit where the motion law puts
them at every step, to the run's rounding; the velocities are the law's derivative; a rotation
keeps the body rigid; the reported body state and loads; damping zones; bad motion input."""
import math
import os

import numpy as np
import pytest

import taichisph as ts
from taichisph.theory import waves
from taichisph.config.case import CaseError, case_from_dict
from conftest import case_path

G = 9.81


def box_case(motion, quiet, dim=2, **extra):
    """A small pool and, beside it in the air, a 0.2 m block (dp = 0.04) that moves, f64 (`extra`:
    more top-level keys, e.g. a solver section)."""
    lo, hi = [0.0] * dim, [3.0] + [1.0] * (dim - 1)
    block_lo, block_hi = [2.0] + [0.4] * (dim - 1), [2.2] + [0.6] * (dim - 1)
    raw = {"dim": dim, "dp": 0.04, "domain": {"min": lo, "max": hi}, "time": {"end": 1.0},
           "solver": {"precision": "f64"}, "output": {"frames": False, "vtk": False, "hdf5": False},
           "geometry": [{"fluid": {"box": {"min": lo, "max": [0.6] + [0.3] * (dim - 1)}}},
                        {"boundary": {"tank": {"min": lo, "max": hi}, "open": "top"}, "name": "tank"},
                        {"boundary": {"box": {"min": block_lo, "max": block_hi}}, "name": "block",
                         "motion": motion}], **extra}
    return case_from_dict(raw, quiet)


def block_particles(sim):
    p = sim.particles()
    mine = p["body"] == 2
    return p["pos"][mine], p["vel"][mine], p["id"][mine]


def rotate2d(r, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack([c * r[:, 0] - s * r[:, 1], s * r[:, 0] + c * r[:, 1]])


@pytest.mark.parametrize("integrator", ["symplectic", "verlet"])
def test_translation_and_rotation_follow_the_law_exactly(integrator, quiet):
    """linear (v = (0.3, 0.1) m/s) with a rotation (2 rad/s about (2.1, 0.5)): at every step
    x = c + v t + R(omega t)(x0 - c), v = v0 + omega z x (x - c - v0 t), to f64 rounding; the
    distances between the block's particles never change."""
    motion = [{"type": "linear", "velocity": [0.3, 0.1]},
              {"type": "rotation", "omega": 2.0, "centre": [2.1, 0.5]}]
    sim = ts.Simulation(box_case(motion, quiet, solver={"precision": "f64", "integrator": integrator}), outputs=False)
    x0, _, ids = block_particles(sim)
    centre = np.array([2.1, 0.5])
    d0 = np.linalg.norm(x0[:, None] - x0[None], axis=-1)
    for _ in range(10):
        sim.advance(7)
        x, v, same = block_particles(sim)
        np.testing.assert_array_equal(same, ids)
        t = sim.time
        shift = np.array([0.3, 0.1]) * t
        arm = rotate2d(x0 - centre, 2.0 * t)
        np.testing.assert_allclose(x, centre + shift + arm, rtol=0, atol=1e-13)
        np.testing.assert_allclose(v, [0.3, 0.1] + 2.0 * np.column_stack([-arm[:, 1], arm[:, 0]]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(x[:, None] - x[None], axis=-1), d0, rtol=0, atol=1e-13)
    assert sim.time > 0.01


@pytest.mark.slow
def test_a_piston_follows_first_order_wavemaker_theory(quiet):
    """Piston for H = 0.05 m, T = 0.8 s in d = 0.3 m: x(t) = r(t) S/2 sin(omega t), S = H / m1
    with m1 = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) (Biesel & Suquet 1951) and k from
    omega^2 = g k tanh kd, r the half-cosine ramp over a quarter period."""
    raw = {"dim": 2, "dp": 0.025, "domain": {"min": [-0.2, 0], "max": [2.0, 0.6]}, "time": {"end": 1.0},
           "solver": {"precision": "f64"}, "output": {"frames": False, "vtk": False, "hdf5": False},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2.0, 0.3]}}},
                        {"boundary": {"tank": {"min": [-0.2, 0], "max": [2.0, 0.6]}, "open": "top"}},
                        {"boundary": {"box": {"min": [-0.075, 0], "max": [0, 0.5]}}, "name": "paddle",
                         "motion": {"type": "piston", "wave_height": 0.05, "period": 0.8, "depth": 0.3,
                                    "ramp": 0.25}}]}
    sim = ts.Simulation(case_from_dict(raw, quiet), outputs=False)
    x0, _, _ = block_particles(sim)
    omega, depth = 2 * math.pi / 0.8, 0.3
    k = omega ** 2 / G
    for _ in range(60):  # Newton on the dispersion relation, independently of theory/waves.py
        k -= (G * k * math.tanh(k * depth) - omega ** 2) / (G * math.tanh(k * depth) + G * k * depth / math.cosh(k * depth) ** 2)
    m1 = 2 * (math.cosh(2 * k * depth) - 1) / (math.sinh(2 * k * depth) + 2 * k * depth)
    stroke = 0.05 / m1
    for _ in range(8):
        sim.advance(150)
        t = sim.time
        ramp = 0.5 * (1 - math.cos(math.pi * t / 0.2)) if t < 0.2 else 1.0
        x, v, _ = block_particles(sim)
        np.testing.assert_allclose(x[:, 0] - x0[:, 0], ramp * stroke / 2 * math.sin(omega * t), rtol=0, atol=1e-13)
        np.testing.assert_array_equal(x[:, 1], x0[:, 1])
        assert np.ptp(v[:, 0]) < 1e-13 and np.all(v[:, 1] == 0)
    assert sim.time > 0.2 and np.abs(x[:, 0] - x0[:, 0]).max() > 0.005  # it did move, past the ramp


def solitary_flume(quiet, height, depth=0.3):
    raw = {"dim": 2, "dp": 0.05, "domain": {"min": [-0.6, 0], "max": [2.0, 0.6]}, "time": {"end": 1.0},
           "solver": {"precision": "f64"}, "output": {"frames": False, "vtk": False, "hdf5": False},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2.0, depth]}}},
                        {"boundary": {"tank": {"min": [-0.6, 0], "max": [2.0, 0.6]}, "open": "top"}},
                        {"boundary": {"box": {"min": [-0.1, 0], "max": [0, 0.5]}}, "name": "paddle",
                         "motion": {"type": "solitary", "wave_height": height, "depth": depth}}]}
    return ts.Simulation(case_from_dict(raw, quiet), outputs=False)


@pytest.mark.parametrize("height", [0.06, 0.18])
def test_a_solitary_piston_moves_with_the_waves_own_velocity(quiet, height):
    """Goring's piston for a solitary wave of H/d = 0.2 and 0.6 in d = 0.3 m: its velocity is the
    wave's depth-averaged velocity where the paddle is, dX/dt = c eta / (d + eta) with
    eta = H sech^2(kappa (X - X_crest(t))), kappa = sqrt(3 H / (4 d^3)), c = sqrt(g (d + H)), the
    crest passing the mid-stroke S/2 at t_c; the reported velocity is the displacement's rate; it
    starts at rest within 0.4 % of the crest's velocity and ends with the stroke S = sqrt(16 H d / 3)."""
    depth = 0.3
    sim = solitary_flume(quiet, height, depth)
    kappa, c, stroke = math.sqrt(3 * height / (4 * depth ** 3)), math.sqrt(G * (depth + height)), math.sqrt(16 * height * depth / 3)
    start = stroke / 2 * (1 - math.tanh(3.8))  # where the law has the paddle at t = 0 (kappa u = -3.8)
    t_crest = (3.8 / kappa + stroke / 2 * math.tanh(3.8)) / c

    def paddle(t):
        centre, velocity, _, _ = sim.solver.motions.states(t)[2]
        return centre[0] + 0.05, velocity  # its centroid is 0.05 m behind its face
    assert abs(paddle(0.0)[0]) < 1e-12
    crest_speed = c * height / (depth + height)
    assert 0 < paddle(0.0)[1][0] < 0.004 * crest_speed and paddle(0.0)[1][1] == 0.0
    for t in np.linspace(0.05, 2 * t_crest, 23):
        x, v = paddle(t)
        eta = height / math.cosh(kappa * (x + start - stroke / 2 - c * (t - t_crest))) ** 2
        assert v[0] == pytest.approx(c * eta / (depth + eta), rel=1e-9, abs=1e-12)
        rate = (paddle(t + 1e-5)[0] - paddle(t - 1e-5)[0]) / 2e-5
        assert rate == pytest.approx(v[0], rel=1e-6, abs=1e-9)
    assert paddle(6 * t_crest)[0] == pytest.approx(stroke - start, rel=1e-6)
    assert paddle(t_crest)[1][0] == pytest.approx(crest_speed, rel=1e-9)  # at mid-stroke, under the crest


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["piston_spectrum", "flap_spectrum", "piston_focused", "flap_focused"])
def test_an_irregular_wavemaker_moves_as_the_sum_of_its_components(kind, quiet):
    """A JONSWAP sea (Hs = 0.04 m, Tp = 0.8 s, 16 components) in d = 0.3 m, or a group of the same
    spectrum focused 0.5 m from the paddle at 4 s (crest 0.03 m): the paddle's surface
    displacement is X(t) = r(t) sum a_i / m1(k_i) sin(omega_i t + phase_i), r the half-cosine ramp
    over a quarter of a peak period, m1 the piston's or the floor-hinged flap's H/S; a piston translates
    by X, a flap turns by -atan(X / d) (clockwise in 2D for X > 0)."""
    focused = kind.endswith("_focused")
    waves_of = ({"focus_amplitude": 0.03, "focus_distance": 0.5, "focus_time": 4.0} if focused
                else {"significant_height": 0.04, "seed": 5})
    motion = {"type": kind, "peak_period": 0.8, "depth": 0.3, "components": 16, "ramp": 0.25, **waves_of,
              **({"centre": [0.0, 0.0]} if kind.startswith("flap") else {})}
    raw = {"dim": 2, "dp": 0.025, "domain": {"min": [-0.2, 0], "max": [2.0, 0.6]}, "time": {"end": 1.0},
           "solver": {"precision": "f64"}, "output": {"frames": False, "vtk": False, "hdf5": False},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2.0, 0.3]}}},
                        {"boundary": {"tank": {"min": [-0.2, 0], "max": [2.0, 0.6]}, "open": "top"}},
                        {"boundary": {"box": {"min": [-0.075, 0], "max": [0, 0.5]}}, "name": "paddle",
                         "motion": motion}]}
    sim = ts.Simulation(case_from_dict(raw, quiet), outputs=False)
    x0, _, _ = block_particles(sim)
    omega, a, phase = (waves.focused_components(0.03, 0.8, 3.3, 16, [0.5, 2.5], 0.5, 4.0, 0.3) if focused
                       else waves.sea_components(0.04, 0.8, 3.3, 16, [0.5, 2.5], 5))
    hinge = 0.3 if kind.startswith("flap") else None
    paddle = a / np.array([waves.height_over_stroke(waves.wavenumber(2 * math.pi / w, 0.3), 0.3, hinge) for w in omega])
    for _ in range(6):
        sim.advance(200)
        t = sim.time
        ramp = 0.5 * (1 - math.cos(math.pi * t / 0.2)) if t < 0.2 else 1.0
        surface = ramp * np.sum(paddle * np.sin(omega * t + phase))
        x, _, _ = block_particles(sim)
        if kind.startswith("piston"):
            np.testing.assert_allclose(x[:, 0] - x0[:, 0], surface, rtol=0, atol=1e-13)
            np.testing.assert_array_equal(x[:, 1], x0[:, 1])
        else:
            assert sim.bodies()["paddle"]["rotation"] == pytest.approx(-math.atan2(surface, 0.3), rel=0, abs=1e-13)
            np.testing.assert_allclose(x, rotate2d(x0, -math.atan2(surface, 0.3)), rtol=0, atol=1e-13)
    assert sim.time > 0.2 and abs(surface) > 0.002  # it did move, past the ramp


@pytest.mark.slow
def test_a_table_is_interpolated_and_held_at_its_end(tmp_path, quiet):
    table = tmp_path / "moves.csv"
    table.write_text("# a displacement table\ntime,dx,dy\n0.0,0,0\n0.01,0.002,0\n0.02,0.002,-0.001\n")
    raw_case = box_case({"type": "table", "file": str(table)}, quiet)
    sim = ts.Simulation(raw_case, outputs=False)
    x0, _, _ = block_particles(sim)
    times = [0.0, 0.01, 0.02]
    for _ in range(12):
        sim.advance(12)
        t = min(sim.time, 0.02)
        expected = np.array([np.interp(t, times, [0, 0.002, 0.002]), np.interp(t, times, [0, 0, -0.001])])
        x, _, _ = block_particles(sim)
        np.testing.assert_allclose(x - x0, np.broadcast_to(expected, x.shape), rtol=0, atol=1e-13)
    assert sim.time > 0.02


@pytest.mark.slow
def test_bodies_report_a_rotation(quiet):
    """A rotating block's centre (where its centroid at t = 0 is now), angle and angular velocity."""
    sim = ts.Simulation(box_case({"type": "rotation", "omega": 1.5, "centre": [2.0, 0.4]}, quiet), outputs=False)
    start = sim.bodies()["block"]["centre"]
    np.testing.assert_allclose(start, [2.1, 0.5], atol=1e-12)
    sim.advance(200)
    block = sim.bodies()["block"]
    angle = 1.5 * sim.time
    expected = np.array([2.0, 0.4]) + rotate2d(np.array([start - [2.0, 0.4]]), angle)[0]
    np.testing.assert_allclose(block["centre"], expected, atol=1e-12)
    arm = expected - [2.0, 0.4]
    np.testing.assert_allclose(block["velocity"], 1.5 * np.array([-arm[1], arm[0]]), atol=1e-12)
    assert block["rotation"] == pytest.approx(angle, abs=1e-12) and block["omega"] == 1.5


@pytest.mark.slow
def test_the_weight_of_still_water_rests_on_its_tank(quiet):
    """cases/still_water.yaml (1 m x 0.5 m of water): the tank carries the water's weight,
    rho0 g V (within 1 %, once the start-up transient has settled by t = 0.4 s), symmetric about
    its centroid (torque below 1e-3 of weight x width), and it does not move."""
    case = ts.load_case(case_path("still_water.yaml"), {**quiet, "dp": 0.025, "solver.precision": "f64"})
    sim = ts.Simulation(case, outputs=False)
    while sim.time < 0.4:
        sim.advance(100)
    tank = sim.bodies()["tank"]
    p = sim.particles()
    weight = p["mass"][p["kind"] == 0].sum() * G
    assert weight == pytest.approx(1000.0 * G * 1.0 * 0.5, rel=1e-9)  # 40 x 20 particles of dp^2
    assert tank["force"][1] == pytest.approx(-weight, rel=0.01)
    assert abs(tank["force"][0]) < 1e-6 * weight
    assert abs(tank["torque"]) < 1e-3 * weight * 1.0
    assert tank["rotation"] == 0.0 and np.all(tank["velocity"] == 0)


@pytest.mark.parametrize("target", [None, [0.4, 0.1]])
def test_a_damping_zone_slows_the_fluid_as_prescribed(quiet, target):
    """A block of water gliding at 1 m/s with no gravity, in a domain wider than its run; with a
    fixed dt, particles past the zone's end (f = 1) keep v0 (1 - dt s)^n, or V + (v0 - V)
    (1 - dt s)^n for a zone that relaxes towards a `velocity` V (a current's), those before its
    start keep v0 (a uniform flow feels no pressure or viscous force), as long as the pressure
    waves from the zone and the block's ends have not reached them."""
    raw = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [4, 1]}, "time": {"end": 1.0},
           "physics": {"gravity": [0, 0], "speed_of_sound": 20.0},
           "solver": {"precision": "f64", "dt": 1e-4}, "output": {"frames": False, "vtk": False, "hdf5": False},
           "geometry": [{"fluid": {"box": {"min": [0.5, 0.3], "max": [2.5, 0.7]}, "velocity": [1.0, 0.0]}}],
           "damping": [{"from": [1.2, 0], "to": [1.8, 0], "strength": 5.0, "velocity": target}]}
    sim = ts.Simulation(case_from_dict(raw, quiet), outputs=False)
    start = sim.particles()
    sim.advance(100)
    p = sim.particles()
    x0 = start["pos"][:, 0]
    past = x0 > 1.9 + 0.2  # stayed past the zone's end throughout (moved 0.01 m), beyond the edges' reach
    before = (x0 < 1.2 - 0.25) & (x0 > 0.5 + 0.25)  # sound (20 m/s) travels 0.2 m in the 0.01 s run
    inner = (start["pos"][:, 1] > 0.42) & (start["pos"][:, 1] < 0.58) & (x0 < 2.3)
    assert (past & inner).sum() > 20 and (before & inner).sum() > 20
    # the residual forces of a lattice in uniform motion are below 1e-5 of v0; damping is 5 %
    kept, towards = (1 - 1e-4 * 5.0) ** 100, np.asarray(target or [0.0, 0.0])
    expected = towards + (np.array([1.0, 0.0]) - towards) * kept
    np.testing.assert_allclose(p["vel"][past & inner], np.broadcast_to(expected, (int((past & inner).sum()), 2)), atol=1e-5)
    np.testing.assert_allclose(p["vel"][before & inner, 0], 1.0, rtol=1e-5)


@pytest.mark.slow
def test_a_run_with_a_moving_body_resumes_bit_identical(tmp_path, quiet):
    motion = {"type": "sinusoidal", "amplitude": [0.05, 0.02], "period": 0.3}
    whole = box_case(motion, {**quiet, "output.dir": str(tmp_path / "whole")})
    a = ts.Simulation(whole).run(until=0.06).particles()
    half = box_case(motion, {**quiet, "output.dir": str(tmp_path / "half")})
    ts.Simulation(half).run(until=0.03)
    b = ts.Simulation(half, resume=True).run(until=0.06).particles()
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(a[key], b[key])
    rows = np.genfromtxt(tmp_path / "half" / "bodies.csv", delimiter=",", names=True)
    assert np.all(np.diff(rows["time"]) > 0) and rows["time"][-1] == pytest.approx(0.06, abs=1e-3)
    assert np.ptp(rows["block_x"]) > 0.01  # the block moved, and bodies.csv says so


@pytest.mark.parametrize("motion, key, expected", [
    ({"type": "spin"}, "geometry[2].motion.type", "one of"),
    ({"type": "linear"}, "geometry[2].motion.velocity", "a linear motion needs it"),
    ({"type": "linear", "velocity": [1, 0], "omega": 2}, "geometry[2].motion.omega", "no 'omega' for a linear"),
    ({"type": "rotation", "omega": 1}, "geometry[2].motion.centre", "a rotation motion needs it"),
    ({"type": "rotation", "omega": 1, "centre": [0, 0], "axis": [0, 0, 1]}, "geometry[2].motion.axis", "no axis in 2D"),
    ({"type": "sinusoidal", "period": 1}, "geometry[2].motion", "exactly one of 'amplitude'"),
    ({"type": "linear", "velocity": [1, 0], "start": 2, "stop": 1}, "geometry[2].motion.stop", "after start"),
    ({"type": "table", "file": "no_such.csv"}, "geometry[2].motion.file", "an existing CSV file"),
    ({"type": "piston", "wave_height": 0.1, "period": 1.0, "depth": 0.2}, "geometry[2].motion.depth",
     "water in front of the paddle"),
    ({"type": "piston_spectrum", "significant_height": 0.1, "peak_period": 1.0, "depth": 0.3,
      "frequency_range": [2.0, 1.0]}, "geometry[2].motion.frequency_range", "0 < low < high"),
    ({"type": "piston_spectrum", "significant_height": 0.1, "depth": 0.3}, "geometry[2].motion.peak_period",
     "a piston_spectrum motion needs it"),
    ({"type": "piston_spectrum", "wave_height": 0.1, "peak_period": 1.0, "depth": 0.3},
     "geometry[2].motion.wave_height", "no 'wave_height' for a piston_spectrum"),
    ({"type": "piston_focused", "focus_amplitude": 0.03, "focus_distance": 2.0, "focus_time": 4.0,
      "peak_period": 1.0, "depth": 0.3}, "geometry[2].motion.focus_time", "the slowest component's travel"),
    ({"type": "piston_focused", "focus_amplitude": 0.03, "focus_time": 40.0, "peak_period": 1.0, "depth": 0.3},
     "geometry[2].motion.focus_distance", "a piston_focused motion needs it"),
    ({"type": "flap_focused", "focus_amplitude": 0.03, "focus_distance": 2.0, "focus_time": 40.0,
      "peak_period": 1.0, "depth": 0.3, "centre": [0, 0], "seed": 1}, "geometry[2].motion.seed",
     "no 'seed' for a flap_focused"),
    ({"type": "solitary", "wave_height": 0.25, "depth": 0.3}, "geometry[2].motion.wave_height",
     "below the breaking limit, 0.78 x depth (0.234 m)"),
    ({"type": "solitary", "wave_height": 0.05, "depth": 0.3, "period": 1.0}, "geometry[2].motion.period",
     "no 'period' for a solitary"),
    ({"type": "flap", "wave_height": 0.05, "period": 1.0, "depth": 0.3, "centre": [0, 0], "absorb": True},
     "geometry[2].motion.absorb", "no 'absorb' for a flap"),
    ({"type": "piston", "wave_height": 0.05, "period": 1.0, "depth": 0.3, "absorb": "yes"},
     "geometry[2].motion.absorb", "true or false"),
])
def test_bad_motions_name_their_key(motion, key, expected, quiet):
    with pytest.raises(CaseError) as err:
        box_case(motion, quiet)
    assert err.value.path == key and expected in str(err.value), str(err.value)


def test_an_unordered_table_and_motion_on_a_fluid_are_refused(tmp_path, quiet):
    table = tmp_path / "back.csv"
    table.write_text("0,0,0\n0.2,0.1,0\n0.1,0.2,0\n")
    with pytest.raises(CaseError, match="times that increase"):
        box_case({"type": "table", "file": str(table)}, quiet)
    raw = {"dim": 2, "dp": 0.04, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 1.0},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [0.5, 0.5]}},
                         "motion": {"type": "linear", "velocity": [1, 0]}}]}
    with pytest.raises(CaseError, match="no motion on a fluid entry") as err:
        case_from_dict(raw, quiet)
    assert err.value.path == "geometry[0].motion"


def test_a_wavemaker_depth_must_match_the_water_in_front_of_it(quiet):
    case = ts.load_case(case_path("wave_flume2d.yaml"), quiet)
    assert case.geometry[2].motion[0].depth == 0.4
    with pytest.raises(CaseError, match="still-water depth in front of the paddle, 0.4 m") as err:
        ts.load_case(case_path("wave_flume2d.yaml"), {**quiet, "geometry.2.motion.depth": 0.45})
    assert err.value.path == "geometry[2].motion.depth"


def test_the_bundled_flume_has_its_paddle_where_the_water_begins():
    case = ts.load_case(case_path("wave_flume2d.yaml"))
    paddle = next(b for b in case.geometry if b.name == "paddle")
    water = next(b for b in case.geometry if b.role == "fluid")
    assert paddle.shape.max[0] == water.shape.min[0]
    assert os.path.basename(case.source) == "wave_flume2d.yaml"


@pytest.mark.slow
def test_a_rotation_about_a_tilted_axis_in_3d(quiet):
    """theta = 1.2 t about the axis (1, 1, 1)/sqrt 3 through (2.1, 0.5, 0.5): Rodrigues' formula,
    written here independently, to f64 rounding."""
    motion = {"type": "rotation", "omega": 1.2, "centre": [2.1, 0.5, 0.5], "axis": [1, 1, 1]}
    sim = ts.Simulation(box_case(motion, quiet, dim=3), outputs=False)
    x0, _, _ = block_particles(sim)
    centre, axis = np.array([2.1, 0.5, 0.5]), np.ones(3) / math.sqrt(3)
    sim.advance(40)
    angle = 1.2 * sim.time
    r = x0 - centre
    turned = (r * math.cos(angle) + np.cross(axis, r) * math.sin(angle)
              + np.outer(r @ axis, axis) * (1 - math.cos(angle)))
    x, v, _ = block_particles(sim)
    np.testing.assert_allclose(x, centre + turned, rtol=0, atol=1e-13)
    np.testing.assert_allclose(v, 1.2 * np.cross(axis, turned), rtol=0, atol=1e-12)
    block = sim.bodies()["block"]
    rotation = block["rotation"]
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-13)
    np.testing.assert_allclose(rotation @ r[0], turned[0], atol=1e-13)
    np.testing.assert_allclose(block["omega"], 1.2 * axis, atol=1e-15)


@pytest.mark.slow
def test_the_3d_wave_case_runs_and_loads_its_column(quiet):
    """cases/wave_column3d.yaml, coarsened to dp = 0.1 m, a few steps: the paddle moves along x
    only and the still water presses on the column from every side (net horizontal force small
    against the vertical one)."""
    case = ts.load_case(case_path("wave_column3d.yaml"), {**quiet, "dp": 0.1, "output.frames": False,
                                                           "output.vtk": False, "output.hdf5": False})
    sim = ts.Simulation(case, outputs=False)
    sim.advance(60)
    report = sim.bodies()
    assert report["paddle"]["velocity"][0] != 0 and np.all(report["paddle"]["velocity"][1:] == 0)
    force = report["column"]["force"]
    assert np.all(np.isfinite(force)) and abs(force[1]) < 0.05 * abs(force[2])
