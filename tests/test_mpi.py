"""Multi-process runs (parallel/): 2, 3 and 4 MPI ranks against 1 on a 2D dam break, slabs and grids
of boxes, 8 as 2 x 2 x 2 on the 3D one (the arithmetic of the grid, which needs no MPI, is in
test_plan.py).

Ghosts give every rank the same neighbours in the same order as a single process, so in f64 (and
f32) the particle data of 2 ranks are bit-identical to 1 rank's, through migrations and
rebalances; gauges from probes are too (each point is summed on one rank), the force on a body
is a sum of per-rank partial sums, equal to the summation order's rounding.
"""
import os
import shutil
import signal
import subprocess
import sys
import time as wallclock

import h5py
import numpy as np
import pytest

from conftest import case_path, taichisph_cli
from taichisph.output import checkpoint

mpi4py = pytest.importorskip("mpi4py", reason="multi-process runs need pip install 'taichisph[mpi]'")

CASE = case_path("dambreak2d.yaml")
# dp = 0.04 m; the front runs from 1 m over the obstacle (moved to x = 1.2-1.4 m, inside the
# shortened domain) to the domain's end at x = 1.5 m (the tank goes on) by about t = 0.24 s, where
# fluid particles start to leave the domain and are excluded
SETTINGS = ["--set", "dp=0.04", "--set", "domain.max=[1.5,3.0]", "--set", "solver.max_excluded=0.5",
            "--set", "geometry.2.boundary.box.min=[1.2,0]", "--set", "geometry.2.boundary.box.max=[1.4,0.2]",
            "--set", "gauges.1.at=[1.0,0.05]", "--set", "gauges.2.at=[0.5]",  # P1, H1 where the water is
            "--set", "solver.precision=f64", "--set", "time.output_every=0.04",
            "--set", "output.frames=false", "--set", "output.vtk=false",
            "--set", "output.progress_every=0", "--arch", "cpu", "--threads", "1"]


ONE_RANK = ["--threads", "2"]  # a rank's bits do not hang on its threads (tools/regression.py): one rank uses both cores


def threads(ranks):
    return ONE_RANK if ranks == 1 else ["--threads", "1"]


def taichisph(*args, timeout=300):
    return taichisph_cli(*args, timeout=timeout)


def frames(out_dir, name="dambreak2d"):
    """Every HDF5 frame, ordered by id (R ranks' frames join their parts in rank order)."""
    with h5py.File(os.path.join(out_dir, f"{name}.h5")) as f:
        return [by_id({key: f["frames"][name][key][()] for key in ("pos", "vel", "rho", "mass", "id")})
                | {"time": f["frames"][name].attrs["time"]} for name in sorted(f["frames"])]


def last_frame(path):
    """pos, vel, rho and id of an HDF5 file's last frame, ordered by id."""
    with h5py.File(path) as f:
        last = f["frames"][sorted(f["frames"])[-1]]
        return by_id({k: last[k][()] for k in ("pos", "vel", "rho", "id")})


def by_id(arrays):
    order = np.argsort(arrays["id"], kind="stable")
    return {key: value[order] for key, value in arrays.items()}


def kill_after(case, args, out, step):
    """Start `taichisph run` of a case with `args` (checkpoints after every batch of steps) and
    SIGKILL every process of it (the launcher, mpiexec, the ranks: one session) once a checkpoint
    past `step` is written: (the newest checkpoint's step then, what the run had printed)."""
    proc = subprocess.Popen([sys.executable, "-m", "taichisph", "run", case, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    start = wallclock.time()
    while newest_step(out) <= step:
        assert proc.poll() is None, proc.communicate()[0][-2000:]
        assert wallclock.time() - start < 300, "no checkpoint past the step appeared"
        wallclock.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    printed, _ = proc.communicate()
    return newest_step(out), printed


def newest_step(out_dir):
    """The step of the newest checkpoint in a run's folder (-1 without one)."""
    files = checkpoint.candidates(out_dir)
    return int(os.path.basename(files[0])[11:21]) if files else -1


def run_on(case, args, ranks, out, grid=None):
    """`taichisph run` of a case on `ranks` ranks (as `grid` boxes per axis, if given) into `out`:
    its printed output."""
    cut = ["--set", f"parallel.grid=[{','.join(str(n) for n in grid)}]"] if grid else []
    result = taichisph("run", case, *args, *cut, *threads(ranks), "--ranks", str(ranks), "--set", f"output.dir={out}")
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout + result.stderr


def assert_frames_of_one(one, frames):
    """Each of `frames` is one rank's frame at the same time, bit for bit."""
    by_time = {frame["time"]: frame for frame in one}
    for frame in frames:
        for key in ("pos", "vel", "rho", "id"):
            np.testing.assert_array_equal(frame[key], by_time[frame["time"]][key], err_msg=f"{key} at t = {frame['time']}")


def gauges(out_dir):
    return np.genfromtxt(os.path.join(out_dir, "gauges.csv"), delimiter=",", names=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One rank to t = 0.36 s; two ranks (count balancing every 50 steps) to 0.28 s; then two
    ranks and one rank resumed from the two ranks' last checkpoint to 0.32 s and 0.36 s; and three
    ranks with time balancing to 0.08 s (slabs along y: the middle one has halos and migrants on
    both sides), and three cut along x instead (3 x 1) to 0.04 s; four to 0.08 s (a 2 x 2 grid:
    each box has its neighbours across two faces and a corner; their faces move from the 100th
    step on, some 0.013 s), killed (SIGKILL to every process of the run) once a checkpoint past
    step 150 is written, then resumed on four ranks."""
    base = tmp_path_factory.mktemp("mpi")
    one, two = str(base / "one"), str(base / "two")
    single = taichisph("run", CASE, *SETTINGS, *ONE_RANK, "--end", "0.36", "--set", f"output.dir={one}")
    assert single.returncode == 0, single.stderr
    double = taichisph("run", CASE, *SETTINGS, "--end", "0.28", "--ranks", "2", "--set", f"output.dir={two}",
                       "--set", "parallel.balance=count", "--set", "parallel.balance_every=50",
                       "--set", "output.vtk=true")
    assert double.returncode == 0, double.stderr
    two_frames, two_gauges, two_files, two_vtk = frames(two), gauges(two), files_of(two), vtk_series(two)
    timed = str(base / "timed")  # the default, time balancing
    by_time = taichisph("run", CASE, *SETTINGS, "--end", "0.08", "--ranks", "3", "--set", f"output.dir={timed}",
                        "--set", "parallel.balance_every=50")
    assert by_time.returncode == 0, by_time.stderr
    across = str(base / "across")
    by_x = taichisph("run", CASE, *SETTINGS, "--end", "0.04", "--ranks", "3", "--set", f"output.dir={across}",
                     "--set", "parallel.grid=[3,1]", "--set", "parallel.balance_every=50")
    assert by_x.returncode == 0, by_x.stderr
    four = str(base / "four")  # the 1.5 m x 3 m domain: 2 x 2 boxes cut as little as 4 slabs along y
    four_args = [*SETTINGS, "--end", "0.08", "--ranks", "4", "--set", f"output.dir={four}",
                 "--set", "parallel.balance_every=50", "--set", "output.checkpoint_every=1e-6"]
    killed_step, four_log = kill_after(CASE, four_args, four, 150)
    left = {}  # what each checkpoint the kill left says of the sharing (the resumed run replaces them)
    for path in checkpoint.candidates(four):
        with np.load(path) as saved:
            left[os.path.basename(path)] = {key: saved[key] for key in ("grid", "faces_x", "faces_y")}
    on_four = taichisph("run", CASE, *four_args, "--resume", "--set", "output.checkpoint_every=600")
    assert on_four.returncode == 0, on_four.stderr
    resumed_from = os.path.basename((on_four.stdout + on_four.stderr).split("resumed from ")[1].split(" at t = ")[0])
    four_saved = dict(left[resumed_from], step=int(resumed_from[11:21]))
    again = str(base / "again")  # the same checkpoint, resumed on two ranks
    shutil.copytree(two, again)
    saved = np.load(checkpoint.candidates(two)[0])["faces_y"]  # the newest main file
    on_two = taichisph("run", CASE, *SETTINGS, "--end", "0.32", "--ranks", "2", "--resume", "--set",
                       f"output.dir={again}", "--set", "parallel.balance=count", "--set", "parallel.balance_every=50",
                       "--set", "output.vtk=true")
    assert on_two.returncode == 0, on_two.stderr
    resumed = taichisph("run", CASE, *SETTINGS, *ONE_RANK, "--end", "0.36", "--resume", "--set", f"output.dir={two}",
                        "--set", "output.vtk=true")
    assert resumed.returncode == 0, resumed.stderr
    return {"one": frames(one), "two": two_frames, "one_gauges": gauges(one), "two_gauges": two_gauges,
            "resumed": frames(two), "resumed_vtk": vtk_series(two), "saved_faces": saved,
            "again": frames(again), "again_balance": np.genfromtxt(os.path.join(again, "balance.csv"), delimiter=",",
                                                                   names=True),
            "balance": np.genfromtxt(os.path.join(two, "balance.csv"), delimiter=",", names=True),
            "log": double.stdout + double.stderr, "timed": frames(timed), "two_files": two_files,
            "four": frames(four), "four_balance": np.genfromtxt(os.path.join(four, "balance.csv"), delimiter=",",
                                                                 names=True),
            "four_log": four_log + on_four.stdout + on_four.stderr, "four_saved": four_saved,
            "four_killed_step": killed_step, "across": frames(across), "across_log": by_x.stdout + by_x.stderr,
            "two_vtk": two_vtk,
            "excluded": int(double.stdout.split(" particles excluded")[0].split()[-1]),
            "timed_balance": np.genfromtxt(os.path.join(timed, "balance.csv"), delimiter=",", names=True)}


@pytest.mark.slow
def test_two_ranks_hold_every_particle_once_and_lose_only_the_excluded(runs):
    """Every id at most once at every output, and the same ids as on one rank; the particles that
    went missing are as many as the run reports excluded, and each was last seen within a frame's
    travel of the domain's end at x = 1.5 m (they left it; none vanished at a slab face, y ~ 1 m)."""
    first, last = runs["two"][0], runs["two"][-1]
    assert len(runs["two"]) == 8  # t = 0, 0.04, ..., 0.28
    for frame, single in zip(runs["two"], runs["one"]):
        assert len(np.unique(frame["id"])) == len(frame["id"])
        np.testing.assert_array_equal(frame["id"], single["id"])
    lost = np.setdiff1d(first["id"], last["id"])
    assert len(lost) == runs["excluded"] > 0  # exclusion was exercised
    for before, after in zip(runs["two"][:-1], runs["two"][1:]):
        gone = np.isin(before["id"], np.setdiff1d(before["id"], after["id"]))
        speed = np.linalg.norm(before["vel"][gone], axis=1)
        travel = 0.04 * (speed + 2.0)  # a frame's time at its speed, accelerating by less than 50 m/s^2
        assert np.all(before["pos"][gone, 0] >= 1.5 - travel), before["pos"][gone]


def files_of(out_dir):
    """The files of a run's output folder (relative paths)."""
    return {os.path.relpath(os.path.join(d, f), out_dir) for d, _, fs in os.walk(out_dir) for f in fs}


def vtk_series(out_dir):
    """(time, the pieces' files, their particles joined and ordered by id) for each .pvd entry."""
    import xml.etree.ElementTree as ET

    import meshio

    series = []
    for entry in ET.parse(os.path.join(out_dir, "dambreak2d.pvd")).getroot().iter("DataSet"):
        index = os.path.join(out_dir, entry.get("file"))
        pieces = ([os.path.join(os.path.dirname(index), p.get("Source"))
                   for p in ET.parse(index).getroot().iter("Piece")] if index.endswith(".pvtu") else [index])
        meshes = [meshio.read(p) for p in pieces]
        joined = by_id({"pos": np.concatenate([m.points[:, :2] for m in meshes]),
                        "id": np.concatenate([m.point_data["id"] for m in meshes])})
        series.append((float(entry.get("timestep")), [os.path.basename(p) for p in pieces], joined))
    return series


@pytest.mark.slow
def test_each_rank_writes_its_own_particles_and_rank_0_the_files_that_join_them(runs):
    """Two ranks: every HDF5 frame and checkpoint comes in one part per rank, joined by the main
    file (HDF5 virtual datasets; the checkpoint's part count); every VTK output is a .pvtu over
    one .vtu piece per rank, which ParaView reads as one dataset. Joined, the parts hold one
    rank's particles (ordered by id here; float32 positions in VTK)."""
    files = runs["two_files"]
    assert {"dambreak2d_h5/frame_000007.r0000.h5", "dambreak2d_h5/frame_000007.r0001.h5",
            "dambreak2d_h5/frame_000007.h5"} <= files
    assert not [f for f in files if f.startswith("dambreak2d_h5/frame_000008")]
    checkpoints = [f for f in files if f.startswith("checkpoints/")]
    mains = [f for f in checkpoints if ".part_" not in f]
    assert mains and len(checkpoints) == 3 * len(mains)  # each with one part per rank
    series = runs["two_vtk"]
    assert len(series) == len(runs["two"])
    for (time, pieces, joined), frame in zip(series, runs["two"]):
        assert time == pytest.approx(frame["time"], rel=1e-8) and len(pieces) == 2
        np.testing.assert_array_equal(joined["id"], frame["id"])
        np.testing.assert_array_equal(joined["pos"], frame["pos"].astype(np.float32))


@pytest.mark.slow
def test_two_ranks_give_the_bits_of_one(runs):
    for a, b in zip(runs["one"], runs["two"]):
        assert a["time"] == b["time"]
        for key in ("pos", "vel", "rho"):
            np.testing.assert_array_equal(a[key], b[key], err_msg=f"{key} at t = {a['time']}")


@pytest.mark.slow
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


@pytest.mark.slow
def test_the_faces_follow_the_water_and_the_run_stays_exact(runs):
    """The domain (1.5 m x 3 m) is cut along its longest axis, y. Count balancing: as the column
    collapses, the fluid's median height falls and the face with it; each rank keeps about half
    the fluid (faces move half way to balance each time: within 10 % of the fluid)."""
    assert "ranks: slabs along y" in runs["log"]
    balance = runs["balance"]
    faces = balance["face_y1"]
    assert faces[0] == pytest.approx(1.0, abs=0.03)  # half of the 2 m column
    assert faces[-1] <= faces[0] - 0.15, faces       # 0.98 -> 0.74 m by t = 0.28 s
    fluid = np.column_stack([balance["fluid_0"], balance["fluid_1"]])
    share = fluid[:, 0] / fluid.sum(axis=1)
    assert np.all(np.abs(share - 0.5) < 0.1), share


@pytest.mark.slow
def test_three_ranks_with_time_balancing_move_the_faces_and_keep_the_bits(runs):
    """parallel.balance: time (the default), on three ranks: faces follow the measured PI times
    (they moved), and the particles stay those of one rank."""
    balance = runs["timed_balance"]
    assert all(len(np.unique(balance[f"face_y{k}"])) > 1 for k in (1, 2)), balance
    assert balance["fluid_1"].min() > 0  # the middle slab holds water
    assert len(runs["timed"]) == 3  # t = 0, 0.04, 0.08
    assert_frames_of_one(runs["one"], runs["timed"])


@pytest.mark.slow
def test_three_ranks_across_the_other_axis_keep_the_bits_of_one(runs):
    """parallel.grid [3, 1]: three slabs along x (the column and the dry tank beyond it), where
    the three above are 1 x 3: the particles of one rank."""
    assert "ranks: slabs along x" in runs["across_log"]
    assert len(runs["across"]) == 2  # t = 0, 0.04
    assert_frames_of_one(runs["one"], runs["across"])


@pytest.mark.slow
def test_four_ranks_on_a_2_by_2_grid_keep_the_bits_of_one(runs):
    """Four ranks, chosen by themselves as a 2 x 2 grid (each box has halos and migrants across
    two faces and a corner), faces moved along both axes by time balancing: the particles of one
    rank; every rank holds water."""
    assert "ranks: a 2 x 2 grid of boxes" in runs["four_log"]
    balance = runs["four_balance"]
    assert min(balance[f"fluid_{r}"].min() for r in range(4)) > 0
    assert len(np.unique(balance["face_x1"])) > 1 and len(np.unique(balance["face_y1"])) > 1, balance
    assert [frame["time"] for frame in runs["four"]] == [frame["time"] for frame in runs["one"][:3]]  # to 0.08 s
    assert_frames_of_one(runs["one"], runs["four"])


@pytest.mark.slow
def test_a_2_by_2_grid_killed_resumes_where_it_stopped_with_the_bits_of_one(runs):
    """The 2 x 2 run killed with SIGKILL past step 150 (its faces moved three times by then): the
    checkpoint it resumes from keeps the grid and both axes' faces, those of balance.csv's last row
    before its step (the killed run's rows, which it wrote with its checkpoints); four ranks
    resumed from it take them up and end at 0.08 s with the particles of one rank
    (test_four_ranks_on_a_2_by_2_grid_keep_the_bits_of_one)."""
    saved, balance = runs["four_saved"], runs["four_balance"]
    assert saved["grid"].tolist() == [2, 2] and runs["four_killed_step"] > 150 and saved["step"] > 100
    before = balance[balance["step"] < saved["step"]][-1]  # a rebalance at a step follows its checkpoint
    assert saved["faces_x"] == pytest.approx([before["face_x1"]], rel=1e-5)  # the CSV's 6 digits
    assert saved["faces_y"] == pytest.approx([before["face_y1"]], rel=1e-5)


@pytest.mark.slow
def test_a_run_resumes_on_one_rank_from_two_ranks_checkpoint(runs):
    """The checkpoint of 2 ranks is the checkpoint of 1: resumed on 1 rank, the same bits."""
    assert_frames_of_one(runs["one"], runs["resumed"])
    assert len(runs["resumed"]) == len(runs["one"])
    # the VTK series goes on from the two ranks' .pvtu files to the one rank's .vtu files
    series = runs["resumed_vtk"]
    assert [len(pieces) for _, pieces, _ in series] == [2] * len(runs["two"]) + [1] * (len(series) - len(runs["two"]))
    for (time, _, joined), frame in zip(series, runs["resumed"]):
        assert time == pytest.approx(frame["time"], rel=1e-8)
        np.testing.assert_array_equal(joined["id"], frame["id"])


@pytest.mark.slow
def test_a_run_resumed_on_as_many_ranks_takes_up_the_faces_where_it_stopped(runs):
    """Two ranks' checkpoint keeps their faces, and two ranks resumed from it start from them, not
    from the build's (0.98 m: by t = 0.28 s the water has sunk and the face with it), so each
    rank's share is the one that fitted its slots; balance.csv goes on from the rows before; the
    run keeps the bits of one rank."""
    balance, again = runs["balance"], runs["again_balance"]
    assert runs["saved_faces"] == pytest.approx([balance["face_y1"][-1]], abs=1e-6)  # the CSV's 6 decimals
    assert balance["face_y1"][0] - runs["saved_faces"][0] > 0.2
    before, after = again[:len(balance)], again[len(balance):]
    np.testing.assert_array_equal(before, balance)
    assert len(after) and after["step"][0] > balance["step"][-1]
    assert after["face_y1"][0] == pytest.approx(runs["saved_faces"][0], abs=0.05)  # the next balance's step
    assert len(runs["again"]) == len(runs["two"]) + 1  # 0.32 s
    assert_frames_of_one(runs["one"], runs["again"])


@pytest.mark.slow
def test_a_slab_the_water_fills_sheds_particles_before_its_slots_run_out(runs, tmp_path):
    """Two ranks with slots for 1.2 times their largest share at the start and no balancing: the
    collapsing column fills the lower slab (whose rank ran out of slots and stopped the run
    before the faces moved for it); past 85 % of a rank's slots the faces move to even out the
    particles, and the run ends with the bits of one rank."""
    out = str(tmp_path / "crowded")
    run = taichisph("run", CASE, *SETTINGS, "--end", "0.36", "--ranks", "2", "--set", f"output.dir={out}",
                    "--set", "parallel.balance=none", "--set", "parallel.capacity=1.2")
    assert run.returncode == 0, run.stderr
    assert "rebalances by particle count when a rank had used 85% of its slots" in run.stdout + run.stderr
    faces = np.atleast_1d(np.genfromtxt(os.path.join(out, "balance.csv"), delimiter=",", names=True)["face_y1"])
    assert len(faces) >= 2 and np.all(np.diff(faces) < 0), faces  # down with the water
    crowded = frames(out)
    assert len(crowded) == len(runs["one"])
    assert_frames_of_one(runs["one"], crowded)


def test_a_short_run_on_two_ranks_gives_the_bits_of_one(tmp_path):
    """The fast tier's multi-process run: 0.02 s of the dam break at dp = 0.08 m on two ranks, the
    particles bit for bit those of the same run in this process."""
    import taichisph as ts
    from taichisph.config.case import parse_override

    coarse = ["--set", "dp=0.08", "--set", "time.output_every=0.02", "--set", "output.hdf5=true"]
    out = str(tmp_path / "two")
    run = taichisph("run", CASE, *SETTINGS, *coarse, "--end", "0.02", "--ranks", "2", "--set", f"output.dir={out}",
                    timeout=120)
    assert run.returncode == 0, run.stderr
    two = last_frame(os.path.join(out, "dambreak2d.h5"))
    args = SETTINGS + coarse
    overrides = dict(parse_override(value) for flag, value in zip(args, args[1:]) if flag == "--set")
    overrides.update({"solver.arch": "cpu", "solver.threads": 1, "output.dir": str(tmp_path / "one")})
    sim = ts.Simulation(ts.load_case(CASE, overrides), outputs=False)
    sim.run(until=0.02)
    one = by_id(sim.particles())
    assert len(one["id"]) > 500
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(two[key], one[key], err_msg=key)


def test_one_failing_rank_ends_the_run_with_its_message(tmp_path):
    """Rank 0 (the one that writes) cannot write its first frame; rank 1 is already waiting in
    the first gauge reduction: the run must end with rank 0's message, not hang."""
    out = tmp_path / "out"
    (out / "dambreak2d_h5" / "frame_000000.h5").mkdir(parents=True)  # a folder in the file's way
    result = taichisph("run", CASE, *SETTINGS, "--end", "0.04", "--ranks", "2", "--set", f"output.dir={out}",
                       timeout=180)
    assert result.returncode != 0
    assert "rank 0 of 2: error: IsADirectoryError" in result.stderr, result.stderr[-2000:]


@pytest.mark.slow
def test_a_moving_paddle_on_two_ranks_gives_the_bits_of_one(tmp_path):
    """The wave flume's piston, absorbing (driver/absorption.py), on 1 and 2 ranks (slabs along x,
    the paddle moving on rank 0): the same particles to the bit, the same paddle motion in bodies.csv
    and its force to rounding (partial sums over ranks); every rank takes each update of the
    absorber in step, from the level summed over ranks. Under mDBC the walls' copies near the face take
    their densities and, with no-slip walls, the velocities they show from their mirror nodes'
    fluid, within the wider halo; the sub-particle stresses of laminar + SPS viscosity come to
    the ghosts with every halo refresh (sph/viscosity/laminar_sps.py). (The dam break above has DBC walls.)"""
    flume = case_path("wave_flume2d.yaml")
    sets = ["--set", "physics.boundary=mdbc", "--set", "physics.wall_velocity=no_slip",
            "--set", "geometry.2.motion.absorb=true",
            "--set", "physics.viscosity.type=laminar_sps",
            "--set", "dp=0.04", "--set", "solver.precision=f64", "--set", "time.output_every=0.2",
            "--set", "time.gauge_every=0.05", "--set", "output.frames=false", "--set", "output.vtk=false",
            "--set", "output.progress_every=0", "--arch", "cpu", "--end", "0.45",
            # the flume's first 3 m, its damping zone in the last metre
            "--set", "domain.max=[3.0,0.8]", "--set", "geometry.0.fluid.box.max=[3.0,0.4]",
            "--set", "geometry.1.boundary.tank.max=[3.0,0.8]", "--set", "damping.0.from=[2.0,0]",
            "--set", "damping.0.to=[3.0,0]"]
    outs = {}
    for ranks in (1, 2):
        out = str(tmp_path / f"r{ranks}")
        run_on(flume, sets, ranks, out)
        outs[ranks] = (last_frame(os.path.join(out, "wave_flume2d.h5")),
                       np.genfromtxt(os.path.join(out, "bodies.csv"), delimiter=",", names=True))
    (one, bodies_one), (two, bodies_two) = outs[1], outs[2]
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(one[key], two[key])
    np.testing.assert_array_equal(bodies_one["paddle_x"], bodies_two["paddle_x"])
    assert np.ptp(bodies_one["paddle_x"]) > 0.001 and np.ptp(bodies_one["paddle_Fx"]) > 0
    scale = np.abs(bodies_one["paddle_Fx"]).max()
    np.testing.assert_allclose(bodies_two["paddle_Fx"], bodies_one["paddle_Fx"], rtol=0, atol=1e-11 * scale)


@pytest.mark.slow
def test_a_floating_box_on_a_2_by_2_grid_gives_the_bits_of_one(tmp_path):
    """A box dropped into a tank (test_floating.dropped_box) on 1 rank and on 4 as a 2 x 2 grid,
    the face between the columns of boxes through the box: its loads are sums of whole quanta
    (bodies/floating.py), so the ranks' partial sums add up to one rank's exactly, and the box and
    every particle move to the same bits; under mDBC, so the box's mirror nodes turn with it on
    every rank."""
    import yaml

    from test_floating import dropped_box

    outs = {}
    for ranks in (1, 4):
        out = tmp_path / f"r{ranks}"
        raw = dropped_box(out)
        raw["parallel"] = {"grid": [2, 2], "balance": "none"}
        raw["time"]["end"] = 0.15  # falling into the water, rolling
        raw["physics"] = {"boundary": "mdbc"}
        raw["output"]["hdf5"] = True
        path = tmp_path / f"box{ranks}.yaml"
        path.write_text(yaml.safe_dump(raw))
        result = taichisph("run", str(path), "--ranks", str(ranks), "--arch", "cpu", *threads(ranks))
        assert result.returncode == 0, result.stderr[-2000:]
        outs[ranks] = (last_frame(out / "dropped_box.h5"), np.genfromtxt(out / "bodies.csv", delimiter=",", names=True))
    (one, bodies_one), (two, bodies_two) = outs[1], outs[4]
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(one[key], two[key])
    for column in ("box_x", "box_y", "box_angle", "box_omega"):
        np.testing.assert_array_equal(bodies_one[column], bodies_two[column])
    assert bodies_one["box_y"][0] - bodies_one["box_y"][-1] > 0.01 and np.abs(bodies_one["box_angle"]).max() > 0


@pytest.mark.slow
def test_eight_ranks_on_a_2_by_2_by_2_grid_give_the_bits_of_one_in_3d(tmp_path):
    """The 3D dam break with its column (cases/dambreak3d.yaml, dp 0.04 m, 7,377 particles) to
    0.02 s on 1 rank and on 8 as 2 x 2 x 2 boxes (each with 7 neighbours: across faces, edges and
    a corner; the column stands across the faces): the same particles to the bit, and the force
    on the column to rounding (partial sums over ranks)."""
    case = case_path("dambreak3d.yaml")
    sets = ["--set", "dp=0.04", "--set", "solver.precision=f64", "--set", "time.output_every=0.02",
            "--set", "time.gauge_every=0.005", "--set", "output.frames=false", "--set", "output.vtk=false",
            "--set", "output.hdf5=true", "--set", "output.progress_every=0", "--arch", "cpu", "--end", "0.02"]
    outs = {}
    for ranks, grid in ((1, None), (8, (2, 2, 2))):
        out = str(tmp_path / f"r{ranks}")
        log = run_on(case, sets, ranks, out, grid)
        outs[ranks] = (last_frame(os.path.join(out, "dambreak3d.h5")), gauges(out), log)
    (one, gauges_one, _), (eight, gauges_eight, log) = outs[1], outs[8]
    assert "ranks: a 2 x 2 x 2 grid of boxes" in log
    assert len(one["id"]) == 7377
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(one[key], eight[key])
    for name in ("F_structure_x", "F_structure_y", "F_structure_z"):
        scale = max(np.abs(gauges_one[name]).max(), 1.0)
        np.testing.assert_allclose(gauges_eight[name], gauges_one[name], rtol=0, atol=1e-11 * scale)


@pytest.mark.slow
def test_periodic_axes_cut_in_two_give_the_bits_of_one(tmp_path):
    """The periodic box of cases/validation/taylor_green.yaml (periodic along x and y) as a shear
    layer, its lower half moving at (1, 0.3) m/s and its upper half at (-1, 0.3), at dp 0.04 m to
    0.1 s on 1 rank and on 2 cut along x (2 x 1): each box's neighbour lies across its inner face
    and across the wrap, the same rank (the halo goes to it once, the nearest image decides), and
    particles cross the wrap into the other rank's box: the same particles to the bit."""
    case = case_path("validation/taylor_green.yaml")
    layers = ("[{fluid: {box: {min: [0, 0], max: [1, 0.5]}, velocity: [1.0, 0.3]}}, "
              "{fluid: {box: {min: [0, 0.5], max: [1, 1]}, velocity: [-1.0, 0.3]}}]")
    sets = ["--set", f"geometry={layers}", "--set", "dp=0.04", "--set", "time.output_every=0.1", "--set", "output.hdf5=true",
            "--set", "output.vtk=false", "--set", "output.progress_every=0", "--arch", "cpu", "--end", "0.1"]
    outs = {}
    for ranks, grid in ((1, None), (2, (2, 1))):
        out = str(tmp_path / f"r{ranks}")
        run_on(case, sets, ranks, out, grid)
        outs[ranks] = frames(out, "taylor_green")
    first, last = outs[1][0], outs[1][-1]
    wrapped = np.abs(last["pos"][:, 0] - first["pos"][:, 0]) > 0.5  # moved across the wrap along x
    assert wrapped.sum() > 0
    assert len(outs[2]) == len(outs[1]) == 2
    assert_frames_of_one(outs[1], outs[2])
