"""tools/regression.py: the committed hashes of a few short runs hold, and a changed run is caught."""
import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT

TOOL = os.path.join(ROOT, "tools", "regression.py")


def check(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=900)


@pytest.mark.slow
def test_every_run_matches_its_committed_hash():
    run = check()
    assert run.returncode == 0, run.stdout + run.stderr
    if "not compared" in run.stdout:
        pytest.skip(run.stdout.strip().splitlines()[-1])
    assert "all hashes equal" in run.stdout


@pytest.mark.slow
def test_a_run_whose_state_changed_is_reported(tmp_path):
    with open(os.path.join(ROOT, "tools", "regression_hashes.json")) as f:
        committed = json.load(f)
    state, readings = committed["hashes"]["dambreak2d"].split("-")
    committed["hashes"]["dambreak2d"] = f"{state[::-1]}-{readings}"  # as if a particle had moved
    changed = tmp_path / "hashes.json"
    changed.write_text(json.dumps(committed))
    run = check("--only", "dambreak2d", "--check", str(changed))
    if "not compared" in run.stdout:
        pytest.skip(run.stdout.strip().splitlines()[-1])
    assert run.returncode == 1 and "DIFFERS: dambreak2d" in run.stdout, run.stdout + run.stderr
