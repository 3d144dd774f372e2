import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = os.path.join(ROOT, "cases")
VALIDATION = os.path.join(os.path.dirname(ROOT), "shared", "validation")


def case_path(name):
    return os.path.join(CASES, name)


@pytest.fixture
def quiet(tmp_path):
    """Overrides that keep a test's run off the terminal and inside its tmp folder."""
    return {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
            "output.dir": str(tmp_path / "out")}


sys.path.insert(0, ROOT)


def read_reference(name):
    """A shipped validation CSV (`#` comment lines, a header line, numbers) as {column: array}."""
    import numpy as np

    with open(os.path.join(VALIDATION, name)) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {h: data[:, k] for k, h in enumerate(header)}
