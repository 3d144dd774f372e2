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


def fluid_block(quiet, box_min=(0.0, 0.0), box_max=(1.0, 1.0), physics=None, solver=None, **extra):
    """A 2D block of fluid at rest in the unit domain, no gravity, f64, dp = 0.02, no outputs:
    the set-up of the operator tests (one PI evaluation on a known field)."""
    import taichisph as ts
    from taichisph.case import case_from_dict

    raw = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 0.1},
           "physics": {"gravity": [0.0, 0.0], "speed_of_sound": 10.0, **(physics or {})},
           "solver": {"precision": "f64", **(solver or {})},
           "geometry": [{"fluid": {"box": {"min": list(box_min), "max": list(box_max)}}}], **extra}
    return ts.Simulation(case_from_dict(raw, quiet), outputs=False)

