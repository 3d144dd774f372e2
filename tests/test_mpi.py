"""Multi-process runs (parallel/): 2 MPI ranks against 1 on a 2D dam break, and the slab arithmetic.

Ghosts give every rank the same neighbours in the same order as a single process, so in f64 (and
f32) the particle data of 2 ranks are bit-identical to 1 rank's, through migrations and
rebalances; gauges from probes are too (each point is summed on one rank), the force on a body
is a sum of per-rank partial sums, equal to the summation order's rounding.
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

from conftest import case_path
from taichisph.parallel import slabs

mpi4py = pytest.importorskip("mpi4py", reason="multi-process runs need pip install 'taichisph[mpi]'")

CASE = case_path("dambreak2d.yaml")
# dp = 0.04 m: 2,043 particles; the front runs from 1 m to the domain's end at x = 1.5 m (the tank
# goes on) by about t = 0.24 s, where fluid particles start to leave the domain and are excluded
SETTINGS = ["--set", "dp=0.04", "--set", "domain.max=[1.5,3.0]", "--set", "solver.max_excluded=0.5",
            "--set", "gauges.1.at=[1.0,0.05]", "--set", "gauges.2.at=[0.5]",  # P1, H1 where the water is
            "--set", "solver.precision=f64", "--set", "time.output_every=0.04",
            "--set", "output.frames=false", "--set", "output.vtk=false",
            "--set", "output.progress_every=0", "--arch", "cpu", "--threads", "1"]


def taichisph(*args, timeout=300):
    env = dict(os.environ, TI_SKIP_VERSION_CHECK="ON")
    return subprocess.run([sys.executable, "-m", "taichisph", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def frames(out_dir):
    with h5py.File(os.path.join(out_dir, "dambreak2d.h5")) as f:
        return [{key: f["frames"][name][key][()] for key in ("pos", "vel", "rho", "mass", "id")}
                | {"time": f["frames"][name].attrs["time"]} for name in sorted(f["frames"])]


def gauges(out_dir):
    return np.genfromtxt(os.path.join(out_dir, "gauges.csv"), delimiter=",", names=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One rank to t = 0.36 s; two ranks (count balancing every 50 steps) to 0.28 s; then one
    rank resumed from the two ranks' last checkpoint to 0.36 s; and two ranks with time
    balancing to 0.12 s."""
    base = tmp_path_factory.mktemp("mpi")
    one, two = str(base / "one"), str(base / "two")
    single = taichisph("run", CASE, *SETTINGS, "--end", "0.36", "--set", f"output.dir={one}")
    assert single.returncode == 0, single.stderr
    double = taichisph("run", CASE, *SETTINGS, "--end", "0.28", "--ranks", "2", "--set", f"output.dir={two}",
                       "--set", "parallel.balance=count", "--set", "parallel.balance_every=50")
    assert double.returncode == 0, double.stderr
    two_frames, two_gauges = frames(two), gauges(two)
    timed = str(base / "timed")  # the default, time balancing
    by_time = taichisph("run", CASE, *SETTINGS, "--end", "0.12", "--ranks", "2", "--set", f"output.dir={timed}",
                        "--set", "parallel.balance_every=50")
    assert by_time.returncode == 0, by_time.stderr
    resumed = taichisph("run", CASE, *SETTINGS, "--end", "0.36", "--resume", "--set", f"output.dir={two}")
    assert resumed.returncode == 0, resumed.stderr
    return {"one": frames(one), "two": two_frames, "one_gauges": gauges(one), "two_gauges": two_gauges,
            "resumed": frames(two), "balance": np.genfromtxt(os.path.join(two, "balance.csv"),
                                                             delimiter=",", names=True),
            "log": double.stdout + double.stderr, "timed": frames(timed),
            "timed_balance": np.genfromtxt(os.path.join(timed, "balance.csv"), delimiter=",", names=True)}


def test_two_ranks_hold_every_particle_once_and_lose_only_the_excluded(runs):
    """Every id at most once at every output; the particles missing are those that left the
    domain (excluded, as on one rank), and the mass present is the initial mass less theirs."""
    first = runs["two"][0]
    assert len(runs["two"]) == 8  # t = 0, 0.04, ..., 0.28
    mass_of = dict(zip(first["id"], first["mass"]))
    for frame, single in zip(runs["two"], runs["one"]):
        assert len(np.unique(frame["id"])) == len(frame["id"])
        np.testing.assert_array_equal(frame["id"], single["id"])
        lost = np.setdiff1d(first["id"], frame["id"])
        assert frame["mass"].sum() == pytest.approx(first["mass"].sum() - sum(mass_of[i] for i in lost), rel=1e-12)
    assert len(first["id"]) - len(runs["two"][-1]["id"]) > 0  # some did leave: exclusion was exercised
    assert "particles excluded" in runs["log"] and ", 0 particles excluded" not in runs["log"]


def test_two_ranks_give_the_bits_of_one(runs):
    for a, b in zip(runs["one"], runs["two"]):
        assert a["time"] == b["time"]
        for key in ("pos", "vel", "rho"):
            np.testing.assert_array_equal(a[key], b[key], err_msg=f"{key} at t = {a['time']}")


def test_two_ranks_give_the_gauges_of_one(runs):
    one, two = runs["one_gauges"], runs["two_gauges"]
    one = one[: len(two)]
    np.testing.assert_array_equal(one["time"], two["time"])
    for name in ("front", "P1", "H1"):  # from probes: summed on one rank each
        assert np.ptp(one[name]) > 0, name  # the gauge sees the water move
        np.testing.assert_array_equal(one[name], two[name])
    for name in ("F_obstacle_x", "F_obstacle_y"):  # partial sums over ranks: rounding only
        scale = max(np.abs(one[name]).max(), 1.0)
        np.testing.assert_allclose(two[name], one[name], rtol=0, atol=1e-12 * scale)


def test_the_faces_follow_the_water_and_the_run_stays_exact(runs):
    """The domain (1.5 m x 3 m) is cut along its longest axis, y. Count balancing: as the column
    collapses, the fluid's median height falls and the face with it; each rank keeps about half
    the fluid (faces move half way to balance each time: within 10 % of the fluid)."""
    assert "ranks: slabs along y" in runs["log"]
    balance = runs["balance"]
    faces = balance["face_1"]
    assert faces[0] == pytest.approx(1.0, abs=0.03)  # half of the 2 m column
    assert faces[-1] <= faces[0] - 0.15, faces       # 0.98 -> 0.74 m by t = 0.28 s
    fluid = np.column_stack([balance["fluid_0"], balance["fluid_1"]])
    share = fluid[:, 0] / fluid.sum(axis=1)
    assert np.all(np.abs(share - 0.5) < 0.1), share


def test_time_balancing_moves_the_faces_and_keeps_the_bits(runs):
    """parallel.balance: time (the default): faces follow the measured PI times (they moved), and
    the particles stay those of one rank."""
    faces = runs["timed_balance"]["face_1"]
    assert len(np.unique(faces)) > 1, faces
    assert len(runs["timed"]) == 4  # t = 0, 0.04, 0.08, 0.12
    for a, b in zip(runs["one"], runs["timed"]):
        assert a["time"] == b["time"]
        for key in ("pos", "vel", "rho", "id"):
            np.testing.assert_array_equal(a[key], b[key], err_msg=f"{key} at t = {a['time']}")


def test_a_run_resumes_on_one_rank_from_two_ranks_checkpoint(runs):
    """The checkpoint of 2 ranks is the checkpoint of 1: resumed on 1 rank, the same bits."""
    for a, b in zip(runs["one"], runs["resumed"]):
        assert a["time"] == b["time"]
        for key in ("pos", "vel", "rho", "id"):
            np.testing.assert_array_equal(a[key], b[key], err_msg=f"{key} at t = {a['time']}")
    assert len(runs["resumed"]) == len(runs["one"])


def test_one_failing_rank_ends_the_run_with_its_message(tmp_path):
    """Rank 0 (the one that writes) cannot write its first frame; rank 1 is already waiting in
    the first gauge reduction: the run must end with rank 0's message, not hang."""
    out = tmp_path / "out"
    (out / "dambreak2d_h5" / "frame_000000.h5").mkdir(parents=True)  # a folder in the file's way
    result = taichisph("run", CASE, *SETTINGS, "--end", "0.04", "--ranks", "2", "--set", f"output.dir={out}",
                       timeout=180)
    assert result.returncode != 0
    assert "rank 0 of 2: error: IsADirectoryError" in result.stderr, result.stderr[-2000:]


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
    """The seed paper's second approach: a particle weighs its rank's time per particle."""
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
    from taichisph.geometry import FLUID, build_particles, smoothing_length
    from taichisph.sph.params import grid_bounds

    case = ts.load_case(case_path(name), {"dp": 0.04, **overrides})
    particles = build_particles(case)
    h = smoothing_length(case)
    lo, ncell, sizes = grid_bounds(case, particles.pos, h)
    return slabs.plan_slabs(case, h, ranks, particles.pos, particles.kind == FLUID, lo, ncell, sizes)


@pytest.mark.parametrize("overrides, key", [
    ({"solver.neighbour_list": "verlet"}, "solver.neighbour_list"),
    ({"solver.pairs": "symmetric"}, "solver.pairs"),
    ({"parallel.axis": "y", "domain.periodic": ["y"]}, "parallel.axis"),
])
def test_a_slab_run_refuses_what_it_cannot_cut(overrides, key):
    from taichisph.case import CaseError

    with pytest.raises(CaseError, match=f"'{key}'"):
        _plan(overrides)


def test_too_many_ranks_for_the_domain_is_a_case_error():
    from taichisph.case import CaseError

    with pytest.raises(CaseError, match="parallel.axis.*slabs at least"):
        _plan({}, ranks=40)  # 4 m of tank, halo 0.12 m: 33 slabs at most
    plan = _plan({}, ranks=4)
    assert plan.axis == 0 and len(plan.faces) == 3 and np.all(np.diff(plan.faces) >= plan.halo_width)


def test_the_slab_axis_of_a_2d_case_is_checked():
    import taichisph as ts
    from taichisph.case import CaseError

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
