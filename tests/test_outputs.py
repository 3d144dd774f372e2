"""Outputs read back with the tools users have: meshio (VTK + .pvd), h5py, csv; PNG frames; run log."""
import os
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np
import pytest
import yaml

import taichisph as ts
from conftest import case_path


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    overrides = {"dp": 0.08, "time.end": 0.05, "time.output_every": 0.01, "time.gauge_every": 0.005,
                 "solver.arch": "cpu", "output.progress_every": 0, "output.dir": str(out),
                 "output.frame_width": 320}
    case = ts.load_case(case_path("dambreak2d.yaml"), overrides=overrides)
    sim = ts.Simulation(case)
    sim.run()
    return case, sim, out


@pytest.mark.slow
def test_vtk_series_opens_as_one_dataset(finished_run):
    case, sim, out = finished_run
    root = ET.parse(out / f"{case.name}.pvd").getroot()
    entries = root.findall("./Collection/DataSet")
    times = [float(e.get("timestep")) for e in entries]
    assert len(entries) == 6 and times[0] == 0.0 and times == sorted(times)
    assert times[-1] == pytest.approx(sim.time)
    last = meshio.read(out / entries[-1].get("file"))
    final = sim.particles()
    assert len(last.points) == len(final["id"]) and last.points.shape[1] == 3
    np.testing.assert_array_equal(last.point_data["id"], final["id"])
    np.testing.assert_allclose(last.points[:, :2], final["pos"], rtol=1e-6)
    for key in ("velocity", "density", "pressure", "kind", "speed"):
        assert key in last.point_data
    assert not [f for f in os.listdir(out / "vtk") if "partial" in f]


def test_hdf5_holds_every_output_time_with_the_case(finished_run):
    case, sim, out = finished_run
    with h5py.File(out / f"{case.name}.h5", "r") as f:
        assert f.attrs["taichisph_version"] == ts.__version__
        assert yaml.safe_load(f.attrs["case"])["name"] == case.name
        frames = sorted(f["frames"])
        assert len(frames) == 6
        last = f["frames"][frames[-1]]
        assert last.attrs["time"] == pytest.approx(sim.time)
        np.testing.assert_array_equal(last["id"][...], sim.particles()["id"])
        np.testing.assert_allclose(last["press"][...], sim.particles()["press"])


def test_gauges_csv_has_a_column_per_gauge_and_a_row_per_time(finished_run):
    case, _, out = finished_run
    data = np.genfromtxt(out / "gauges.csv", delimiter=",", names=True)
    assert list(data.dtype.names) == ["time", "front", "P1", "H1", "F_obstacle_x", "F_obstacle_y"]
    assert len(data) == 11 and np.all(np.diff(data["time"]) > 0)
    last_row = (np.floor(1.0 / case.dp) - 0.5) * case.dp  # the column's last lattice row in x
    assert data["front"][0] == pytest.approx(last_row, rel=1e-6)


def test_png_frames_and_run_log(finished_run):
    case, _, out = finished_run
    frames = sorted(os.listdir(out / "frames"))
    assert len(frames) == 6
    with open(out / "frames" / frames[-1], "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    width = int.from_bytes(head[16:20], "big")
    assert width == 320
    log = (out / "run.log").read_text()
    assert "time per stage: NL" in log and "particle-steps/s" in log


@pytest.mark.parametrize("fmt", ["gif", "mp4"])
def test_movie_holds_every_frame(finished_run, fmt, tmp_path):
    """`taichisph movie` turns the run's six frames into a movie of six frames, at even sides for MP4."""
    import imageio.v2 as imageio

    from taichisph import cli

    _, _, out = finished_run
    movie = tmp_path / f"run.{fmt}"
    assert cli.main(["movie", str(out), "--format", fmt, "--output", str(movie)]) == 0
    reader = imageio.get_reader(str(movie))
    frames = [frame for frame in reader]
    assert len(frames) == 6
    if fmt == "mp4":
        assert frames[0].shape[0] % 2 == 0 and frames[0].shape[1] % 2 == 0
    assert not [f for f in os.listdir(tmp_path) if "partial" in f]


def test_movie_without_frames_is_a_clear_error(tmp_path, capsys):
    from taichisph import cli

    assert cli.main(["movie", str(tmp_path)]) == 2
    assert "no PNG frames in" in capsys.readouterr().err
