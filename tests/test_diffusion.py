"""Density diffusion (Molteni & Colagrossi 2009) is a diffusion: it lowers a density peak, raises
its surroundings and conserves mass (sum_a V_a D_a = 0: the pair terms are antisymmetric);
Fourtakas et al. (2019) leave a hydrostatic density field alone."""
import numpy as np
import pytest

from conftest import fluid_block


def block(quiet, diffusion, gravity):
    return fluid_block(quiet, (0.2, 0.2), (0.8, 0.8),
                       physics={"gravity": gravity, "speed_of_sound": 20.0,
                                "density_diffusion": {"type": diffusion, "delta": 0.1}})


def drho(sim, rho):
    state = sim.solver.state
    n_live, _ = state.counts()
    state.rho.from_numpy(rho.astype(state.np_real))
    sim.solver.forces.compute()
    return state.drho.to_numpy()[:n_live]


@pytest.mark.parametrize("diffusion", ["molteni", "fourtakas"])
def test_diffusion_smooths_a_density_bump_and_conserves_mass(quiet, diffusion):
    sim = block(quiet, diffusion, [0.0, 0.0])
    pos = sim.solver.state.pos.to_numpy()
    r2 = ((pos - 0.5) ** 2).sum(1)
    rho = 1000.0 * (1 + 0.01 * np.exp(-r2 / 0.01))
    rate = drho(sim, rho)  # at rest: the continuity term is zero, only diffusion acts
    centre, ring = np.argmin(r2), np.argmin(np.abs(np.sqrt(r2) - 0.2))
    assert rate[centre] < 0 < rate[ring]
    volume = sim.solver.state.mass.to_numpy()[: len(rate)] / rho
    interior = np.all((pos > 0.25) & (pos < 0.75), axis=1)  # free-surface particles see half a kernel
    assert abs((volume * rate).sum()) < 1e-9 * np.abs(volume * rate).sum()
    assert rate[interior].min() < 0 < rate[interior].max()


@pytest.mark.slow
def test_fourtakas_leaves_hydrostatic_density_alone(quiet):
    """The (linearised) hydrostatic density field: Molteni's term diffuses it where the kernel is
    cut by the free surface, Fourtakas' term is zero everywhere (to rounding)."""
    rates = {}
    for diffusion in ("molteni", "fourtakas"):
        sim = block(quiet, diffusion, [0.0, -9.81])
        pos = sim.solver.state.pos.to_numpy()
        rho = 1000.0 * (1 + 9.81 * (0.8 - pos[:, 1]) / 20.0 ** 2)  # rho0 (1 + g depth / c0^2)
        rates[diffusion] = np.abs(drho(sim, rho)).max()
    assert rates["molteni"] > 0.1  # kg/m^3/s: a real flux, visible at this scale
    assert rates["fourtakas"] < 1e-6 * rates["molteni"]
