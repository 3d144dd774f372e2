"""Transient Poiseuille flow between plates (cases/validation/poiseuille.yaml) against the series
solution of Morris, Fox & Zhu (1997): laminar viscosity, a body force and a periodic axis at once.

Dynamic boundary particles put the no-slip wall at the first row of wall particles, dp/2 outside
the nominal plate faces (the fluid's viscous operator sees wall particles at rest there), so the
reference uses the channel width between those rows, L + dp. Tolerance 5 % of the steady u_max:
the effective DBC wall is only known to about dp/4 (English et al. 2021), which moves u_max by
about 2.5 % at L/dp = 20.
"""
import numpy as np
import pytest

import taichisph as ts
from taichisph.references import poiseuille_velocity
from conftest import case_path

NU, F, L = 1e-6, 2e-4, 1e-3


def test_poiseuille_profile_follows_the_series_solution(quiet):
    case = ts.load_case(case_path("validation/poiseuille.yaml"), overrides=quiet)
    sim = ts.Simulation(case, outputs=False)
    width = L + case.dp
    u_steady = F * width ** 2 / (8 * NU)
    for t in (0.0225, 0.045, 0.1125, 0.225, 1.0):  # Morris et al.'s times, then steady
        sim.run(until=t)
        p = sim.particles()
        fluid = p["kind"] == 0
        y = p["pos"][fluid, 1] + case.dp / 2
        u = p["vel"][fluid, 0]
        assert np.abs(u - poiseuille_velocity(y, sim.time, width, NU, F)).max() < 0.05 * u_steady, t
        assert np.abs(p["vel"][fluid, 1]).max() < 0.01 * u_steady
    assert sim.excluded == 0
    assert u.max() == pytest.approx(u_steady, rel=0.05)
