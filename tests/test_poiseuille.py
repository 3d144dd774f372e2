"""Transient Poiseuille flow between plates (cases/validation/poiseuille.yaml) against the series
solution of Morris, Fox & Zhu (1997): laminar viscosity, a body force and a periodic axis at once.

Dynamic boundary particles put the no-slip wall at the first row of wall particles, dp/2 outside
the nominal plate faces (the fluid's viscous operator sees wall particles at rest there), so the
reference uses the channel width between those rows, L + dp. Tolerance 5 % of the steady u_max:
the effective DBC wall is only known to about dp/4 (English et al. 2021), which moves u_max by
about 2.5 % at L/dp = 20. Modified boundaries with no-slip wall velocities (sph/boundary/mdbc.py) put the
wall at the plate's face: width L.
"""
import numpy as np
import pytest

import taichisph as ts
from taichisph.validation.references import poiseuille_velocity
from conftest import case_path

NU, F, L = 1e-6, 2e-4, 1e-3


# (physics overrides, how far outside the plate's face the wall lies in dp, tolerance): DBC puts
# the wall at the first row of wall particles; mDBC with no-slip wall velocities puts it at the
# face itself, known exactly, so its tolerance leaves out DBC's dp/4 (3 %: at steady state the
# profile is 2.4 % off, the scheme's own error at L/dp = 20).
WALLS = {"dbc": ({}, 0.5, 0.05),
         "mdbc-no_slip": ({"physics.boundary": "mdbc", "physics.wall_velocity": "no_slip"}, 0.0, 0.03)}


@pytest.mark.slow
@pytest.mark.parametrize("walls", list(WALLS))
def test_poiseuille_profile_follows_the_series_solution(quiet, walls):
    physics, outside, tolerance = WALLS[walls]
    case = ts.load_case(case_path("validation/poiseuille.yaml"), overrides={**quiet, **physics})
    sim = ts.Simulation(case, outputs=False)
    width, y0 = L + 2 * outside * case.dp, -outside * case.dp
    u_steady = F * width ** 2 / (8 * NU)
    for t in (0.0225, 0.045, 0.1125, 0.225, 1.0):  # Morris et al.'s times, then steady
        sim.run(until=t)
        p = sim.particles()
        fluid = p["kind"] == 0
        y = p["pos"][fluid, 1] - y0
        u = p["vel"][fluid, 0]
        assert np.abs(u - poiseuille_velocity(y, sim.time, width, NU, F)).max() < tolerance * u_steady, t
        assert np.abs(p["vel"][fluid, 1]).max() < 0.01 * u_steady
    assert sim.excluded == 0
    assert u.max() == pytest.approx(u_steady, rel=tolerance)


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
