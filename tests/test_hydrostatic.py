"""Hydrostatic tank (cases/still_water.yaml): after the start-up, p = rho0 g depth at every probe,
the free surface stays at its height, and the net force of the water on the tank is its weight."""
import numpy as np
import pytest

import taichisph as ts
from conftest import case_path

RHO0, G, DEPTH, WIDTH = 1000.0, 9.81, 0.5, 1.0


@pytest.fixture(scope="module", params=[("wendland", "symplectic", "dbc"), ("cubic", "verlet", "dbc"),
                                        ("wendland", "symplectic", "mdbc")],
                ids=lambda p: "-".join(p))
def still_water(request, tmp_path_factory):
    kernel, integrator, boundary = request.param
    quiet = {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
             "output.dir": str(tmp_path_factory.mktemp("still")), "time.end": 1.0,
             "output.vtk": False, "output.hdf5": False, "output.frames": False,
             "physics.kernel": kernel, "solver.integrator": integrator, "physics.boundary": boundary}
    case = ts.load_case(case_path("still_water.yaml"), overrides=quiet)
    sim = ts.Simulation(case)
    sim.run()
    data = np.genfromtxt(f"{case.output.dir}/gauges.csv", delimiter=",", names=True)
    return case, sim, data[data["time"] >= 0.5]  # after the start-up transient


def test_pressure_is_rho_g_depth(still_water):
    """Tolerance rho0 g dp/2: a probe's kernel sum cannot place the water column better than half a
    particle spacing (98 Pa here, 2 % of the bottom pressure)."""
    case, _, data = still_water
    for gauge in case.gauges:
        if gauge.type != "pressure":
            continue
        depth = DEPTH - gauge.at[1]
        measured = data[gauge.name.replace(".", "")]
        assert np.all(np.abs(measured - RHO0 * G * depth) < RHO0 * G * case.dp / 2), gauge.name


def test_free_surface_stays_put(still_water):
    case, _, data = still_water
    assert np.all(np.abs(data["H"] - DEPTH) < case.dp / 2)


def test_net_force_on_the_tank_is_the_weight_of_the_water(still_water):
    _, sim, data = still_water
    weight = RHO0 * G * DEPTH * WIDTH  # per metre of tank (2D)
    # on average the weight to 0.3 %; each sample to 1 %: the column still rings acoustically
    # (period 4H/c0 = 0.045 s), more so with Verlet, whose scheme damps less
    assert abs(data["F_tank_y"].mean() + weight) < 0.003 * weight
    assert np.all(np.abs(data["F_tank_y"] + weight) < 0.01 * weight)
    assert np.all(np.abs(data["F_tank_x"]) < 0.001 * weight)
    assert sim.excluded == 0
