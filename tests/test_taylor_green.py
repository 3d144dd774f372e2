"""Taylor-Green vortex (cases/validation/taylor_green.yaml), Re = 100, 50 x 50 particles:
max|u| decays as exp(-8 pi^2 t / Re), the comparison and tolerances of its validation spec.
Also: the free-surface indicator div r that shifting uses is dim in the bulk and falls at a surface."""
import numpy as np
import pytest

from conftest import fluid_block, validation

@pytest.mark.slow
def test_taylor_green_vortex_decays_at_the_viscous_rate(tmp_path):
    """The spec's test tier (taichisph/validation/specs/exact.py), to t = 0.5 s."""
    report = validation("taylor_green", tmp_path)
    assert report.records[0].excluded == 0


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
