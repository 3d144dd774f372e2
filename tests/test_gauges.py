"""Gauges read back known fields exactly: a constant field anywhere in the fluid (Shepard
normalisation), a linear pressure field at points where the lattice is symmetric, the free surface
of a block to within a quarter spacing, the front of a block at its last particle row, and a wall
sensor (`wall_normal`) at its probe point 1.5h into the fluid."""
import math

import numpy as np
import pytest

import taichisph as ts
from conftest import fluid_block
from taichisph.config.case import case_from_dict


def block(quiet, gauges):
    return fluid_block(quiet, box_max=(1.0, 0.6), physics={"speed_of_sound": 1000.0}, gauges=gauges)


def test_gauges_read_known_fields(quiet):
    gauges = [{"type": "pressure", "name": "P_lattice", "at": [0.5, 0.3]},      # midway between rows
              {"type": "pressure", "name": "P_off", "at": [0.4137, 0.2291]},
              {"type": "velocity", "name": "U", "at": [0.4137, 0.2291]},
              {"type": "height", "name": "H", "at": [0.5]},
              {"type": "front", "name": "front"}]
    sim = block(quiet, gauges)
    state, params = sim.solver.state, sim.solver.params
    n_fluid = state.counts()[1]
    pos = state.pos.to_numpy()[:n_fluid]
    # constant velocity, linear pressure p = 100 + 2000 (x - 0.5) + 3000 (y - 0.3)
    vel = np.tile([0.3, -0.2], (n_fluid, 1))
    press = 100 + 2000 * (pos[:, 0] - 0.5) + 3000 * (pos[:, 1] - 0.3)
    sim.set_fluid(velocity=lambda p: vel, pressure=lambda p: press)
    values = sim.gauge_values()
    # symmetric neighbourhood: exact but for the volumes m/rho (1e-5 apart at this stiffness)
    assert values["P_lattice"] == pytest.approx(100.0, abs=1e-2)
    assert values["P_off"] == pytest.approx(100 + 2000 * (0.4137 - 0.5) + 3000 * (0.2291 - 0.3), rel=0.02)
    assert values["U_x"] == pytest.approx(0.3, rel=1e-9) and values["U_y"] == pytest.approx(-0.2, rel=1e-9)
    assert values["H"] == pytest.approx(0.6, abs=0.25 * 0.02)
    assert values["front"] == pytest.approx(1.0 - 0.01, rel=1e-12)
    assert params.pressure(state.rho.to_numpy()[:n_fluid]) == pytest.approx(press, rel=1e-9, abs=1e-6)


def test_wall_sensor_probes_one_and_a_half_h_into_the_fluid(quiet):
    h = math.sqrt(2) * 0.02  # coefh 1, dp 0.02
    gauges = [{"type": "pressure", "name": "P_wall", "at": [1.0, 0.3], "wall_normal": [-2.0, 0.0]},
              {"type": "pressure", "name": "P_probe", "at": [1.0 - 1.5 * h, 0.3]}]
    sim = block(quiet, gauges)
    n_fluid = sim.solver.state.counts()[1]
    pos = sim.solver.state.pos.to_numpy()[:n_fluid]
    sim.set_fluid(pressure=lambda p: 100 + 2000 * pos[:, 0])
    values = sim.gauge_values()
    assert values["P_wall"] == pytest.approx(values["P_probe"], rel=1e-12)
    assert values["P_wall"] == pytest.approx(100 + 2000 * (1.0 - 1.5 * h), rel=0.01)


def test_force_gauges_and_bodies_csv_read_one_pass_over_the_boundary(tmp_path, monkeypatch):
    """At a gauge time with bodies.csv on, the force gauge takes its force from the bodies' report:
    the boundary-force kernel runs once, and the two files agree to the bit."""
    raw = {"dim": 2, "dp": 0.05, "domain": {"min": [0, 0], "max": [2, 1]}, "time": {"end": 0.05, "gauge_every": 0.01},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2, 0.5]}}},
                        {"boundary": {"tank": {"min": [0, 0], "max": [2, 1]}, "open": "top"}},
                        {"boundary": {"box": {"min": [0.9, 0], "max": [1.1, 0.3]}}, "name": "block"}],
           "gauges": [{"type": "force", "name": "F", "body": "block"}],
           "output": {"dir": str(tmp_path / "out"), "bodies": True, "vtk": False, "hdf5": False, "frames": False,
                      "progress_every": 0, "checkpoint_every": 0}}
    sim = ts.Simulation(case_from_dict(raw))
    calls = []
    kernel = sim.solver.forces.boundary_forces
    monkeypatch.setattr(sim.solver.forces, "boundary_forces", lambda: calls.append(sim.time) or kernel())
    sim.run()
    gauges = np.genfromtxt(tmp_path / "out" / "gauges.csv", delimiter=",", names=True)
    bodies = np.genfromtxt(tmp_path / "out" / "bodies.csv", delimiter=",", names=True)
    assert len(calls) == len(gauges) == len(bodies) > 3
    np.testing.assert_array_equal(gauges["F_x"], bodies["block_Fx"])
    np.testing.assert_array_equal(gauges["F_y"], bodies["block_Fy"])
    assert np.abs(gauges["F_y"][1:]).min() > 0       # a real load: the water's weight beside the block


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
def test_body_loads_are_the_sums_of_their_particles_forces(quiet, monkeypatch, dim):
    """measure/body_loads.py: the force and torque on each body, summed on the device in blocks (7
    boundary slots a block here, so many blocks and a short last one), are numpy's f64 sums of
    m a over the body's particles and of (x - c) x (m a) about the centre given."""
    from taichisph.measure import body_loads

    monkeypatch.setattr(body_loads, "LOAD_BLOCK", 7)
    lo, hi = [0.0] * dim, [0.6] + [0.4] * (dim - 1)
    raw = {"dim": dim, "dp": 0.05, "domain": {"min": lo, "max": hi}, "time": {"end": 1.0},
           "geometry": [{"fluid": {"box": {"min": lo, "max": [0.6] + [0.4] * (dim - 2) + [0.35]}}},
                        {"boundary": {"tank": {"min": lo, "max": hi}, "open": "top"}, "name": "tank"},
                        {"boundary": {"box": {"min": [0.25] + [0.1] * (dim - 2) + [0.0],
                                              "max": [0.35] + [0.2] * (dim - 2) + [0.15]}}, "name": "block"}]}
    sim = ts.Simulation(case_from_dict(raw, {**quiet, "solver.precision": "f64"}), outputs=False)
    sim.advance(30)
    indices = list(sim.solver.body_names)
    centres = np.array([[0.3] + [0.2] * (dim - 1), [0.1] * dim])
    force, torque = sim.solver._body_loads(centres)
    state = sim.solver.state
    n_live, n_fluid = state.counts()
    pos, body = state.pos.to_numpy()[n_fluid:n_live], state.body.to_numpy()[n_fluid:n_live]
    load = state.acc.to_numpy()[n_fluid:n_live] * state.mass.to_numpy()[n_fluid:n_live, None]
    for k, index in enumerate(indices):
        mine = body == index
        arm = pos[mine] - centres[k]
        moment = (arm[:, 0] * load[mine, 1] - arm[:, 1] * load[mine, 0] if dim == 2
                  else np.cross(arm, load[mine]))
        scale = np.abs(load[mine]).sum()
        assert scale > 0
        np.testing.assert_allclose(force[k], load[mine].sum(axis=0), rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(torque[k], moment.sum(axis=0), rtol=0, atol=1e-12 * scale)


def test_a_height_gauge_by_volume_reads_a_thin_film_the_surface_rule_misses(quiet):
    """3D, Wendland, dp = 0.05 (h = sqrt(3) dp): films of one, two and three particle layers on
    the floor, each 8 dp wide, a gauge at each centre. By volume each reads its thickness n dp
    (the lattice sum of the kernel projected on the floor is 1 to a fraction of a percent; 1 %
    allowed). By the surface rule (fluid fraction 0.5) one layer reads as dry (its fraction peaks
    at 0.43), two and three read their thickness to a quarter dp."""
    dp = 0.05
    films = [(0.0, 1), (0.5, 2), (1.0, 3)]  # (x of the film's start, layers)
    raw = {"dim": 3, "dp": dp, "domain": {"min": [0, 0, 0], "max": [1.4, 0.4, 0.5]}, "time": {"end": 0.1},
           "physics": {"gravity": [0.0, 0.0, 0.0], "speed_of_sound": 10.0}, "solver": {"precision": "f64"},
           "geometry": [{"fluid": {"box": {"min": [x, 0, 0], "max": [x + 8 * dp, 0.4, n * dp]}}} for x, n in films],
           "gauges": [g for x, n in films for g in (
               {"type": "height", "name": f"S{n}", "at": [x + 4 * dp, 0.2]},
               {"type": "height", "name": f"V{n}", "at": [x + 4 * dp, 0.2], "measure": "volume"})]}
    values = ts.Simulation(case_from_dict(raw, quiet), outputs=False).gauge_values()
    for _, n in films:
        assert values[f"V{n}"] == pytest.approx(n * dp, rel=0.01), n
    assert values["S1"] == 0.0  # the foot of the line: the domain's floor
    assert values["S2"] == pytest.approx(2 * dp, abs=0.25 * dp)
    assert values["S3"] == pytest.approx(3 * dp, abs=0.25 * dp)


def test_measure_is_for_height_gauges_only(quiet):
    raw = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 0.1},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [1, 0.5]}}}],
           "gauges": [{"type": "pressure", "name": "P", "at": [0.5, 0.2], "measure": "volume"}]}
    with pytest.raises(ts.CaseError, match=r"gauges\[0\]\.measure.*'volume'.*no 'measure' for a pressure gauge"):
        case_from_dict(raw, quiet)
