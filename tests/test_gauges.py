"""Gauges read back known fields exactly: a constant field anywhere in the fluid (Shepard
normalisation), a linear pressure field at points where the lattice is symmetric, the free surface
of a block to within a quarter spacing, the front of a block at its last particle row, and a wall
sensor (`wall_normal`) at its probe point 1.5h into the fluid."""
import math

import numpy as np
import pytest

from conftest import fluid_block


def block(quiet, gauges):
    return fluid_block(quiet, box_max=(1.0, 0.6), physics={"speed_of_sound": 1000.0}, gauges=gauges)


def test_gauges_read_known_fields(quiet):
    gauges = [{"type": "pressure", "name": "P_lattice", "at": [0.5, 0.3]},      # midway between rows
              {"type": "pressure", "name": "P_off", "at": [0.4137, 0.2291]},
              {"type": "velocity", "name": "U", "at": [0.4137, 0.2291]},
              {"type": "height", "name": "H", "at": [0.5]},
              {"type": "front", "name": "front"}]
    sim = block(quiet, gauges)
    state, params = sim.state, sim.params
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
    n_fluid = sim.state.counts()[1]
    pos = sim.state.pos.to_numpy()[:n_fluid]
    sim.set_fluid(pressure=lambda p: 100 + 2000 * pos[:, 0])
    values = sim.gauge_values()
    assert values["P_wall"] == pytest.approx(values["P_probe"], rel=1e-12)
    assert values["P_wall"] == pytest.approx(100 + 2000 * (1.0 - 1.5 * h), rel=0.01)
