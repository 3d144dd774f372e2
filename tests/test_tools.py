"""The tools stay runnable: a quick validation case writes its report, the benchmark prints rates."""
import os
import subprocess
import sys

import numpy as np

from conftest import ROOT


def test_validate_writes_a_report(tmp_path):
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "validate.py"), "--quick", "--no-plots",
                          "poiseuille", "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    report = (tmp_path / "README.md").read_text()
    assert "| u(y) at t = 1.0000 s |" in report and "error =" in report


def test_bench_prints_particle_steps_per_second():
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "bench.py"), "--sizes", "8000",
                          "--threads", "1", "--steps", "2"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "p-steps/s" in run.stdout and "PI ms" in run.stdout
    last = run.stdout.strip().splitlines()[-1].split()
    assert int(last[0]) > 4000 and float(last[3].replace(",", "")) > 0
    steal, cpu_rate = float(last[4].rstrip("%")), float(last[5].replace(",", ""))
    assert 0 <= steal <= 100 and cpu_rate > 0


def test_lobovsky_measures_on_a_known_signal():
    """The wall-pressure measures of tools/validate.py on a signal with known answers: a ramp keeps
    its value under the running mean away from the ends, a spike one sample wide is averaged over
    the window, the impact is the first sample at P* >= 0.2."""
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import validate

    t = np.linspace(0, 7, 7001)  # dT* = 0.001
    ramp = 0.1 * t
    smooth = validate.running_mean(t, ramp, 0.05)
    np.testing.assert_allclose(smooth[100:-100], ramp[100:-100], rtol=1e-9)
    spike = np.where(np.arange(len(t)) == 3000, 51.0, 0.0)
    assert validate.running_mean(t, spike, 0.05).max() == 1.0  # 51 samples in the window
    impact, peak, mean = validate.pressure_measures(t, ramp, smooth)
    assert abs(impact - 2.0) <= 0.001 and abs(mean - 0.4) < 1e-9
    assert abs(peak - 0.7) < 0.002  # at the end the window is one-sided: 0.1 (7 - 0.0125)


def test_gpu_check_dry_run_on_the_cpu(tmp_path):
    """tools/gpu_check.py cannot run here for real (no GPU); its dry run walks every line of it."""
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "gpu_check.py"), "--arch", "cpu",
                          "--sizes", "5000", "--blocks", "0", "--steps", "1", "--agree-steps", "1"],
                         capture_output=True, text=True, timeout=600, env={**os.environ, "OUT": str(tmp_path)})
    assert run.returncode == 0, run.stderr
    assert ": agree" in run.stdout and (tmp_path / "gpu_check.json").exists()
