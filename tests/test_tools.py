"""The tools stay runnable: a quick validation case writes its report, the benchmark prints rates."""
import os
import subprocess
import sys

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
