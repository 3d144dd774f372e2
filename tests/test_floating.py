"""Floating bodies (bodies/floating.py, config/floating.py): the rigid-body steps are exact where the
answer is known in closed form (free fall, torque-free rotation), the particles stay rigid on
their body, and bad floating input is refused with the key named."""
import numpy as np
import pytest

import taichisph as ts
from taichisph.config.case import CaseError, case_from_dict, load_case
from conftest import case_path, validation

G = 9.81
QUIET = {"output": {"frames": False, "vtk": False, "hdf5": False}}


def aloft_case(dim, body, dp=0.04, gravity=None, **extra):
    """A small pool in one corner and, far above it in the air, a floating block (`body`: the
    geometry entry's keys beside `floating`); f64."""
    lo, hi = [0.0] * dim, [3.0] * dim
    pool = [0.4] * (dim - 1) + [0.2]
    raw = {"dim": dim, "dp": dp, "domain": {"min": lo, "max": hi}, "time": {"end": 1.0},
           "solver": {"precision": "f64"}, **QUIET,
           "geometry": [{"fluid": {"box": {"min": lo, "max": pool}}},
                        {"boundary": {"tank": {"min": lo, "max": [0.4] * (dim - 1) + [0.4]}, "open": "top"}},
                        {"name": "block", **body}], **extra}
    if gravity is not None:
        raw["physics"] = {"gravity": gravity, "speed_of_sound": 20.0}
    return case_from_dict(raw)


def block_box(dim, size):
    centre = [2.0] * (dim - 1) + [2.4]
    return {"box": {"min": [c - s / 2 for c, s in zip(centre, size)], "max": [c + s / 2 for c, s in zip(centre, size)]}}


@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["symplectic", "verlet"])
def test_free_fall_is_g_t_squared_over_two_to_rounding(integrator):
    """A block far from water and walls falls as c(t) = c0 - g t^2 / 2 (both schemes integrate a
    constant acceleration exactly), and its particles keep their places on it."""
    case = aloft_case(2, {"floating": block_box(2, [0.2, 0.12]), "density": 700},
                      solver={"precision": "f64", "integrator": integrator})
    sim = ts.Simulation(case, outputs=False)
    c0 = sim.bodies()["block"]["centre"].copy()
    p0 = sim.particles()
    mine = p0["body"] == 2
    for _ in range(6):
        sim.advance(50)
        b = sim.bodies()["block"]
        t = sim.time
        np.testing.assert_allclose(b["centre"], c0 + [0.0, -0.5 * G * t * t], rtol=0, atol=1e-12)
        np.testing.assert_allclose(b["velocity"], [0.0, -G * t], rtol=0, atol=1e-12)
        assert b["rotation"] == 0.0 and b["omega"] == 0.0
        p = sim.particles()
        np.testing.assert_allclose(p["pos"][mine], p0["pos"][mine] + [0.0, -0.5 * G * t * t], rtol=0, atol=1e-12)
        np.testing.assert_allclose(p["vel"][mine][:, 1], -G * t, rtol=0, atol=1e-12)
    assert t > 0.1


@pytest.mark.slow
def test_torque_free_rotation_keeps_angular_momentum_and_energy():
    """An asymmetric block (0.36 x 0.2 x 0.12 m, three different moments of inertia) spinning
    about no principal axis, without gravity or water nearby: over 1,000 steps its angular
    momentum R I_b R^T omega and kinetic energy omega . L / 2 stay within 1e-6, while the
    rotation itself turns a long way (the axes precess), and R stays a rotation."""
    case = aloft_case(3, {"floating": {**block_box(3, [0.36, 0.2, 0.12]), "omega": [1.0, 3.0, 0.5]},
                          "density": 600}, dp=0.04, gravity=[0.0, 0.0, 0.0],
                      solver={"precision": "f64", "dt": 1e-3})
    sim = ts.Simulation(case, outputs=False)
    _, _, inertia = sim.solver.floating.properties[2]
    assert len(set(np.round(np.linalg.eigvalsh(inertia), 6))) == 3

    def momentum_and_energy():
        b = sim.bodies()["block"]
        R, w = b["rotation"], b["omega"]
        L = R @ inertia @ R.T @ w
        return L, 0.5 * w @ L, R

    L0, E0, _ = momentum_and_energy()
    p0 = sim.particles()
    mine = p0["body"] == 2
    d0 = np.linalg.norm(p0["pos"][mine][:, None] - p0["pos"][mine][None], axis=-1)
    for _ in range(10):
        sim.advance(100)
        L, E, R = momentum_and_energy()
        np.testing.assert_allclose(L, L0, rtol=0, atol=1e-6 * np.linalg.norm(L0))
        assert abs(E - E0) <= 1e-6 * E0
        np.testing.assert_allclose(R @ R.T, np.eye(3), rtol=0, atol=1e-12)
    assert sim.steps == 1000
    assert np.degrees(np.arccos((np.trace(R) - 1) / 2)) > 30  # it did turn
    p = sim.particles()
    d = np.linalg.norm(p["pos"][mine][:, None] - p["pos"][mine][None], axis=-1)
    np.testing.assert_allclose(d, d0, rtol=0, atol=1e-12)


@pytest.mark.parametrize("key, value, expected", [
    ("density", None, "exactly one of 'density' or 'mass'"),
    ("density", -500, ">"),
    ("mass", 0, ">"),
    ("inertia", [[1, 0, 0], [0, 1, 0], [0, 0, -1]], "positive definite"),
    ("inertia", [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], "symmetric"),
    ("inertia", [1, 2, 3], "3x3"),
    ("constraints", {"rotate": ["w"]}, "axis names"),
    ("constraints", {"translate": ["q"]}, "axis names"),
])
def test_bad_floating_input_names_the_key(key, value, expected):
    body = {"floating": block_box(3, [0.2, 0.2, 0.2]), "density": 500}
    body[key] = value
    with pytest.raises(CaseError) as err:
        aloft_case(3, body)
    assert f"geometry[2].{key}" in str(err.value) and expected in str(err.value)


def test_a_floating_box_outside_the_domain_is_refused():
    with pytest.raises(CaseError, match=r"geometry\[2\]\.floating\.box.*inside the domain"):
        aloft_case(2, {"floating": {"box": {"min": [3.2, 0.3], "max": [3.5, 0.5]}}, "density": 500})


@pytest.mark.slow
def test_a_floating_body_that_leaves_the_domain_stops_the_run():
    """A block let go 4 cm above the domain's floor, with nothing under it, falls out of the
    domain at t = 0.14 s: the run stops there (within a health check) naming it, as it does when
    too much fluid is excluded."""
    from taichisph.sph.integrate import UnstableRun

    case = aloft_case(2, {"floating": {"box": {"min": [1.9, 0.04], "max": [2.1, 0.16]}}, "density": 700})
    case.output.progress_every = 0
    sim = ts.Simulation(case, outputs=False)
    with pytest.raises(UnstableRun, match=r"floating body 'block' left the domain .* y range \[0, 3\]"):
        sim.run(until=1.0)
    assert 0.1 < sim.time < 0.3


def test_constraints_on_axes_a_2d_case_lacks_are_refused():
    with pytest.raises(CaseError, match=r"geometry\[2\]\.constraints\.rotate.*z"):
        aloft_case(2, {"floating": block_box(2, [0.2, 0.2]), "density": 500, "constraints": {"rotate": ["y"]}})
    with pytest.raises(CaseError, match=r"geometry\[2\]\.constraints\.translate"):
        aloft_case(2, {"floating": block_box(2, [0.2, 0.2]), "density": 500, "constraints": {"translate": ["z"]}})


def test_body_keys_on_other_entries_are_refused():
    with pytest.raises(CaseError, match=r"geometry\[2\]\.density.*floating"):
        aloft_case(2, {"boundary": block_box(2, [0.2, 0.2]), "density": 500})
    with pytest.raises(CaseError, match=r"geometry\[2\]\.motion"):
        aloft_case(2, {"floating": block_box(2, [0.2, 0.2]), "density": 500, "motion": {"type": "linear",
                                                                                          "velocity": [1, 0]}})


def dropped_box(tmp_path, **solver):
    """A 1.2 m tank, 0.4 m of water, and a 0.32 m x 0.16 m box of density 500 let go with its
    bottom 4 cm above its floating draft (dp = 0.04, f64): it falls in, heaves and rolls a little
    (it is not centred on the tank)."""
    raw = {"name": "dropped_box", "dim": 2, "dp": 0.04, "domain": {"min": [-0.2, -0.2], "max": [1.4, 1.0]},
           "time": {"end": 0.3, "output_every": 0.1, "gauge_every": 0.02},
           "solver": {"precision": "f64", **solver},
           "output": {**QUIET["output"], "dir": str(tmp_path), "progress_every": 0},
           "geometry": [{"boundary": {"tank": {"min": [0, 0], "max": [1.2, 0.8]}, "open": "top"}},
                        {"fluid": {"box": {"min": [0, 0], "max": [1.2, 0.4]}}},
                        {"floating": {"box": {"min": [0.48, 0.36], "max": [0.8, 0.52]}}, "name": "box",
                         "density": 500}]}
    return raw


@pytest.mark.slow
def test_a_resumed_floating_run_repeats_the_uninterrupted_one_bit_for_bit(tmp_path):
    """Stop at t = 0.12 s, resume from the checkpoint to 0.3 s: the box's path in bodies.csv and
    every particle at the end are those of one uninterrupted run, to the bit."""
    whole = ts.Simulation(case_from_dict(dropped_box(tmp_path / "whole")))
    a = whole.run().particles()  # before the next Simulation starts Taichi afresh
    first = ts.Simulation(case_from_dict(dropped_box(tmp_path / "split")))
    first.run(until=0.12)
    second = ts.Simulation(case_from_dict(dropped_box(tmp_path / "split")), resume=True)
    second.run()
    b = second.particles()
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(a[key], b[key])
    rows = [np.genfromtxt(tmp_path / d / "bodies.csv", delimiter=",", names=True) for d in ("whole", "split")]
    split = rows[1][np.isin(rows[1]["time"], rows[0]["time"])]  # less the row the first part ended on
    assert len(split) == len(rows[0])
    for column in ("box_x", "box_y", "box_angle", "box_omega", "box_Fy"):
        np.testing.assert_array_equal(rows[0][column], split[column])
    assert rows[0]["box_y"][0] - rows[0]["box_y"][-1] > 0.01  # it fell in


@pytest.mark.slow
def test_a_light_box_floats_at_archimedes_draft_and_a_neutral_one_stays_put(tmp_path):
    """cases/validation/floating_still2d.yaml: a 1.5 m tank with 0.4 m of water (dp = 0.025), a
    0.3 m x 0.2 m box of density 500 placed at its Archimedes draft (0.1 m: its weight equals the
    weight of the water it displaces) and a 0.3 m x 0.1 m box of density 1,000 held under water,
    both let go, to 1 s: the validation spec's test tier (taichisph/validation/specs/floating.py)
    holds the light box's draft to 2 %, the neutral one within 1 mm, neither drifting 1 mm nor
    rolling 1e-3 rad. The dynamic boundary's gap between water and body is what moves them at all
    (a fraction of dp)."""
    report = validation("floating_still2d", tmp_path)
    assert report.records[0].time >= 1.0


def test_a_box_that_is_not_a_multiple_of_dp_weighs_its_own_volume():
    """cases/validation/floating_still2d.yaml's light box (0.3 m x 0.2 m, density 500) at dp 0.023,
    13.0 x 8.7 dp: its rows span the box (its faces are the box's, where the water meets it), and
    its mass is 500 x 0.06 = 30 kg per metre, so that it floats at its 0.1 m draft. Counted as
    dp^2 per particle it weighed 27.5 (8 rows of 13) or 31.0 (9 rows)."""
    case = load_case(case_path("validation/floating_still2d.yaml"), {"dp": 0.023})
    sim = ts.Simulation(case, outputs=False)
    assert sim.solver.floating.properties[2][0] == pytest.approx(500 * 0.3 * 0.2, rel=1e-12)
    pos = sim.particles()["pos"][sim.particles()["body"] == 2]
    rows = np.unique(np.round(pos[:, 1], 9))
    assert len(rows) == 9
    np.testing.assert_allclose([rows[0] - 0.3, 0.5 - rows[-1]], 0.1 / 9, rtol=1e-6)

@pytest.mark.slow
def test_a_stable_2d_box_rights_itself():
    """The light box of cases/validation/floating_still2d.yaml set rolling at 0.3 rad/s: stable
    (metacentric height 0.025 m, roll period about 1.3 s), the water's torque turns the roll back
    within 0.6 s (omega changes sign, the angle peaks below 0.05 rad)."""
    case = load_case(case_path("validation/floating_still2d.yaml"), {"geometry.2.floating.omega": 0.3})
    sim = ts.Simulation(case, outputs=False)
    roll = []
    while sim.time < 0.6:
        sim.advance(50)
        b = sim.bodies()["light"]
        roll.append((b["omega"], b["rotation"]))
    omega, angle = np.array(roll).T
    assert omega[0] > 0 and omega[-1] < 0
    assert 0 < angle.max() < 0.05


@pytest.mark.slow
def test_a_3d_box_floats_at_its_draft_and_rights_itself():
    """3D: a 0.3 m x 0.3 m x 0.2 m box of density 500 placed at its Archimedes draft (0.1 m) in a
    0.8 m square tank of 0.3 m of water, dp = 0.05 (the draft is 2 dp), set rolling about x at
    0.2 rad/s. It is stable (metacentric height 0.025 m, roll period about 1.3 s): within 0.6 s
    the water's torque turns the roll back (omega_x changes sign, the angle peaks below 0.05 rad)
    while the draft stays within 0.1 dp of Archimedes' (the dynamic boundary's gap lifts it by
    less) and the rotation stays about x (the 3D torques, inertia and rotation together)."""
    dp = 0.05
    raw = {"dim": 3, "dp": dp, "domain": {"min": [-0.2, -0.2, -0.2], "max": [1.0, 1.0, 0.8]}, "time": {"end": 0.6},
           **QUIET,
           "geometry": [{"boundary": {"tank": {"min": [0, 0, 0], "max": [0.8, 0.8, 0.6]}, "open": "top"}},
                        {"fluid": {"box": {"min": [0, 0, 0], "max": [0.8, 0.8, 0.3]}}},
                        {"floating": {"box": {"min": [0.25, 0.25, 0.2], "max": [0.55, 0.55, 0.4]},
                                      "omega": [0.2, 0.0, 0.0]}, "name": "box", "density": 500}]}
    sim = ts.Simulation(case_from_dict(raw), outputs=False)
    level = (sim.solver.n_fluid0 * dp ** 3 + sim.solver.floating.properties[2][0] / 1000.0) / 0.8 ** 2
    roll = []
    while sim.time < 0.6:
        sim.advance(100)
        b = sim.bodies()["box"]
        assert abs(level - (b["centre"][2] - 0.1) - 0.1) < 0.1 * dp
        roll.append((b["omega"][0], np.arctan2(b["rotation"][2, 1], b["rotation"][1, 1])))
        assert np.abs(b["omega"][1:]).max() < 1e-3 * 0.2
    omega_x, angle = np.array(roll).T
    assert omega_x[0] > 0 and omega_x[-1] < 0
    assert 0 < angle.max() < 0.05
