"""Runs that survive: kill a run (SIGTERM, SIGKILL at random moments, often inside a checkpoint
write), resume it, and get the bits of an uninterrupted run, with outputs free of gaps and
duplicates; bad checkpoints are refused and the previous one is used."""
import os
import random
import signal
import subprocess
import sys
import time

import h5py
import meshio
import numpy as np
import pytest

import taichisph as ts
from taichisph.output import checkpoint
from taichisph.driver.simulation import OutputDirInUse
from conftest import case_path

CASE = case_path("dambreak2d.yaml")
SETTINGS = {"dp": 0.08, "time.end": 0.25, "time.output_every": 0.05, "time.gauge_every": 0.01,
            "solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
            "output.frames": False}


def command(out_dir, *extra, every=1e-6):
    sets = [f"--set={k}={v}" for k, v in {**SETTINGS, "output.dir": out_dir,
                                           "output.checkpoint_every": every}.items()]
    return [sys.executable, "-m", "taichisph", "run", CASE, *sets, *extra]


def final_frame(out_dir):
    with h5py.File(os.path.join(out_dir, "dambreak2d.h5"), "r") as f:
        frames = sorted(f["frames"])
        last = f["frames"][frames[-1]]
        return len(frames), last.attrs["time"], {k: last[k][...] for k in ("pos", "vel", "rho", "id")}


def wait_for_checkpoint(proc, out_dir, timeout=300):
    start = time.time()
    while not checkpoint.candidates(out_dir):
        assert proc.poll() is None, proc.communicate()
        assert time.time() - start < timeout, "no checkpoint appeared"
        time.sleep(0.05)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("whole"))
    run = subprocess.run(command(out, every=0), capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    return out


def newest_step(out_dir):
    files = checkpoint.candidates(out_dir)
    return int(os.path.basename(files[0])[11:21]) if files else -1


@pytest.mark.slow
def test_killed_runs_resume_to_identical_bits(uninterrupted, tmp_path):
    out = str(tmp_path / "killed")
    total_steps = newest_step(uninterrupted)  # the uninterrupted run ends with a checkpoint
    rng = random.Random(2026)
    proc = subprocess.Popen(command(out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for_checkpoint(proc, out)
    proc.send_signal(signal.SIGTERM)  # a polite stop: finish the step, checkpoint, exit
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM and "continue with --resume" in err
    # then SIGKILL at random steps; a checkpoint is written after every batch of steps (the run
    # loop reads the device clock once per batch: at most 50 steps, one near outputs), so a kill
    # often lands inside a write
    targets = sorted(rng.sample(range(total_steps // 10, 9 * total_steps // 10), 3))
    for target in targets:
        proc = subprocess.Popen(command(out, "--resume"), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        while newest_step(out) < target and proc.poll() is None:
            time.sleep(0.01)
        assert proc.poll() is None, proc.communicate()
        proc.kill()
        proc.wait()
    final = subprocess.run(command(out, "--resume"), capture_output=True, text=True, timeout=600)
    assert final.returncode == 0, final.stderr
    n_a, t_a, a = final_frame(uninterrupted)
    n_b, t_b, b = final_frame(out)
    assert (n_a, t_a) == (n_b, t_b)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    with open(os.path.join(uninterrupted, "gauges.csv")) as fa, open(os.path.join(out, "gauges.csv")) as fb:
        assert fa.read() == fb.read()  # no row lost, none twice
    vtus = sorted(os.listdir(os.path.join(out, "vtk")))
    assert vtus == sorted(os.listdir(os.path.join(uninterrupted, "vtk")))
    assert len(checkpoint.candidates(out)) <= checkpoint.KEEP


def short_run(tmp_path, **overrides):
    case = ts.load_case(CASE, overrides={**SETTINGS, "output.dir": str(tmp_path / "out"),
                                         "output.checkpoint_every": 0, **overrides})
    return case, ts.Simulation(case)


@pytest.mark.slow
def test_truncated_corrupt_and_foreign_checkpoints_are_refused(tmp_path):
    case, sim = short_run(tmp_path)
    sim.run(until=0.01)
    older = sim.write_checkpoint()
    steps_older = sim.steps
    sim.run(until=0.02)  # ends with a checkpoint of its own
    newest = checkpoint.candidates(case.output.dir)[0]
    assert newest != older
    with open(newest, "r+b") as f:
        f.truncate(os.path.getsize(newest) // 2)
    path, arrays = checkpoint.newest_valid(case.output.dir, sim.fingerprint, sim.solver.state.saved_keys)
    assert path == older and int(arrays["steps"]) == steps_older
    resumed = ts.Simulation(case, resume=True)
    assert resumed.steps == steps_older
    with open(older, "r+b") as f:  # flip bytes inside the particle data: the zip CRC catches it
        f.seek(os.path.getsize(older) // 2)
        chunk = f.read(64)
        f.seek(os.path.getsize(older) // 2)
        f.write(bytes(b ^ 0xFF for b in chunk))
    with pytest.raises(checkpoint.CheckpointError, match="no valid checkpoint"):
        checkpoint.newest_valid(case.output.dir, sim.fingerprint, sim.solver.state.saved_keys)
    with pytest.raises(checkpoint.CheckpointError):
        checkpoint.read(newest, sim.fingerprint)


def test_a_share_of_a_checkpoint_larger_than_the_slots_is_refused_before_any_is_written(tmp_path):
    """A rank resumed on other ranks than wrote the checkpoint may be given more particles than
    its slots (parallel.capacity): refused with the key named, not copied past the fields' end."""
    case, sim = short_run(tmp_path)
    arrays = sim.solver.state.save()
    pos_before = sim.solver.state.pos.to_numpy()
    one_more = {k: (np.concatenate([v, v[-1:]]) if np.ndim(v) else v) for k, v in arrays.items()}
    one_more["n_live"] = np.int64(arrays["n_live"] + 1)
    with pytest.raises(RuntimeError, match=f"{sim.solver.state.capacity + 1} particles, more than its "
                                           f"{sim.solver.state.capacity} slots; raise parallel.capacity"):
        sim.solver.state.load(one_more)
    np.testing.assert_array_equal(sim.solver.state.pos.to_numpy(), pos_before)


def test_checkpoint_of_another_case_is_refused(tmp_path):
    case, sim = short_run(tmp_path)
    sim.run(until=0.005)
    other = checkpoint.case_fingerprint(ts.load_case(CASE, overrides={**SETTINGS, "dp": 0.1}))
    with pytest.raises(checkpoint.CheckpointError, match="another case"):
        checkpoint.newest_valid(case.output.dir, other, sim.solver.state.saved_keys)


def test_the_fingerprint_holds_what_makes_the_simulation_and_not_how_it_is_run():
    """Damping zones, the time step and shifting change the simulation; the end, the outputs, the
    threads and the pair loop do not (a resumed run may change those)."""
    flume = case_path("wave_flume2d.yaml")
    base = checkpoint.case_fingerprint(ts.load_case(flume))
    for key, value in (("damping.0.strength", 5), ("solver.cfl", 0.1), ("solver.shifting.coef", -2.0),
                       ("geometry.2.motion.period", 1.2)):
        assert checkpoint.case_fingerprint(ts.load_case(flume, overrides={key: value})) != base, key
    for key, value in (("time.end", 1.0), ("output.vtk", False), ("solver.threads", 1), ("solver.pairs", "symmetric")):
        assert checkpoint.case_fingerprint(ts.load_case(flume, overrides={key: value})) == base, key


@pytest.mark.slow
def test_output_folder_of_another_case_is_refused_unless_asked(tmp_path):
    case, sim = short_run(tmp_path)
    sim.run(until=0.005)
    finer = ts.load_case(CASE, overrides={**SETTINGS, "dp": 0.06, "output.dir": case.output.dir})
    with pytest.raises(OutputDirInUse, match="--overwrite"):
        ts.Simulation(finer)
    ts.Simulation(finer, overwrite=True).run(until=0.005)


@pytest.mark.slow
def test_a_full_disk_stops_cleanly_and_keeps_complete_files(tmp_path, monkeypatch):
    import errno

    from taichisph.output import vtk
    from taichisph.driver.simulation import DiskFull

    case, sim = short_run(tmp_path)
    real_write = vtk.meshio.write
    calls = {"n": 0}

    def write_until_full(path, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] > 2:  # the third file does not fit
            real_write(path, *args, **kwargs)  # a partial file exists at the moment of failure
            raise OSError(errno.ENOSPC, "No space left on device", path)
        return real_write(path, *args, **kwargs)

    monkeypatch.setattr(vtk.meshio, "write", write_until_full)
    with pytest.raises(DiskFull, match="disk full .* continue with --resume"):
        sim.run()
    files = sorted(os.listdir(os.path.join(case.output.dir, "vtk")))
    assert files == ["dambreak2d_000000.vtu", "dambreak2d_000001.vtu"]  # no partial file left
    for f in files:
        meshio.read(os.path.join(case.output.dir, "vtk", f))


KILL_INSIDE_WRITE = """
import io, os, signal, sys
import numpy as np
from taichisph.cli import main
from taichisph.output import checkpoint

real_savez, calls = np.savez, [0]

def savez_then_die(file, **arrays):  # the K-th checkpoint: half its bytes, then SIGKILL
    calls[0] += 1
    if calls[0] < int(os.environ["KILL_AT"]):
        return real_savez(file, **arrays)
    buffer = io.BytesIO()
    real_savez(buffer, **arrays)
    file.write(buffer.getvalue()[: len(buffer.getvalue()) // 2])
    file.flush()
    os.kill(os.getpid(), signal.SIGKILL)

checkpoint.np.savez = savez_then_die
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
def test_kill_inside_a_checkpoint_write_resumes_to_identical_bits(uninterrupted, tmp_path):
    """A real SIGKILL halfway through writing a checkpoint (the process kills itself there)."""
    out = str(tmp_path / "torn")
    args = command(out)[3:]  # after `python -m taichisph`
    env = {**os.environ, "KILL_AT": str(random.Random(7).randint(5, 60))}  # of ~70 checkpoints
    killed = subprocess.run([sys.executable, "-c", KILL_INSIDE_WRITE, *args], env=env,
                            capture_output=True, text=True, timeout=600)
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    folder = checkpoint.checkpoint_dir(out)
    assert [f for f in os.listdir(folder) if ".partial" in f], "the kill left no torn file"
    final = subprocess.run(command(out, "--resume"), capture_output=True, text=True, timeout=600)
    assert final.returncode == 0, final.stderr
    assert not [f for f in os.listdir(folder) if ".partial" in f]
    _, _, a = final_frame(uninterrupted)
    _, _, b = final_frame(out)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    with open(os.path.join(uninterrupted, "gauges.csv")) as fa, open(os.path.join(out, "gauges.csv")) as fb:
        assert fa.read() == fb.read()


class OneOfTwoRanks:
    """The rank/size/allgather a checkpoint write asks of the run's domain, for one rank of two
    with the other rank's answer scripted (its counts)."""
    size = 2

    def __init__(self, rank, other):
        self.rank, self.other = rank, other

    def allgather(self, value):
        if value is None:
            return [None, None]
        return [value, self.other] if self.rank == 0 else [self.other, value]


def saved_part(ids, n_fluid):
    return {"pos": np.asarray(ids, float)[:, None], "pid": np.asarray(ids), "n_live": np.int64(len(ids)),
            "n_fluid": np.int64(n_fluid)}


def test_a_checkpoint_in_parts_reads_back_as_one_file_of_all_particles_would(tmp_path):
    """Two ranks' parts: all particles come back fluid of every part first, then boundary, the
    order one rank's checkpoint of the same particles holds, so a resume over another rank count
    sorts them the same; a rank's share keeps that order; bookkeeping whose length happens to be
    the particle count (the output times) stays whole; a checkpoint missing a part is refused."""
    out = str(tmp_path)
    lower, upper = saved_part([0, 1, 10], 2), saved_part([2, 11, 12], 1)
    bookkeeping = {"steps": np.int64(40), "time": np.float64(0.5), "output_times": np.arange(6) * 0.1}
    checkpoint.write(out, "case", upper, bookkeeping, 40, OneOfTwoRanks(1, (3, 2)))
    path = checkpoint.write(out, "case", lower, bookkeeping, 40, OneOfTwoRanks(0, (3, 1)))
    whole = checkpoint.read_share(path, "case", ("pos", "pid"))
    np.testing.assert_array_equal(whole["pid"], [0, 1, 2, 10, 11, 12])
    assert whole["n_fluid"] == 3 and whole["n_live"] == 6 and whole["time"] == 0.5
    np.testing.assert_array_equal(whole["output_times"], bookkeeping["output_times"])
    share = checkpoint.read_share(path, "case", ("pos", "pid"), chosen=lambda pos: pos[:, 0] % 2 == 0)
    np.testing.assert_array_equal(share["pid"], [0, 2, 10, 12])
    assert share["n_fluid"] == 2 and share["n_live"] == 4
    os.remove(path[:-len(".npz")] + ".part_0001.npz")
    with pytest.raises(checkpoint.CheckpointError, match="part_0001.npz: unreadable"):
        checkpoint.newest_valid(out, "case", ("pos", "pid"))
