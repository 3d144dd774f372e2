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
    state = sim.state
    n_live, _ = state.counts()
    state.rho.fill(1000.0)  # uniform: no pressure gradient
    state.vel.from_numpy(vel.astype(state.np_real))
    sim.forces.compute()
    return state.acc.to_numpy()[:n_live]


@pytest.mark.parametrize("kernel", ["wendland", "cubic"])
def test_laminar_viscosity_is_nu_laplacian(quiet, kernel):
    sim = lattice(quiet, kernel)
    pos = sim.state.pos.to_numpy()
    bulk = np.all((pos > 0.15) & (pos < 0.85), axis=1)  # beyond the kernel support of the edges
    parabola = np.column_stack([pos[:, 1] ** 2, np.zeros(len(pos))])
    acc = acceleration(sim, parabola)
    # Morris' operator is second-order accurate on a regular lattice: 2 % at 2h/L ~ 0.06
    np.testing.assert_allclose(acc[bulk, 0], 2 * NU, rtol=0.02)
    assert np.abs(acc[bulk, 1]).max() < 1e-6 * 2 * NU
    shear = np.column_stack([pos[:, 1], np.zeros(len(pos))])
    assert np.abs(acceleration(sim, shear)[bulk]).max() < 1e-6 * 2 * NU
