"""The cell-list neighbour search finds exactly the brute-force neighbours within 2h."""
import numpy as np
import taichi as ti
import pytest

import taichisph as ts
from taichisph.config.case import case_from_dict


def random_cloud_case(dim, cell, quiet):
    lo, hi = [0.0] * dim, [1.0] * dim
    raw = {"dim": dim, "dp": 0.05 if dim == 2 else 0.1, "domain": {"min": lo, "max": hi},
           "solver": {"cell": cell, "precision": "f64"}, "time": {"end": 0.1},
           "geometry": [{"fluid": {"box": {"min": lo, "max": [0.6] * dim}}},
                        {"boundary": {"tank": {"min": lo, "max": hi}}}], "output": {}}
    return case_from_dict(raw, overrides=quiet)


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("cell", ["2h", "h"])
def test_cell_list_matches_brute_force(dim, cell, quiet):
    sim = ts.Simulation(random_cloud_case(dim, cell, quiet), outputs=False)
    state = sim.solver.state
    n_live, n_fluid = state.counts()
    rng = np.random.default_rng(7 * dim + len(cell))
    pos = rng.uniform(-0.1, 1.1, size=(state.capacity, dim))  # every particle scattered at random
    pos[:n_fluid] = rng.uniform(0.0, 1.0, size=(n_fluid, dim))  # fluid inside the domain
    state.pos.from_numpy(pos.astype(state.np_real))
    sim.solver.grid.update()
    count = ti.field(ti.i32, state.capacity)
    id_sum = ti.field(ti.i32, state.capacity)
    sim.solver.forces.neighbours.count(count, id_sum)
    pos = state.pos.to_numpy()[:n_live].astype(np.float64)
    pid = state.pid.to_numpy()[:n_live]
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1)
    support2 = (2 * sim.solver.params.h) ** 2
    near = (d2 < support2) & ~np.eye(n_live, dtype=bool)
    # pairs within a rounding error of the support radius could go either way
    edge = np.abs(d2 - support2) < 1e-9 * support2
    assert not np.any(edge & near), "a pair sits on the support radius (rounding): change the seed"
    np.testing.assert_array_equal(count.to_numpy()[:n_live], near.sum(1))
    np.testing.assert_array_equal(id_sum.to_numpy()[:n_live], (near * pid[None, :]).sum(1))
    assert near.sum(1).mean() > 10  # the test sees real neighbourhoods


@pytest.mark.parametrize("block", [7, 100])
def test_the_blocked_prefix_sum_gives_every_bin_its_first_slot(quiet, monkeypatch, block):
    """NL's scan (cells.py): whatever the block size, start[b] is the number of particles in the
    bins before b (numpy's cumulative sum of the counts of the particles' bin keys), so the sort,
    and every sum after it, is the same; 7 or 100 bins a block cut this grid's 801 bins into many
    blocks, the last one short. The scatter's cursors (the count field, reused) end where the next
    bin starts."""
    from taichisph.sph import cells

    monkeypatch.setattr(cells, "SCAN_BLOCK", block)
    sim = ts.Simulation(random_cloud_case(2, "h", quiet), outputs=False)
    state, grid = sim.solver.state, sim.solver.grid
    rng = np.random.default_rng(3)
    n_live, n_fluid = state.counts()
    pos = state.pos.to_numpy()
    pos[:n_fluid] = rng.uniform(0.0, 1.0, size=(n_fluid, 2))
    state.pos.from_numpy(pos)
    grid.update()
    count = np.bincount(grid.key.to_numpy()[:n_live], minlength=grid.n_bins)
    start = grid.start.to_numpy()
    assert grid.n_bins % block != 0 and grid.n_blocks > 1
    np.testing.assert_array_equal(start, np.concatenate([[0], np.cumsum(count)]))
    np.testing.assert_array_equal(grid.count.to_numpy(), start[1:])
    assert start[-1] == n_live and count.max() > 1


@pytest.mark.parametrize("cell_order", ["x", "id"])
def test_sorted_order_is_by_group_cell_then_x_and_id(quiet, cell_order):
    """NL's order: group, cell, then (solver.cell_order) x and id, or id alone; x ties (the
    initial lattice has many) go by id."""
    sim = ts.Simulation(random_cloud_case(2, "2h", {**quiet, "solver.cell_order": cell_order}), outputs=False)
    n_live, n_fluid = sim.solver.state.counts()
    pos = sim.solver.state.pos.to_numpy()
    rng = np.random.default_rng(5)
    half = n_fluid // 2  # half the fluid scattered, half still on the lattice (x ties)
    pos[:half] = rng.uniform(0.0, 1.0, size=(half, 2))
    sim.solver.state.pos.from_numpy(pos)
    sim.solver.grid.update()
    pos = sim.solver.state.pos.to_numpy()[:n_live]
    pid = sim.solver.state.pid.to_numpy()[:n_live]
    cells = np.floor((pos - sim.solver.grid_lo) / sim.solver.params.cell_size).astype(int)
    nx = sim.solver.grid.ncell[0]
    linear = cells[:, 0] + nx * cells[:, 1] + sim.solver.grid.n_cells * (np.arange(n_live) >= n_fluid)
    keys = (pid, pos[:, 0], linear) if cell_order == "x" else (pid, linear)
    np.testing.assert_array_equal(np.lexsort(keys), np.arange(n_live))


@pytest.mark.parametrize("dim, periodic", [(2, ["x"]), (2, ["x", "y"]), (2, ["y"]), (3, ["x"])])
@pytest.mark.parametrize("cell", ["2h", "h"])
def test_periodic_neighbours_match_minimum_image_brute_force(dim, periodic, cell, quiet):
    hi = [1.0, 1.0] if dim == 2 else [1.0, 0.5, 0.5]
    raw = {"dim": dim, "dp": 0.05 if dim == 2 else 0.0625,
           "domain": {"min": [0.0] * dim, "max": hi, "periodic": periodic},
           "solver": {"cell": cell, "precision": "f64"}, "time": {"end": 0.1},
           "geometry": [{"fluid": {"box": {"min": [0.0] * dim, "max": hi}}}]}
    sim = ts.Simulation(case_from_dict(raw, overrides=quiet), outputs=False)
    state = sim.solver.state
    n_live = state.counts()[0]
    rng = np.random.default_rng(3)
    pos = rng.uniform(0.0, 1.0, size=(n_live, dim)) * np.asarray(hi)
    state.pos.from_numpy(pos)
    sim.solver.grid.update()
    count = ti.field(ti.i32, state.capacity)
    id_sum = ti.field(ti.i32, state.capacity)
    sim.solver.forces.neighbours.count(count, id_sum)
    pos = state.pos.to_numpy()[:n_live]
    pid = state.pid.to_numpy()[:n_live]
    r = pos[:, None, :] - pos[None, :, :]
    for a, name in enumerate("xyz"[:dim]):
        if name in periodic:
            r[..., a] -= hi[a] * np.round(r[..., a] / hi[a])
    d2 = (r ** 2).sum(-1)
    support2 = (2 * sim.solver.params.h) ** 2
    near = (d2 < support2) & ~np.eye(n_live, dtype=bool)
    assert not np.any(np.abs(d2 - support2) < 1e-9 * support2)
    np.testing.assert_array_equal(count.to_numpy()[:n_live], near.sum(1))
    np.testing.assert_array_equal(id_sum.to_numpy()[:n_live], (near * pid[None, :]).sum(1))


@pytest.mark.slow
def test_particles_wrap_through_periodic_faces(quiet):
    raw = {"dim": 2, "dp": 0.05, "domain": {"min": [0, 0], "max": [1, 1], "periodic": ["x"]},
           "physics": {"gravity": [0.0, 0.0], "speed_of_sound": 10.0}, "time": {"end": 0.1},
           "solver": {"dt": 1e-3, "precision": "f64"},
           "geometry": [{"fluid": {"box": {"min": [0, 0.3], "max": [1, 0.7]}, "velocity": [1.0, 0.0]}}]}
    sim = ts.Simulation(case_from_dict(raw, overrides=quiet), outputs=False)
    start = sim.particles()
    sim.run(until=0.5)  # uniform flow: every particle moves 0.5 m in x, half of them through x = 1
    end = sim.particles()
    assert sim.excluded == 0
    shift = (end["pos"][:, 0] - start["pos"][:, 0]) % 1.0
    np.testing.assert_allclose(shift, 0.5, atol=1e-9)
    assert end["pos"][:, 0].min() >= 0.0 and end["pos"][:, 0].max() < 1.0
    np.testing.assert_allclose(end["vel"][:, 0], 1.0, atol=1e-9)
