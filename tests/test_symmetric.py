"""`solver.pairs: symmetric` (each pair once, the partner's share by atomics) gives the forces of
the default gather, up to the order of the sums: in f64 within 1e-9 of the largest value (seen:
1e-11; a missing or mis-signed pair term would be off by percent), for every term the physics
has: cubic and Wendland kernels, Molteni and Fourtakas diffusion, laminar viscosity, shifting
sums, periodic neighbours."""
import numpy as np
import pytest

import taichisph as ts
from taichisph import references as ref
from conftest import case_path


def forces_after(path, overrides, quiet, pairs, steps, setup=None):
    case = ts.load_case(case_path(path), {**quiet, **overrides, "solver.precision": "f64", "solver.pairs": pairs})
    sim = ts.Simulation(case, outputs=False)
    if setup:
        setup(sim)
    for _ in range(steps):
        sim.step()
    sim.forces.compute()
    n_live = sim.state.counts()[0]
    order = np.argsort(sim.state.pid.to_numpy()[:n_live])
    names = ["acc", "drho"] + (["grad_c", "div_r"] if sim.forces.shifting else [])
    return {k: getattr(sim.state, k).to_numpy()[:n_live][order] for k in names}


def taylor_green(sim):
    sim.set_fluid(velocity=ref.taylor_green_velocity, pressure=ref.taylor_green_pressure)


@pytest.mark.parametrize("path, overrides, setup", [
    ("dambreak2d.yaml", {"dp": 0.04, "physics.kernel": "cubic"}, None),
    ("dambreak2d.yaml", {"dp": 0.04, "physics.density_diffusion.type": "fourtakas"}, None),
    ("validation/poiseuille.yaml", {}, None),
    ("validation/taylor_green.yaml", {"dp": 0.04}, taylor_green),
])
def test_symmetric_pairs_give_the_gather_forces(quiet, path, overrides, setup):
    gather = forces_after(path, overrides, quiet, "gather", 100, setup)
    symmetric = forces_after(path, overrides, quiet, "symmetric", 100, setup)
    for name, value in gather.items():
        scale = np.abs(value).max()
        assert scale > 0
        np.testing.assert_allclose(symmetric[name], value, rtol=0, atol=1e-9 * scale, err_msg=name)
