"""The tools stay runnable: a quick validation case writes its report, the benchmark prints rates."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT


@pytest.mark.slow
def test_validate_writes_a_report(tmp_path):
    """A spec's test tier through the CLI: its section, with each judged row's bound and verdict."""
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "validate.py"), "--tier", "test", "--no-plots",
                          "taylor_green", "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    report = (tmp_path / "README.md").read_text()
    assert "| max speed at t = 0.50 s | " in report and "| 3.00 % | yes |" in report
    assert "`python tools/validate.py --tier test taylor_green`" in report and "error =" in report
    assert "outside their bounds" not in run.stdout


@pytest.mark.slow
def test_bench_prints_particle_steps_per_second():
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "bench.py"), "--sizes", "8000",
                          "--threads", "1", "--steps", "2"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "p-steps/s" in run.stdout and "PI ms" in run.stdout
    last = run.stdout.strip().splitlines()[-1].split()
    assert int(last[0]) > 4000 and float(last[3].replace(",", "")) > 0
    steal, cpu_rate = float(last[4].rstrip("%")), float(last[5].replace(",", ""))
    assert 0 <= steal <= 100 and cpu_rate > 0


@pytest.mark.slow
def test_bench_study_writes_every_variant(tmp_path):
    """The study at one small size, one round: a CSV row per variant, speedups relative to the
    unoptimised version (1 for itself, by wall and by CPU time)."""
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "bench.py"), "--study", "--sizes", "4000",
                          "--threads", "1", "--steps", "1", "--repeats", "1", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import bench

    with open(tmp_path / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["variant"] for r in rows] == list(bench.STUDY_VARIANTS)
    assert float(rows[0]["speedup"]) == 1.0 and float(rows[0]["cpu_speedup"]) == 1.0
    assert all(float(r["cpu_speedup"]) > 0 and float(r["bytes_per_particle"]) > 0 for r in rows)


FAKE_PYSPH = """#!{python}
import sys, time
steps = int(sys.argv[sys.argv.index("--max-steps") + 1])
end = time.process_time() + 0.02 * steps  # CPU time in proportion to the steps
while time.process_time() < end:
    pass
print("No of particles:\\n  fluid: 800\\n  boundary: 200\\n  Total: 1000")
print(f"Run took: {{0.01 * steps:.5f}} secs")
"""


@pytest.mark.slow
def test_versus_pysph_reads_the_reference_rate(tmp_path):
    """tools/versus_pysph.py against a stand-in for `pysph` that reports 1,000 particles and 0.01 s
    a step: its wall rate is 1000 x (25 - 5) / (0.25 - 0.05) = 100,000 particle-steps/s."""
    fake = tmp_path / "pysph"
    fake.write_text(FAKE_PYSPH.format(python=sys.executable))
    fake.chmod(0o755)
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "versus_pysph.py"), "--pysph", str(fake),
                          "--rounds", "1", "--steps", "1", "--threads", "1"],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    row = next(line.split() for line in run.stdout.splitlines() if line.split()[:1] == ["1"])
    assert row[1] == "100,000"
    cpu_rate, ours = float(row[3].replace(",", "")), float(row[4].replace(",", ""))
    assert 0 < cpu_rate < 1000 * 20 * os.cpu_count() / 0.3  # at least 0.4 s of CPU for 20 steps
    assert float(row[7]) == pytest.approx(ours / 100_000, rel=0.01)
    assert "CPU-time rates: median" in run.stdout


def test_lobovsky_measures_on_a_known_signal():
    """The wall-pressure measures of tools/validate.py on a signal with known answers: a ramp keeps
    its value under the running mean away from the ends, a spike one sample wide is averaged over
    the window, the impact is the first sample at P* >= 0.2."""
    from taichisph.validation import measures as validate

    t = np.linspace(0, 7, 7001)  # dT* = 0.001
    ramp = 0.1 * t
    smooth = validate.running_mean(t, ramp, 0.05)
    np.testing.assert_allclose(smooth[100:-100], ramp[100:-100], rtol=1e-9)
    spike = np.where(np.arange(len(t)) == 3000, 51.0, 0.0)
    assert validate.running_mean(t, spike, 0.05).max() == 1.0  # 51 samples in the window
    impact, peak, mean = validate.pressure_measures(t, ramp, smooth)
    assert abs(impact - 2.0) <= 0.001 and abs(mean - 0.4) < 1e-9
    assert abs(peak - 0.7) < 0.002  # at the end the window is one-sided: 0.1 (7 - 0.0125)


def test_heave_measures_on_a_damped_oscillation_let_go_at_rest():
    """y = c + e^{-s t} (cos w t + s / w sin w t) starts at rest, has its extrema at t = n pi / w
    with values c + (-1)^n e^{-s n pi / w}: the first crest at 2 pi / w, each swing e^{-s pi / w}
    of the one before, whatever c is."""
    from taichisph.validation import measures as validate

    s, w = 0.8, 7.0
    t = np.arange(0.0, 3.0, 1e-4)
    y = 0.4 + np.exp(-s * t) * (np.cos(w * t) + s / w * np.sin(w * t))
    measured = validate.heave_measures(t, y)
    assert measured["period"] == pytest.approx(2 * np.pi / w, abs=2e-4)
    assert measured["second"] == pytest.approx(np.exp(-s * np.pi / w), rel=1e-6)
    assert measured["third"] == pytest.approx(np.exp(-s * np.pi / w), rel=1e-6)


def test_spheric2_measures_on_the_experiment_itself_and_late():
    """SPHERIC test 2's record (taichisph/data/kleefsman2005_spheric2.csv) gives Kleefsman et al.'s
    arrivals (H3 0.22 s, H2 0.37 s, the box at P1 0.395 s: its columns are named by the gauges'
    positions), measured against itself no height difference, and the same record 30 ms late the
    arrivals and the reservoir's drawdown 30 ms later and a difference on the rising H2 and the
    falling H4; a volume gauge's column (H3_volume) gives its own arrival."""
    from taichisph.validation import measures as validate

    experiment, arrivals = validate.spheric2_experiment()
    assert arrivals["H3 arrival"] == pytest.approx(0.22, abs=0.003)
    assert arrivals["H2 arrival"] == pytest.approx(0.37, abs=0.003)
    assert arrivals["P1 arrival"] == pytest.approx(0.395, abs=0.003)
    assert arrivals["H1 arrival"] > 0.8  # behind the box
    assert arrivals["H4 drawdown"] == pytest.approx(0.165, abs=0.003)  # 3 cm below 0.5503 m
    t = experiment["t"]
    same = validate.spheric2_measures(t, experiment, experiment)
    assert all(same[f"{name} height"] == 0 for name in ("H2", "H3", "H4"))
    late = {name: np.interp(t - 0.03, t, values) for name, values in experiment.items()}
    lagged = validate.spheric2_measures(t, late, experiment)
    for name, _ in validate.SPHERIC2_ARRIVALS:
        assert lagged[f"{name} arrival"] == pytest.approx(arrivals[f"{name} arrival"] + 0.03, abs=1e-9)
    assert lagged["H4 drawdown"] == pytest.approx(arrivals["H4 drawdown"] + 0.03, abs=1e-9)
    assert lagged["H2 height"] > 0.02 and lagged["H4 height"] > 0.01
    thin = {**experiment, "H3_volume": np.interp(t - 0.01, t, experiment["H3"])}  # a volume gauge 10 ms late
    by_volume = validate.spheric2_arrivals(t, thin)
    assert by_volume["H3 arrival (volume)"] == pytest.approx(arrivals["H3 arrival"] + 0.01, abs=1e-9)
    assert "H2 arrival (volume)" not in by_volume  # no such column


def test_record_means_average_a_run_as_the_spheric2_record_is_averaged():
    """A run's gauges sampled at 1 kHz, a little after each millisecond (a gauge is read at the
    first step end past its time), averaged as the record is (5 ms bins centred on its times): a
    spike of one sample counts for a fifth of its height, a constant stays itself, a ramp's mean is
    its value at the bin's centre less the samples' lag, and a run sampled every 5 ms keeps its
    samples; a bin past the run's end is left out."""
    from taichisph.validation import measures as validate

    centres = np.arange(1, 201) * 0.005  # the record's times, 0.005-1.0 s
    t = np.arange(0, 901) * 0.001 + 0.0001  # to 0.9 s, 0.1 ms late
    table = np.zeros(len(t), dtype=[("time", float), ("P1", float), ("H4", float), ("ramp", float)])
    table["time"], table["H4"], table["ramp"] = t, 0.55, t
    table["P1"][400] = 50e3  # one sample at 0.4001 s
    means = validate.record_means(table, centres)
    assert means["t"][-1] == pytest.approx(0.9)  # the bins after the run's end are left out
    assert means["P1"].max() == pytest.approx(10e3)
    assert means["t"][np.argmax(means["P1"])] == pytest.approx(0.4)
    assert np.allclose(means["H4"], 0.55)
    assert np.allclose(means["ramp"][1:-1], means["t"][1:-1] + 0.0001)
    coarse = table[::5]  # every 5 ms: one sample a bin
    kept = validate.record_means(coarse, centres)
    assert np.array_equal(kept["ramp"], coarse["ramp"][1:])  # t = 0 is before the first bin


@pytest.mark.slow
def test_gpu_check_script_runs_smoke_test_only(tmp_path):
    """A smoke test of tools/gpu_check.py, not a GPU check: with no GPU here its dry run compares
    the CPU with itself, which proves only that every line of the script runs and that it says so."""
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "gpu_check.py"), "--arch", "cpu",
                          "--sizes", "5000", "--blocks", "0", "--steps", "1", "--agree-steps", "1"],
                         capture_output=True, text=True, timeout=600, env={**os.environ, "OUT": str(tmp_path)})
    assert run.returncode == 0, run.stderr
    assert "dry run, CPU against CPU: agreement not tested" in run.stdout
    assert (tmp_path / "gpu_check.json").exists()


def test_the_spheric2_case_for_dualsphysics_moves_its_lattice_and_faces_with_dp():
    """tools/versus_dualsphysics.py spheric2-xml: at dp 0.03 the lattice starts 6 dp below 0, the
    tank's faces for the normals lie dp/2 inside its walls (the far walls' first rows on the
    lattice past the tank, at x 3.24 and y 1.02), drawn with their normals towards the water
    (GenCase gives none to a particle in front of a face), and the box's dp/2 outside the hull of
    its particles (x 0.69-0.81, y 0.30-0.69 on the lattice, up to z 0.15), its foot on the floor's face;
    the box's particles are drawn on that hull."""
    import xml.etree.ElementTree as ET

    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import versus_dualsphysics

    root = ET.fromstring(versus_dualsphysics.spheric2_xml(0.03).encode())
    assert root.find(".//definition").get("dp") == "0.03"
    assert root.find(".//pointmin").attrib == {"x": "-0.18", "y": "-0.18", "z": "-0.18"}
    normals = root.find(".//list[@name='GeometryForNormals']")
    tank, box = normals.findall("drawbox")
    coords = lambda e, tag: [float(e.find(tag).get(a)) for a in "xyz"]  # noqa: E731
    np.testing.assert_allclose(coords(tank, "point"), [0.015] * 3)
    np.testing.assert_allclose(coords(tank, "size"), [3.21, 0.99, 1.0])
    commands = list(normals)
    inverted = [c.get("invert") for c in commands[:commands.index(tank)] if c.tag == "setnormalinvert"]
    assert inverted[-1:] == ["true"]
    assert [c.get("invert") for c in commands[commands.index(tank):commands.index(box)]
            if c.tag == "setnormalinvert"] == ["false"]
    np.testing.assert_allclose(coords(box, "point"), [0.675, 0.285, 0.015])
    np.testing.assert_allclose(coords(box, "size"), [0.15, 0.42, 0.15])
    # the box's particles drawn on that hull: GenCase rounds a drawbox's corners to the nearest
    # lattice point, which from the box as measured would add a column at x 0.84 at dp 0.04
    solid = root.find(".//mainlist").findall("drawbox")[-1]
    np.testing.assert_allclose(coords(solid, "point"), [0.69, 0.30, 0.0])
    np.testing.assert_allclose(coords(solid, "size"), [0.12, 0.39, 0.15])
    assert root.find(".//parameter[@key='Boundary']").get("value") == "2"


def test_the_pressure_impulse_integrates_the_impact_from_its_start():
    """A step to 5 kPa at t = 0.4 s held 0.2 s: the impulse over the impact's first 0.1 s is
    500 Pa s (the level 2 kPa first reached at 0.4 s), a spike before it does not start it unless it
    reaches the level, and a signal that never does has none."""
    from taichisph.validation.measures import pressure_impulse

    t = np.arange(0.0, 1.0, 0.001)
    step = np.where((t >= 0.4 - 1e-9) & (t < 0.6), 5000.0, 0.0)
    assert pressure_impulse(t, step) == pytest.approx(500.0, rel=1e-9)
    spiked = step + np.where(np.abs(t - 0.2) < 1e-9, 1999.0, 0.0)
    assert pressure_impulse(t, spiked) == pytest.approx(500.0, rel=1e-9)
    assert pressure_impulse(t, 0.5 * step) == pytest.approx(250.0, rel=1e-9)  # 2.5 kPa reaches the level too
    assert pressure_impulse(t, 0.3 * step) is None
