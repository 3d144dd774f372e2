"""Transient Poiseuille flow between plates (cases/validation/poiseuille.yaml) against the series
solution of Morris, Fox & Zhu (1997): laminar viscosity, a body force and a periodic axis at once.

Dynamic boundary particles put the no-slip wall at the first row of wall particles, dp/2 outside
the nominal plate faces (the fluid's viscous operator sees wall particles at rest there), so the
reference uses the channel width between those rows, L + dp. Tolerance 5 % of the steady u_max:
the effective DBC wall is only known to about dp/4 (English et al. 2021), which moves u_max by
about 2.5 % at L/dp = 20. Modified boundaries with no-slip wall velocities (sph/boundary/mdbc.py) put the
wall at the plate's face: width L. The comparison and its tolerances are the validation spec's
(taichisph/validation/specs/exact.py), run here at its test tier.
"""
import numpy as np
import pytest

import taichisph as ts
from conftest import case_path, validation

F = 2e-4  # the case's body force


@pytest.mark.slow
def test_poiseuille_profile_follows_the_series_solution(tmp_path):
    """The spec's test tier (taichisph/validation/specs/exact.py: both walls, its tolerances);
    besides, the flow stays along the plates and no particle leaves."""
    report = validation("poiseuille", tmp_path, keep_particles=True)
    for record in report.records:
        fluid = record.end["vel"][record.end["kind"] == 0]
        assert np.abs(fluid[:, 1]).max() < 0.01 * fluid[:, 0].max()
        assert record.excluded == 0


@pytest.mark.slow
def test_free_slip_plates_let_the_water_slide_as_a_plug(quiet):
    """mDBC with free-slip wall velocities: the plates exert no shear, so the body force
    accelerates all the water alike, u = F t (no-slip plates would hold the middle to half of
    that by t = 0.225 s). Within 3 %: the wall shows the velocity of the step's start, which lags
    the water by F dt, and at this viscous time step (nu dt / dp^2 = 0.24) the layer next to it
    feels that lag (1.6 % here)."""
    case = ts.load_case(case_path("validation/poiseuille.yaml"), overrides={
        **quiet, "physics.boundary": "mdbc", "physics.wall_velocity": "free_slip"})
    sim = ts.Simulation(case, outputs=False)
    sim.run(until=0.225)
    p = sim.particles()
    fluid = p["kind"] == 0
    np.testing.assert_allclose(p["vel"][fluid, 0], F * sim.time, rtol=0.03)
    assert np.abs(p["vel"][fluid, 1]).max() < 1e-3 * F * sim.time
