"""The laminar viscosity operator (Morris et al. 1997) is nu times the Laplacian of the velocity:
on a lattice at rest in pressure (uniform density, no gravity), a velocity u = (y^2, 0) gives
du/dt = 2 nu and a linear shear u = (y, 0) gives none, away from the free surface."""
import numpy as np
import pytest

from conftest import fluid_block

NU = 1e-2


def lattice(quiet, kernel):
    return fluid_block(quiet, physics={"kernel": kernel, "viscosity": {"type": "laminar", "nu": NU},
                                       "density_diffusion": {"type": "none"}})


def acceleration(sim, vel):
    state = sim.solver.state
    n_live, _ = state.counts()
    state.rho.fill(1000.0)  # uniform: no pressure gradient
    state.vel.from_numpy(vel.astype(state.np_real))
    sim.solver.forces.compute()
    return state.acc.to_numpy()[:n_live]


@pytest.mark.parametrize("kernel", ["wendland", "cubic"])
def test_laminar_viscosity_is_nu_laplacian(quiet, kernel):
    sim = lattice(quiet, kernel)
    pos = sim.solver.state.pos.to_numpy()
    bulk = np.all((pos > 0.15) & (pos < 0.85), axis=1)  # beyond the kernel support of the edges
    parabola = np.column_stack([pos[:, 1] ** 2, np.zeros(len(pos))])
    acc = acceleration(sim, parabola)
    # Morris' operator is second-order accurate on a regular lattice: 2 % at 2h/L ~ 0.06
    np.testing.assert_allclose(acc[bulk, 0], 2 * NU, rtol=0.02)
    assert np.abs(acc[bulk, 1]).max() < 1e-6 * 2 * NU
    shear = np.column_stack([pos[:, 1], np.zeros(len(pos))])
    assert np.abs(acceleration(sim, shear)[bulk]).max() < 1e-6 * 2 * NU


CS, CI = 0.12, 0.0066  # the defaults of laminar_sps: Smagorinsky's and Blin et al.'s constants


def sps_lattice(quiet):
    return fluid_block(quiet, physics={"viscosity": {"type": "laminar_sps", "nu": NU},
                                       "density_diffusion": {"type": "none"}})


@pytest.mark.slow
def test_sub_particle_stress_of_a_shear_and_of_an_expansion(quiet):
    """Dalrymple & Rogers' closure (sph/viscosity/laminar_sps.py) on linear velocity fields, where the SPH velocity
    gradient is exact on a lattice away from its edges: a shear u = (g y, 0) has S_xy = g/2, |S| = g,
    so tau_xy/rho = (C_s dp)^2 g^2 and tau_xx/rho = tau_yy/rho = -2/3 C_I dp^2 g^2; an expansion
    u = e (x, y) has S = e I, |S| = 2 e, tau_xx/rho = nu_t (2 e - 4/3 e) - 2/3 C_I dp^2 4 e^2.
    Stored: tau / rho^2."""
    sim = sps_lattice(quiet)
    pos = sim.solver.state.pos.to_numpy()
    bulk = np.all((pos > 0.15) & (pos < 0.85), axis=1)
    dp, rho, g, e = 0.02, 1000.0, 3.0, 2.0
    acceleration(sim, np.column_stack([g * pos[:, 1], np.zeros(len(pos))]))
    strain, tau = sim.solver.state.strain.to_numpy()[bulk], sim.solver.state.sps_tau.to_numpy()[bulk]
    np.testing.assert_allclose(strain[:, 1], g / 2, rtol=0.01)
    assert np.abs(strain[:, [0, 2]]).max() < 1e-9 * g
    np.testing.assert_allclose(tau[:, 1] * rho, (CS * dp) ** 2 * g ** 2, rtol=0.02)
    np.testing.assert_allclose(tau[:, [0, 2]] * rho, -2 / 3 * CI * dp ** 2 * g ** 2, rtol=0.02)
    acceleration(sim, e * pos)
    strain, tau = sim.solver.state.strain.to_numpy()[bulk], sim.solver.state.sps_tau.to_numpy()[bulk]
    np.testing.assert_allclose(strain[:, [0, 2]], e, rtol=0.01)
    nu_t = (CS * dp) ** 2 * 2 * e
    np.testing.assert_allclose(tau[:, [0, 2]] * rho, nu_t * 2 / 3 * e - 8 / 3 * CI * dp ** 2 * e ** 2, rtol=0.02)
    assert np.abs(tau[:, 1]).max() * rho < 1e-6 * nu_t * e


def test_sub_particle_stress_accelerates_the_fluid_by_its_divergence(quiet):
    """A stress with tau_xy / rho^2 = k x on a lattice at rest (uniform density, no gravity): the
    momentum term sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad W is rho d(tau_yx/rho^2)/dx =
    (0, rho k) away from the edges, as a pressure's symmetric form is grad P / rho."""
    sim = sps_lattice(quiet)
    state = sim.solver.state
    pos = state.pos.to_numpy()
    bulk = np.all((pos > 0.15) & (pos < 0.85), axis=1)
    k = 1e-3
    tau = np.zeros((state.capacity, 3))
    tau[:, 1] = k * pos[:, 0]
    state.sps_tau.from_numpy(tau.astype(state.np_real))
    acc = acceleration(sim, np.zeros_like(pos))
    np.testing.assert_allclose(acc[bulk, 1], 1000.0 * k, rtol=0.01)
    assert np.abs(acc[bulk, 0]).max() < 1e-6 * 1000.0 * k
