"""A model is one module and one registry line: a viscosity model defined here, registered, is a
choice of the case's physics.viscosity.type with its own key checked by name, and PI runs its pair
term (written independently of sph/viscosity/artificial.py: Monaghan's Pi_ab with the coefficient
under another key, so the run must equal the artificial model's bit for bit)."""
import numpy as np
import pytest
import taichi as ti

import taichisph as ts
from taichisph.config.case import CaseError
from taichisph.config.schema import Number
from taichisph.sph import viscosity
from taichisph.sph.eos import Tait
from conftest import case_path


@ti.data_oriented
class BulkViscosity(viscosity.ViscosityModel):
    name = "test_bulk"
    doc = "Monaghan's bulk viscosity under a key of its own (a test)"
    keys = {"bulk": Number(0.1, low=0, high=1, doc="the bulk coefficient")}

    def __init__(self, section, params, state):
        super().__init__(section, params, state)
        self.bulk = section.bulk
        self.eos = Tait(params)

    @ti.func
    def momentum(self, prs, r, r2, fac, v_ab, rho_a, rho_b, c_a, mu, mass_b, scale: ti.template()):
        pi_ab = -scale * self.bulk * (c_a + self.eos.sound_speed(rho_b)) * ti.min(mu, 0.0) / (rho_a + rho_b)
        return -mass_b * (prs + pi_ab) * fac * r


@pytest.fixture
def bulk_model():
    viscosity.MODELS.register(BulkViscosity)
    yield BulkViscosity
    viscosity.MODELS.unregister(BulkViscosity.name)


def state_after(overrides, quiet, steps=40):
    case = ts.load_case(case_path("dambreak2d.yaml"), {**quiet, "dp": 0.05, **overrides})
    sim = ts.Simulation(case, outputs=False)
    sim.advance(steps)
    p = sim.particles()
    order = np.argsort(p["id"])
    return {k: p[k][order] for k in ("pos", "vel", "rho")}


def test_a_registered_model_runs_its_own_pair_term(bulk_model, quiet):
    ours = state_after({"physics.viscosity": {"type": "test_bulk", "bulk": 0.1}}, quiet)
    artificial = state_after({"physics.viscosity": {"type": "artificial", "alpha": 0.1}}, quiet)
    for key in ours:
        np.testing.assert_array_equal(ours[key], artificial[key], err_msg=key)
    weaker = state_after({"physics.viscosity": {"type": "test_bulk", "bulk": 0.02}}, quiet)
    assert not np.array_equal(weaker["vel"], ours["vel"])  # the key reaches the pair term


def test_a_registered_models_key_is_checked_by_name(bulk_model):
    with pytest.raises(CaseError) as err:
        ts.load_case(case_path("dambreak2d.yaml"), {"physics.viscosity": {"type": "test_bulk", "bulk": 2.0}})
    assert err.value.path == "physics.viscosity.bulk" and "<= 1" in str(err.value)
    with pytest.raises(CaseError, match="one of 'artificial', 'laminar', 'laminar_sps', 'test_bulk'"):
        ts.load_case(case_path("dambreak2d.yaml"), {"physics.viscosity.type": "bulk"})


def test_an_unregistered_model_is_not_a_choice():
    with pytest.raises(CaseError, match="one of 'artificial', 'laminar', 'laminar_sps'$"):
        ts.load_case(case_path("dambreak2d.yaml"), {"physics.viscosity.type": "test_bulk"})
