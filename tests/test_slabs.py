"""The slab arithmetic of multi-process runs (parallel/slabs.py, pure numpy), what a slab run
refuses, and the launcher's behaviour without MPI: none of it needs mpi4py."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import case_path
from taichisph.parallel import slabs

CASE = case_path("dambreak2d.yaml")


def test_ranks_without_mpiexec_is_a_clear_error(tmp_path, monkeypatch):
    from taichisph import cli

    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setattr(sys, "executable", str(tmp_path / "python"))
    assert cli.launch_ranks(["run", CASE, "--ranks", "2"], 2) == 2


# ---------------------------------------------------------------------------- slab arithmetic
def test_count_balanced_faces_split_the_particles_evenly():
    coords = np.linspace(0.0, 4.0, 4001)
    faces = slabs.balanced_faces(coords, 1.0, 4, 0.0, 4.0, 0.1, 0.3)
    np.testing.assert_allclose(faces, [1.0, 2.0, 3.0], atol=0.1 + 1e-9)
    shares = np.bincount(slabs.owners(coords, faces), minlength=4) / len(coords)
    assert np.all(np.abs(shares - 0.25) < 0.03)


def test_time_balanced_faces_give_a_slower_rank_fewer_particles():
    """Time balancing: a particle weighs its rank's measured time per particle."""
    coords = np.linspace(0.0, 2.0, 2001)
    faces = np.array([1.0])
    owner = slabs.owners(coords, faces)
    seconds_per_particle = np.where(owner == 0, 2.0, 1.0)  # rank 0 is twice as slow
    new = slabs.balanced_faces(coords, seconds_per_particle, 2, 0.0, 2.0, 0.01, 0.1)
    # equal time on the measured weights: 2 x0 = 2 (1 - x0) + 1 -> x0 = 0.75 (one lattice step)
    assert new[0] == pytest.approx(0.75, abs=0.011)


def test_faces_keep_slabs_at_least_a_halo_wide():
    coords = np.full(1000, 0.05)  # every particle in the first bin
    faces = slabs.balanced_faces(coords, 1.0, 3, 0.0, 1.0, 0.05, 0.2)
    widths = np.diff(np.concatenate([[0.0], faces, [1.0]]))
    assert np.all(widths >= 0.2 - 1e-12), faces
    with pytest.raises(ValueError, match="do not fit"):
        slabs.balanced_faces(coords, 1.0, 6, 0.0, 1.0, 0.05, 0.2)


def test_relaxed_faces_move_part_of_the_way_on_the_lattice():
    edges = np.arange(0.0, 2.0001, 0.1)
    moved = slabs.relax_faces(np.array([0.5]), np.array([1.5]), 0.5, edges, 0.2)
    np.testing.assert_allclose(moved, [1.0])


def test_the_slab_axis_is_the_longest_non_periodic_one():
    assert slabs.choose_axis([0, 0, 0], [1.6, 0.67, 0.6]) == 0
    assert slabs.choose_axis([0, 0], [4, 3], periodic=[0]) == 1
    assert slabs.choose_axis([0, 0], [1, 1], periodic=[0, 1]) is None


# ---------------------------------------------------------------------------- what a slab run refuses
def _plan(overrides, ranks=2, name="dambreak2d.yaml"):
    import taichisph as ts
    from taichisph.geometry.particles import FLUID, build_particles, smoothing_length
    from taichisph.sph.params import grid_bounds

    case = ts.load_case(case_path(name), {"dp": 0.04, **overrides})
    particles = build_particles(case)
    h = smoothing_length(case)
    lo, ncell, sizes = grid_bounds(case, particles.pos.min(axis=0), particles.pos.max(axis=0), h)
    axis = slabs.slab_axis(case)
    return slabs.plan_slabs(case, h, ranks, axis, particles.pos[:, axis], particles.kind == FLUID, lo, ncell, sizes)


@pytest.mark.parametrize("overrides, key", [
    ({"solver.neighbour_list": "verlet"}, "solver.neighbour_list"),
    ({"solver.pairs": "symmetric"}, "solver.pairs"),
    ({"parallel.axis": "y", "domain.periodic": ["y"]}, "parallel.axis"),
])
def test_a_slab_run_refuses_what_it_cannot_cut(overrides, key):
    from taichisph.config.case import CaseError

    with pytest.raises(CaseError, match=f"'{key}'"):
        _plan(overrides)


def test_too_many_ranks_for_the_domain_is_a_case_error():
    from taichisph.config.case import CaseError

    with pytest.raises(CaseError, match="parallel.axis.*slabs at least"):
        _plan({}, ranks=40)  # 4 m of tank, halo 0.12 m: 33 slabs at most
    plan = _plan({}, ranks=4)
    assert plan.axis == 0 and len(plan.faces) == 3 and np.all(np.diff(plan.faces) >= plan.halo_width)


def test_own_and_ghosts_are_the_points_between_and_beyond_the_faces():
    """Against a count point by point: a point on a face is the upper slab's, a ghost lies within
    the halo width beyond a face."""
    coords = np.round(np.random.default_rng(3).uniform(0, 4, 2000), 2)
    faces, width = np.array([1.0, 2.5]), 0.3
    own, ghosts = slabs.own_and_ghosts(coords, faces, width)
    bounds = [-np.inf, 1.0, 2.5, np.inf]
    for r in range(3):
        mine = (coords >= bounds[r]) & (coords < bounds[r + 1])
        near = ~mine & (coords >= bounds[r] - width) & (coords < bounds[r + 1] + width)
        assert (own[r], ghosts[r]) == (mine.sum(), near.sum())
    assert slabs.largest_share(coords, faces, width) == (own + ghosts).max()


def test_check_prints_the_slabs_each_rank_starts_with(tmp_path):
    """`taichisph check --ranks 3`: the faces a 3-rank run starts with (the same plan,
    driver/particles.py slab_plan) and each rank's particles, which add up to the case's, the fluid
    split evenly to a column of the lattice (50 particles at dp 0.04); too many ranks for the
    domain is the run's own error, naming parallel.axis; ranks the water cannot reach (a 1 m
    column over 20 slabs of the 4 m tank) are counted and said."""
    from conftest import taichisph_cli

    run = taichisph_cli("check", CASE, "--ranks", "3", "--set", "dp=0.04")
    assert run.returncode == 0, run.stderr
    header = next(line for line in run.stdout.splitlines() if ": valid;" in line)
    total, fluid = (int(header.split()[2]), int(header.split("(")[1].split()[0]))
    lines = [line for line in run.stdout.splitlines() if line.strip().startswith("rank ")]
    assert len(lines) == 3 and "slabs along x" in run.stdout
    counts = [(int(line.split()[2].replace(",", "")), int(line.split("(")[1].split()[0].replace(",", ""))) for line in lines]
    assert sum(c[0] for c in counts) == total and sum(c[1] for c in counts) == fluid
    assert max(c[1] for c in counts) - min(c[1] for c in counts) <= 50  # by fluid count, to a column of the lattice
    assert "start with no fluid" not in run.stdout
    crowded = taichisph_cli("check", CASE, "--ranks", "40", "--set", "dp=0.04")  # 33 slabs of the halo's width at most
    assert crowded.returncode != 0 and "parallel.axis" in crowded.stderr + crowded.stdout
    spread = taichisph_cli("check", CASE, "--ranks", "20", "--set", "dp=0.04")  # the 1 m column over 20 slabs
    assert spread.returncode == 0, spread.stderr
    dry = sum(1 for line in spread.stdout.splitlines() if line.strip().startswith("rank ") and "(0 fluid)" in line)
    assert dry > 0 and f"{dry} of 20 ranks start with no fluid" in spread.stdout


def test_the_slab_axis_of_a_2d_case_is_checked():
    import taichisph as ts
    from taichisph.config.case import CaseError

    with pytest.raises(CaseError, match="parallel.axis"):
        ts.load_case(CASE, {"parallel.axis": "z"})


def test_a_single_process_never_starts_mpi():
    """Without a launcher's variables a run is one process and mpi4py (MPI_Init) stays unloaded."""
    from taichisph.parallel import comm

    env = {k: v for k, v in os.environ.items() if k not in comm.LAUNCHER_VARIABLES}
    code = ("import sys; from taichisph.parallel import comm; "
            "assert comm.world() is None; assert 'mpi4py' not in sys.modules")
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr


def test_each_rank_on_a_machine_takes_its_own_gpu(monkeypatch):
    """backend.gpu_for_rank: the ranks on one machine take its GPUs in turn; with one GPU (or
    none), or CUDA_VISIBLE_DEVICES already set by the user or the launcher, the choice is left
    alone; here (no GPU) choose_gpu sets nothing."""
    import os

    from taichisph.driver import backend

    assert [backend.gpu_for_rank(k, 4, {}) for k in range(6)] == ["0", "1", "2", "3", "0", "1"]
    assert backend.gpu_for_rank(1, 1, {}) is None and backend.gpu_for_rank(0, 0, {}) is None
    assert backend.gpu_for_rank(1, 2, {"CUDA_VISIBLE_DEVICES": "0"}) is None
    monkeypatch.delenv("CUDA_VISIBLE_DEVICES", raising=False)
    if backend.cuda_device_count() <= 1:
        backend.choose_gpu(1)
        assert "CUDA_VISIBLE_DEVICES" not in os.environ


# ---------------------------------------------------------------------------- each rank's build
@pytest.mark.parametrize("name, overrides", [
    ("wave_flume2d.yaml", {"dp": 0.04, "physics.boundary": "mdbc"}),          # a paddle, a damping zone
    ("validation/floating_still2d.yaml", {"physics.boundary": "mdbc"}),        # a floating box
    ("dambreak3d.yaml", {"dp": 0.01})])                                         # a fluid block in pieces
def test_the_ranks_shares_of_the_build_are_the_particles_of_one_process(name, overrides, monkeypatch):
    """Three ranks' shares (a census, then each rank's slab; parallel/build.py) together hold every
    particle of one process's build once, with its id, density, velocity, body and mirror offset,
    and make each point of the fluid's lattice once between them (a rank makes its slab's only);
    the census has the build's counts, extent, centroids and the floating bodies' particles."""
    import copy

    import taichisph as ts
    from taichisph.geometry import particles as geometry
    from taichisph.geometry.particles import build_particles
    from taichisph.parallel.build import BuildSummary, Census

    made = [0]  # fluid lattice points made: by one process's build, the census, each rank
    fill_pieces = geometry.fill_pieces

    def counted(*args):
        for pts in fill_pieces(*args):
            made[-1] += len(pts)
            yield pts

    monkeypatch.setattr(geometry, "fill_pieces", counted)
    case = ts.load_case(case_path(name), overrides)
    whole = build_particles(case)
    expected = BuildSummary.of(case, whole)
    made.append(0)
    census = Census(case, slabs.slab_axis(case))
    summary = census.summary
    np.testing.assert_array_equal(census.coords, whole.pos[:, census.axis])
    np.testing.assert_array_equal(census.fluid, whole.kind == 0)
    assert (summary.n, summary.n_fluid) == (expected.n, expected.n_fluid)
    np.testing.assert_array_equal(summary.lo, expected.lo)
    np.testing.assert_array_equal(summary.hi, expected.hi)
    for k in expected.centroids:
        np.testing.assert_array_equal(summary.centroids[k], expected.centroids[k])
    assert summary.floating.keys() == expected.floating.keys()
    for k in expected.floating:
        np.testing.assert_array_equal(summary.floating[k], expected.floating[k])
    faces = np.quantile(census.coords[census.fluid], [1 / 3, 2 / 3])
    seen = np.zeros(whole.n, int)
    for rank in range(3):
        made.append(0)
        mine, ids = copy.copy(census).share(lambda x: slabs.owners(x, faces) == rank)
        assert np.all(np.diff(mine.kind) >= 0)  # fluid first
        seen[ids] += 1
        for key in ("pos", "vel", "rho", "mass", "kind", "body") + (("wall",) if whole.wall is not None else ()):
            np.testing.assert_array_equal(getattr(mine, key), getattr(whole, key)[ids], err_msg=key)
    assert np.all(seen == 1)
    assert made[1] == made[0] and sum(made[2:]) == made[0] and max(made[2:]) < 0.6 * made[0], made


def test_a_ranks_build_never_holds_every_particle(monkeypatch):
    """One rank of four on the 3D dam break (dp 0.01, 172,820 particles, the fluid block made
    20,000 points at a time): at its peak the census and the rank's share allocate less than half
    of what one process's build of all particles does: the census's coordinate and flag per
    particle (9 bytes), the walls whole, a piece of the block, the share."""
    import taichisph as ts
    from taichisph.geometry import shapes
    from taichisph.geometry.particles import build_particles
    from taichisph.parallel.build import Census
    from test_build_memory import traced

    monkeypatch.setattr(shapes, "PIECE_POINTS", 20_000)
    case = ts.load_case(case_path("dambreak3d.yaml"), {"dp": 0.01})
    whole, whole_peak, _ = traced(lambda: build_particles(case))

    def one_rank():
        census = Census(case, 0)
        faces = np.quantile(census.coords[census.fluid], [0.25, 0.5, 0.75])
        return census.share(lambda x: slabs.owners(x, faces) == 1)

    (mine, _), peak, _ = traced(one_rank)
    assert mine.n < 0.2 * whole.n
    assert peak < 0.5 * whole_peak, peak / whole_peak
