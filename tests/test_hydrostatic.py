"""Hydrostatic tank (cases/still_water.yaml): after the start-up, p = rho0 g depth at every probe,
the free surface stays at its height, and the net force of the water on the tank is its weight."""
import numpy as np
import pytest

RHO0, G, DEPTH, WIDTH = 1000.0, 9.81, 0.5, 1.0


@pytest.fixture(scope="module", params=[("wendland", "symplectic", "dbc"), ("cubic", "verlet", "dbc"),
                                        ("wendland", "symplectic", "mdbc")],
                ids=lambda p: "-".join(p))
def tank(request, still_water):
    """The tank to t = 1 s (conftest.still_water: under mDBC with Fourtakas' diffusion and the
    wall sensors too, which test_mdbc.py reads); gauges after the start-up transient."""
    return still_water(*request.param)


@pytest.mark.slow
def test_pressure_is_rho_g_depth(tank):
    """Tolerance rho0 g dp/2: a probe's kernel sum cannot place the water column better than half a
    particle spacing (98 Pa here, 2 % of the bottom pressure); under mDBC the wall sensors too."""
    case, _, data = tank
    for gauge in case.gauges:
        if gauge.type != "pressure":
            continue
        depth = DEPTH - gauge.at[1]
        measured = data[gauge.name.replace(".", "")]
        assert np.all(np.abs(measured - RHO0 * G * depth) < RHO0 * G * case.dp / 2), gauge.name


@pytest.mark.slow
def test_free_surface_stays_put(tank):
    case, _, data = tank
    assert np.all(np.abs(data["H"] - DEPTH) < case.dp / 2)


@pytest.mark.slow
def test_net_force_on_the_tank_is_the_weight_of_the_water(tank):
    _, excluded, data = tank
    weight = RHO0 * G * DEPTH * WIDTH  # per metre of tank (2D)
    # on average the weight to 0.3 %; each sample to 1 %: the column still rings acoustically
    # (period 4H/c0 = 0.045 s), more so with Verlet, whose scheme damps less
    assert abs(data["F_tank_y"].mean() + weight) < 0.003 * weight
    assert np.all(np.abs(data["F_tank_y"] + weight) < 0.01 * weight)
    assert np.all(np.abs(data["F_tank_x"]) < 0.001 * weight)
    assert excluded == 0
