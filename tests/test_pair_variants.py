"""The variants of NL and PI give the forces of the default (cell rows, gather) up to the order of
the sums: `solver.pairs: symmetric` (each pair once, the partner's share by atomics) and
`solver.neighbour_list: verlet` (lists kept over steps), alone and together. In f64 within 1e-9
of the largest value (seen: 1e-11; a missing or mis-signed pair term, or a missed neighbour, is
off by percent), for every term the physics has: cubic and Wendland kernels, Molteni and
Fourtakas diffusion, laminar viscosity with and without the sub-particle stress, shifting sums,
periodic neighbours, mDBC walls, a wavemaker and a floating body."""
import numpy as np
import pytest

import taichisph as ts
from taichisph.validation import references as ref
from conftest import case_path


def forces_after(path, overrides, quiet, variant, steps, setup=None):
    case = ts.load_case(case_path(path), {**quiet, **overrides, "solver.precision": "f64", **variant})
    sim = ts.Simulation(case, outputs=False)
    if setup:
        setup(sim)
    for _ in range(steps):
        sim.step()
    sim.solver.forces.compute()
    n_live = sim.solver.state.counts()[0]
    order = np.argsort(sim.solver.state.pid.to_numpy()[:n_live])
    names = ["acc", "drho"] + (["grad_c", "div_r"] if sim.solver.forces.shifting else [])
    return {k: getattr(sim.solver.state, k).to_numpy()[:n_live][order] for k in names}


def taylor_green(sim):
    sim.set_fluid(velocity=ref.taylor_green_velocity, pressure=ref.taylor_green_pressure)


VARIANTS = {"symmetric": {"solver.pairs": "symmetric"},
            "verlet": {"solver.neighbour_list": "verlet"},
            "classic verlet": {"solver.neighbour_list": "verlet", "solver.verlet.rebuild_every": 3},
            "symmetric verlet": {"solver.neighbour_list": "verlet", "solver.pairs": "symmetric"}}


DEFAULT_FORCES = {}  # (case, overrides, steps) -> the default's forces, shared by the variants' tests
SLOW = pytest.mark.slow  # the fast tier keeps symmetric pairs and Verlet lists on the first case


@pytest.mark.parametrize("variant", ["symmetric", "verlet", pytest.param("classic verlet", marks=SLOW),
                                     pytest.param("symmetric verlet", marks=SLOW)])
@pytest.mark.parametrize("path, overrides, setup, steps", [
    ("dambreak2d.yaml", {"dp": 0.04, "physics.kernel": "cubic"}, None, 100),
    pytest.param("dambreak2d.yaml", {"dp": 0.04, "physics.density_diffusion.type": "fourtakas",
                                     "physics.viscosity.type": "laminar_sps"}, None, 100, marks=SLOW),
    pytest.param("validation/poiseuille.yaml", {}, None, 100, marks=SLOW),
    # a piston ramping up and a free box: mDBC, laminar viscosity, Fourtakas' diffusion
    pytest.param("floating_box2d.yaml", {"dp": 0.04}, None, 100, marks=SLOW),
    # strong shifting (A = -50) amplifies rounding differences: 1e-13 at step 10 grew to 1e-6 by
    # step 70 (Verlet lists against cells, measured): compare at step 20
    pytest.param("validation/taylor_green.yaml", {"dp": 0.04}, taylor_green, 20, marks=SLOW),
])
def test_variants_give_the_default_forces(quiet, path, overrides, setup, steps, variant):
    key = (path, repr(sorted(overrides.items())), steps)
    if key not in DEFAULT_FORCES:  # each case's default run once for its variants
        DEFAULT_FORCES[key] = forces_after(path, overrides, quiet, {}, steps, setup)
    default = DEFAULT_FORCES[key]
    other = forces_after(path, overrides, quiet, VARIANTS[variant], steps, setup)
    for name, value in default.items():
        scale = np.abs(value).max()
        assert scale > 0
        np.testing.assert_allclose(other[name], value, rtol=0, atol=1e-9 * scale, err_msg=name)


@pytest.mark.slow
def test_verlet_lists_are_rebuilt_when_particles_move(quiet):
    """Improved lists: rebuilt once some particle has moved half the skin (a falling column moves,
    so more than the first build within 300 steps, far fewer than 300); classic: every C steps."""
    builds = {}
    for every in (0, 7):
        case = ts.load_case(case_path("dambreak2d.yaml"), {**quiet, "dp": 0.04, "solver.neighbour_list": "verlet",
                                                           "solver.verlet.rebuild_every": every})
        sim = ts.Simulation(case, outputs=False)
        for _ in range(300):
            sim.step()
        builds[every] = sim.solver.verlet.builds
    assert 1 < builds[0] < 100
    assert builds[7] == 1 + 300 // 7


def test_improved_verlet_lists_watch_a_moving_body(quiet):
    """A plate pushed at 2 m/s through still water (no gravity) moves half the skin in a few
    steps while the water has hardly moved: the improved lists must be rebuilt for the plate's
    motion, or the water it reaches is missed. Forces as the cell rows give them at step 60."""
    plate = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 1.0},
             "physics": {"gravity": [0.0, 0.0], "speed_of_sound": 20.0}, "solver": {"precision": "f64"},
             "geometry": [{"fluid": {"box": {"min": [0.3, 0.2], "max": [0.9, 0.8]}}},
                          {"boundary": {"box": {"min": [0.2, 0.3], "max": [0.26, 0.7]}}, "name": "plate",
                           "motion": {"type": "linear", "velocity": [2.0, 0.0]}}]}
    from taichisph.config.case import case_from_dict

    forces, builds = {}, {}
    for name, variant in (("cells", {}), ("verlet", {"neighbour_list": "verlet"})):
        raw = {**plate, "solver": {**plate["solver"], **variant}}
        sim = ts.Simulation(case_from_dict(raw, quiet), outputs=False)
        sim.advance(60)
        sim.solver.forces.compute()
        n_live = sim.solver.state.counts()[0]
        order = np.argsort(sim.solver.state.pid.to_numpy()[:n_live])
        forces[name] = sim.solver.state.acc.to_numpy()[:n_live][order]
        builds[name] = sim.solver.verlet.builds if sim.solver.verlet else 0
        speed = np.abs(sim.solver.state.vel.to_numpy()[:sim.solver.state.counts()[1]]).max()
    assert builds["verlet"] > 2
    assert speed > 0.1  # the plate has reached the water
    scale = np.abs(forces["cells"]).max()
    np.testing.assert_allclose(forces["verlet"], forces["cells"], rtol=0, atol=1e-9 * scale)


def test_verlet_lists_past_32_bit_indices_are_refused_with_the_limit():
    """A 3D list of 479 slots a particle (h = sqrt(3) dp, skin 0.1 of 2h) for 4.5 million particles
    indexes past 2^31: refused before anything is allocated, naming the most particles it can take
    (the driver names the key, solver.neighbour_list); 4 million fit."""
    from taichisph.sph.verlet_lists import ListTooLarge, check_list_size

    with pytest.raises(ListTooLarge, match=r"at most 4,483,\d{3} particles"):
        check_list_size(4_500_000, 479)
    check_list_size(4_000_000, 479)
