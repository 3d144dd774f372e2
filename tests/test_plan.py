"""The arithmetic of multi-process runs (parallel/faces.py and plan.py, pure numpy): the faces
along an axis, the grid of boxes a case is cut into, each rank's box, neighbours, own particles and
ghosts; what a multi-process run refuses, each rank's build, and the launcher's behaviour without
MPI: none of it needs mpi4py."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import case_path
from taichisph.parallel import faces as axis_faces
from taichisph.parallel.plan import BoxPlan

CASE = case_path("dambreak2d.yaml")


def test_ranks_without_mpiexec_is_a_clear_error(tmp_path, monkeypatch):
    from taichisph import cli

    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setattr(sys, "executable", str(tmp_path / "python"))
    assert cli.launch_ranks(["run", CASE, "--ranks", "2"], 2) == 2


# ---------------------------------------------------------------------------- the faces along an axis
def test_count_balanced_faces_split_the_particles_evenly():
    coords = np.linspace(0.0, 4.0, 4001)
    faces = axis_faces.balanced_faces(coords, 1.0, 4, 0.0, 4.0, 0.1, 0.3)
    np.testing.assert_allclose(faces, [1.0, 2.0, 3.0], atol=0.1 + 1e-9)
    shares = np.bincount(axis_faces.owners(coords, faces), minlength=4) / len(coords)
    assert np.all(np.abs(shares - 0.25) < 0.03)


def test_time_balanced_faces_give_a_slower_rank_fewer_particles():
    """Time balancing: a particle weighs its rank's measured time per particle."""
    coords = np.linspace(0.0, 2.0, 2001)
    faces = np.array([1.0])
    owner = axis_faces.owners(coords, faces)
    seconds_per_particle = np.where(owner == 0, 2.0, 1.0)  # rank 0 is twice as slow
    new = axis_faces.balanced_faces(coords, seconds_per_particle, 2, 0.0, 2.0, 0.01, 0.1)
    # equal time on the measured weights: 2 x0 = 2 (1 - x0) + 1 -> x0 = 0.75 (one lattice step)
    assert new[0] == pytest.approx(0.75, abs=0.011)


def test_faces_keep_slabs_at_least_a_halo_wide():
    coords = np.full(1000, 0.05)  # every particle in the first bin
    faces = axis_faces.balanced_faces(coords, 1.0, 3, 0.0, 1.0, 0.05, 0.2)
    widths = np.diff(np.concatenate([[0.0], faces, [1.0]]))
    assert np.all(widths >= 0.2 - 1e-12), faces
    with pytest.raises(ValueError, match="do not fit"):
        axis_faces.balanced_faces(coords, 1.0, 6, 0.0, 1.0, 0.05, 0.2)


def test_relaxed_faces_move_part_of_the_way_on_the_lattice():
    edges = np.arange(0.0, 2.0001, 0.1)
    moved = axis_faces.relax_faces(np.array([0.5]), np.array([1.5]), 0.5, edges, 0.2)
    np.testing.assert_allclose(moved, [1.0])


def hand_plan(grid, faces, width, periodic=(), lo=(0.0, 0.0), hi=(4.0, 3.0)):
    return BoxPlan(tuple(grid), np.asarray(lo), np.asarray(hi), 0.02, tuple(np.asarray(f) for f in faces),
                   width, 0, tuple(periodic))


@pytest.mark.parametrize("periodic", [(), (0,)])
def test_own_and_ghosts_of_a_grid_are_the_points_in_and_around_each_box(periodic):
    """A 3 x 2 grid over 4 m x 3 m, against a count point by point: a point on a face is the
    upper box's; a ghost lies in the box grown by the halo width along both axes, across a
    periodic wrap too (x periodic: the first and last columns of boxes are neighbours)."""
    points = np.round(np.random.default_rng(3).uniform([0, 0], [4, 3], (4000, 2)), 2)
    points[:, 0] %= 4.0  # a run wraps positions into [0, 4) along a periodic axis
    plan, width = hand_plan((3, 2), ([1.0, 2.5], [1.2]), 0.3, periodic), 0.3
    own, ghosts = plan.own_and_ghosts(points)
    ends = [[-np.inf, 1.0, 2.5, np.inf], [-np.inf, 1.2, np.inf]]
    if periodic:
        ends[0] = [0.0, 1.0, 2.5, 4.0]
    for r in range(6):
        i, j = np.unravel_index(r, (3, 2))
        x, y = points[:, 0], points[:, 1]
        mine = (x >= ends[0][i]) & (x < ends[0][i + 1]) & (y >= ends[1][j]) & (y < ends[1][j + 1])
        gap_x = np.maximum(np.maximum(ends[0][i] - x, x - ends[0][i + 1]), 0)
        if periodic:
            gap_x = np.minimum.reduce([gap_x] + [np.maximum(np.maximum(ends[0][i] - (x + s), (x + s) - ends[0][i + 1]), 0)
                                                 for s in (4.0, -4.0)])
        near_y = (y >= ends[1][j] - width) & (y < ends[1][j + 1] + width)
        near = ~mine & (gap_x < width) & near_y
        assert (own[r], ghosts[r]) == (mine.sum(), near.sum()), r
        # every ghost comes from a neighbour
        assert set(plan.owners(points[near])) <= set(plan.neighbours(r))
    assert own.sum() == len(points)


def test_a_box_has_its_neighbours_across_faces_edges_and_corners():
    plan = hand_plan((3, 3), ([1.0, 2.0], [1.0, 2.0]), 0.3)
    assert plan.neighbours(4) == [0, 1, 2, 3, 5, 6, 7, 8]  # the middle one
    assert plan.neighbours(0) == [1, 3, 4]
    wrapped = hand_plan((2, 3), ([2.0], [1.0, 2.0]), 0.3, periodic=(0,))
    assert wrapped.neighbours(0) == [1, 3, 4]  # across the wrap, the same ranks once
    slabs_along_y = hand_plan((1, 3), ([], [1.0, 2.0]), 0.3)
    assert slabs_along_y.neighbours(1) == [0, 2] and slabs_along_y.cut_axes == (1,)
    assert "slabs along y" in slabs_along_y.describe() and "3 x 3 grid" in plan.describe()


# ---------------------------------------------------------------------------- the grid a case is cut into
def _plan(overrides, ranks=2, name="dambreak2d.yaml"):
    """The plan a run of the case on `ranks` ranks starts with (driver/particles.py box_plan)."""
    import taichisph as ts
    from taichisph.driver.particles import box_plan
    from taichisph.sph.params import params_from_case

    case = ts.load_case(case_path(name), {"dp": 0.04, **overrides})
    return box_plan(case, params_from_case(case), ranks)[2]


@pytest.mark.parametrize("overrides, ranks, key", [
    ({"solver.neighbour_list": "verlet"}, 2, "solver.neighbour_list"),
    ({"solver.pairs": "symmetric"}, 2, "solver.pairs"),
    ({"parallel.grid": [3, 1]}, 2, "parallel.grid"),        # 3 boxes for 2 ranks
    ({"parallel.axis": "x"}, 40, "parallel.axis"),          # 4 m of tank, halo 0.12 m: 33 slabs at most
    ({}, 2000, "parallel.grid"),                            # no grid of boxes a halo wide fits
])
def test_a_multi_process_run_refuses_what_it_cannot_cut(overrides, ranks, key):
    from taichisph.config.case import CaseError

    with pytest.raises(CaseError, match=f"'{key}'"):
        _plan(overrides, ranks)


def test_the_grid_is_the_least_cut_unless_the_case_gives_it():
    """The 4 m x 3 m tank: 2 ranks cut it across its length, 4 into 2 x 2 (two cuts of 3 m and
    4 m against three of 3 m), 40 into 8 x 5 boxes a halo wide at least (slabs along x would be
    thinner than it); parallel.axis cuts slabs, parallel.grid any grid; the faces split the
    fluid (the 1 m x 2 m column) evenly along each cut axis."""
    import taichisph as ts
    from taichisph.config.case import CaseError

    assert _plan({}, 2).grid == (2, 1) and _plan({"parallel.axis": "y"}, 2).grid == (1, 2)
    four = _plan({}, 4)
    assert four.grid == (2, 2) and [len(f) for f in four.faces] == [1, 1]
    assert four.faces[0][0] == pytest.approx(0.5, abs=0.03) and four.faces[1][0] == pytest.approx(1.0, abs=0.03)
    many = _plan({}, 40)
    assert many.grid == (8, 5)
    assert all(np.all(np.diff(np.concatenate([[many.lo[a]], many.faces[a], [many.hi[a]]])) >= many.halo_width - 1e-9)
               for a in range(2))
    assert _plan({"parallel.grid": [1, 4]}, 4).grid == (1, 4)
    with pytest.raises(CaseError, match="'parallel.axis'.*parallel.grid"):
        ts.load_case(CASE, {"parallel.axis": "x", "parallel.grid": [2, 1]})
    with pytest.raises(CaseError, match="'parallel.grid'.*2 integers"):
        ts.load_case(CASE, {"parallel.grid": [2, 0]})


def test_check_prints_the_grid_each_rank_starts_with(tmp_path):
    """`taichisph check --ranks 3`: the faces a 3-rank run starts with (the same plan,
    driver/particles.py box_plan) and each rank's particles, which add up to the case's, the fluid
    split evenly to a column of the lattice (50 particles at dp 0.04); too many ranks for the
    domain is the run's own error, naming parallel.axis; a 5 x 4 grid shares the 1 m x 2 m column
    among 20 ranks, where 20 slabs of the 4 m tank leave ranks the water cannot reach (counted and
    said)."""
    from conftest import taichisph_cli

    run = taichisph_cli("check", CASE, "--ranks", "3", "--set", "dp=0.04")
    assert run.returncode == 0, run.stderr
    header = next(line for line in run.stdout.splitlines() if ": valid;" in line)
    total, fluid = (int(header.split()[2]), int(header.split("(")[1].split()[0]))
    lines = [line for line in run.stdout.splitlines() if line.strip().startswith("rank ")]
    assert len(lines) == 3 and "slabs along x" in run.stdout
    counts = [(int(line.split(":")[1].split()[0].replace(",", "")), int(line.split("(")[2].split()[0].replace(",", "")))
              for line in lines]
    assert sum(c[0] for c in counts) == total and sum(c[1] for c in counts) == fluid
    assert max(c[1] for c in counts) - min(c[1] for c in counts) <= 50  # by fluid count, to a column of the lattice
    assert "start with no fluid" not in run.stdout
    crowded = taichisph_cli("check", CASE, "--ranks", "40", "--set", "dp=0.04", "--set", "parallel.axis=x")
    assert crowded.returncode != 0 and "parallel.axis" in crowded.stderr + crowded.stdout  # 33 slabs at most
    boxes = taichisph_cli("check", CASE, "--ranks", "20", "--set", "dp=0.04")  # the column under 5 x 4 boxes
    assert boxes.returncode == 0, boxes.stderr
    assert "5 x 4 grid of boxes" in boxes.stdout and "start with no fluid" not in boxes.stdout
    spread = taichisph_cli("check", CASE, "--ranks", "20", "--set", "dp=0.04", "--set", "parallel.axis=x")
    assert spread.returncode == 0, spread.stderr  # the 1 m column over 20 slabs of the 4 m tank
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
    """Six ranks' shares on a 3 x 2 (x 1) grid (a census, then each rank's box; parallel/build.py)
    together hold every particle of one process's build once, with its id, density, velocity, body
    and mirror offset, and make each point of the fluid's lattice once between them (a rank makes
    its box's only);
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
    census = Census(case, [0, 1])
    summary = census.summary
    np.testing.assert_array_equal(census.coords, whole.pos[:, :2])
    np.testing.assert_array_equal(census.fluid, whole.kind == 0)
    assert (summary.n, summary.n_fluid) == (expected.n, expected.n_fluid)
    np.testing.assert_array_equal(summary.lo, expected.lo)
    np.testing.assert_array_equal(summary.hi, expected.hi)
    for k in expected.centroids:
        np.testing.assert_array_equal(summary.centroids[k], expected.centroids[k])
    assert summary.floating.keys() == expected.floating.keys()
    for k in expected.floating:
        np.testing.assert_array_equal(summary.floating[k], expected.floating[k])
    water = census.coords[census.fluid]
    grid = (3, 2) + (1,) * (case.dim - 2)
    plan = hand_plan(grid, (np.quantile(water[:, 0], [1 / 3, 2 / 3]), [np.median(water[:, 1])]) + ([],) * (case.dim - 2),
                     0.1, lo=whole.pos.min(axis=0), hi=whole.pos.max(axis=0))
    seen = np.zeros(whole.n, int)
    for rank in range(6):
        made.append(0)
        mine, ids = copy.copy(census).share(plan, rank)
        assert np.all(np.diff(mine.kind) >= 0)  # fluid first
        seen[ids] += 1
        for key in ("pos", "vel", "rho", "mass", "kind", "body") + (("wall",) if whole.wall is not None else ()):
            np.testing.assert_array_equal(getattr(mine, key), getattr(whole, key)[ids], err_msg=key)
    assert np.all(seen == 1)
    assert made[1] == made[0] and sum(made[2:]) == made[0] and max(made[2:]) < 0.4 * made[0], made


def test_a_ranks_build_never_holds_every_particle(monkeypatch):
    """One rank of four on the 3D dam break (dp 0.01, 172,820 particles, the fluid block made
    20,000 points at a time): at its peak the census and the rank's share allocate less than half
    of what one process's build of all particles does: the census's coordinate along the cut axis and flag per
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
        census = Census(case, [0])
        faces = np.quantile(census.coords[census.fluid, 0], [0.25, 0.5, 0.75])
        return census.share(hand_plan((4, 1, 1), (faces, [], []), 0.1, lo=(0, 0, 0), hi=(1.6, 0.61, 0.75)), 1)

    (mine, _), peak, _ = traced(one_rank)
    assert mine.n < 0.2 * whole.n
    assert peak < 0.5 * whole_peak, peak / whole_peak
