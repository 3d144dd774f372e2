"""Taylor-Green vortex (cases/validation/taylor_green.yaml), Re = 100, 50 x 50 particles:
max|u| decays as exp(-8 pi^2 t / Re). Tolerance 3 % on max|u| and 5 % on the velocity field
(L2, relative): WCSPH at this resolution with particle shifting; published WCSPH/TVF results at
50^2 (Adami et al. 2013) stay within 1-2 %, and the field norm carries the particle noise too.
Also: the free-surface indicator div r that shifting uses is dim in the bulk and falls at a surface."""
import math

import numpy as np
import pytest

import taichisph as ts
from taichisph.validation.references import taylor_green_pressure, taylor_green_velocity
from conftest import case_path, fluid_block

U, RE = 1.0, 100.0


@pytest.mark.slow
def test_taylor_green_vortex_decays_at_the_viscous_rate(quiet):
    case = ts.load_case(case_path("validation/taylor_green.yaml"), overrides=quiet)
    sim = ts.Simulation(case, outputs=False)
    sim.set_fluid(velocity=taylor_green_velocity, pressure=taylor_green_pressure)
    for t in (0.1, 0.2, 0.3, 0.4, 0.5):
        sim.run(until=t)
        p = sim.particles()
        speed = np.linalg.norm(p["vel"], axis=1)
        exact = taylor_green_velocity(p["pos"], sim.time)
        assert speed.max() == pytest.approx(U * math.exp(-8 * np.pi ** 2 * sim.time / RE), rel=0.03), t
        l2 = np.sqrt(((p["vel"] - exact) ** 2).sum(1).mean() / (exact ** 2).sum(1).mean())
        assert l2 < 0.05, t
    assert sim.excluded == 0


def test_free_surface_indicator(quiet):
    sim = fluid_block(quiet, box_max=(1.0, 0.5),
                      solver={"shifting": {"coef": -2, "free_surface": 1.5}})
    sim.solver.forces.compute()
    n_fluid = sim.solver.state.counts()[1]
    pos = sim.solver.state.pos.to_numpy()[:n_fluid]
    div_r = sim.solver.state.div_r.to_numpy()[:n_fluid]
    bulk = np.all((pos > 0.1) & (pos < 0.4), axis=1)
    np.testing.assert_allclose(div_r[bulk], 2.0, rtol=0.02)
    top = pos[:, 1] > 0.5 - 0.02
    assert np.all(div_r[top] < 1.5)
