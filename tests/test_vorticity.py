"""The SPH curl (sph/vorticity.py) on velocity fields with known vorticity, and the frames'
colour maps. A uniform lattice's kernel sums hold linear fields exactly up to the lattice-sum
error, well below 1 % away from the free edges (more than 2h inside)."""
import os

import numpy as np
import pytest

import taichisph as ts
from taichisph.config.case import case_from_dict
from taichisph.output.frames import BLUE_RED, VIRIDIS, FrameField
from conftest import case_path, fluid_block

OMEGA = 0.7  # rad/s


def interior(pos, lo, hi, margin):
    return np.all((pos > lo + margin) & (pos < hi - margin), axis=1)


def test_rigid_rotation_in_2d_has_twice_its_angular_velocity(quiet):
    """v = Omega (-(y - 1/2), x - 1/2): omega_z = 2 Omega everywhere."""
    sim = fluid_block(quiet)
    sim.set_fluid(velocity=lambda p: OMEGA * np.column_stack([-(p[:, 1] - 0.5), p[:, 0] - 0.5]))
    p = sim.particles(vorticity=True)
    inside = interior(p["pos"], 0.0, 1.0, 2.2 * sim.solver.params.h)
    assert inside.sum() > 1000
    np.testing.assert_allclose(p["vorticity"][inside], 2 * OMEGA, rtol=0.01)


def test_shear_flow_in_2d_has_minus_its_shear_rate(quiet):
    """v = (gamma y, 0): omega_z = dv/dx - du/dy = -gamma."""
    sim = fluid_block(quiet)
    sim.set_fluid(velocity=lambda p: np.column_stack([1.5 * p[:, 1], np.zeros(len(p))]))
    p = sim.particles(vorticity=True)
    inside = interior(p["pos"], 0.0, 1.0, 2.2 * sim.solver.params.h)
    np.testing.assert_allclose(p["vorticity"][inside], -1.5, rtol=0.01)


def test_rotation_about_y_in_3d(quiet):
    """v = Omega (z - 1/2, 0, -(x - 1/2)): omega = (0, 2 Omega, 0)."""
    raw = {"dim": 3, "dp": 0.05, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]}, "time": {"end": 0.1},
           "physics": {"gravity": [0, 0, 0], "speed_of_sound": 10.0}, "solver": {"precision": "f64"},
           "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}}}]}
    sim = ts.Simulation(case_from_dict(raw, quiet), outputs=False)
    sim.set_fluid(velocity=lambda p: OMEGA * np.column_stack([p[:, 2] - 0.5, np.zeros(len(p)), -(p[:, 0] - 0.5)]))
    p = sim.particles(vorticity=True)
    inside = interior(p["pos"], 0.0, 1.0, 2.2 * sim.solver.params.h)
    assert inside.sum() > 100
    omega = p["vorticity"][inside]
    np.testing.assert_allclose(omega[:, 1], 2 * OMEGA, rtol=0.01)
    np.testing.assert_allclose(omega[:, [0, 2]], 0.0, atol=0.01 * OMEGA)


def test_colour_maps_run_from_end_to_end():
    speed = FrameField("speed", 2, [0, -9.81], 2.0, 1000.0)
    assert speed.hi == pytest.approx(np.sqrt(2 * 9.81 * 2.0))
    low, high = speed.colours(np.array([0.0, speed.hi]))
    assert low == (68 << 16 | 1 << 8 | 84) and high == (253 << 16 | 231 << 8 | 37)  # viridis' ends
    pressure = FrameField("pressure", 2, [0, -9.81], 2.0, 1000.0)
    assert pressure.hi == pytest.approx(1000 * 9.81 * 2.0)
    vort = FrameField("vorticity", 3, [0, 0, -9.81], 2.0, 1000.0)
    zero = vort.colours(np.array([0.0]))[0]
    assert zero == (247 << 16 | 246 << 8 | 246)  # white at no rotation
    lum = lambda c: 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]  # noqa: E731
    assert all(lum(a) < lum(b) for a, b in zip(VIRIDIS, VIRIDIS[1:]))  # brightness rises steadily
    assert lum(BLUE_RED[0]) < lum(BLUE_RED[4]) > lum(BLUE_RED[-1])
    assert vort.values({"vorticity": np.array([[1.0, 2.0, 3.0]])})[0] == 2.0  # the side view's axis


@pytest.mark.slow
@pytest.mark.parametrize("field", ["pressure", "vorticity"])
def test_frames_of_other_fields_are_written(field, quiet):
    case = ts.load_case(case_path("dambreak2d.yaml"),
                        {"dp": 0.08, "time.end": 0.02, "time.output_every": 0.01, "output.frame_width": 200,
                         "output.vtk": False, "output.hdf5": False, "output.frame_field": field, **quiet})
    ts.Simulation(case).run()
    assert len([f for f in os.listdir(os.path.join(case.output.dir, "frames")) if f.endswith(".png")]) == 3
