import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = os.path.join(ROOT, "cases")


def case_path(name):
    return os.path.join(CASES, name)


@pytest.fixture
def quiet(tmp_path):
    """Overrides that keep a test's run off the terminal and inside its tmp folder."""
    return {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
            "output.dir": str(tmp_path / "out")}


sys.path.insert(0, ROOT)

