import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = os.path.join(ROOT, "cases")

# Taichi's offline cache of compiled kernels keeps 100 MB by default and, once full, drops the
# least recently used quarter of it; the suite compiles more kernel variants than that (every
# dimension, precision, model and body set it tests), so it would drop and recompile its own
# kernels as it goes. The suite's processes, and the runs they start, keep up to 1 GiB.
os.environ.setdefault("TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES", str(1 << 30))
# The multi-process tests start 2 to 8 ranks on two cores beside a second pytest worker. An MPICH
# rank waiting for a message spins on its core; told to yield at every poll, and to sleep when it
# does, it leaves the cores to the ranks and tests with work: measured on this 2-core host, an
# 8-rank run of the 3D dam break took 36 s instead of 64 s, and a one-process run beside it 32 s
# instead of 62 (2026-12-25). The variables are MPICH's; other MPIs ignore them.
os.environ.setdefault("MPIR_CVAR_POLLS_BEFORE_YIELD", "1")
os.environ.setdefault("MPIR_CVAR_ENABLE_HEAVY_YIELD", "1")


# The fast tier (pytest -m "not slow") is every test not marked slow. A test not marked slow whose
# setup or call (compilation included) takes longer than this is listed at the end of the run, so
# that the tier stays fast: mark it @pytest.mark.slow or make it cheaper. The list is a report, not
# a failure: a test's result must not hang on how busy the machine is. TAICHISPH_FAST_LIMIT=0
# turns the report off.
FAST_LIMIT = float(os.environ.get("TAICHISPH_FAST_LIMIT", "10"))
_over_fast_limit = []  # (test id, phase, seconds)


def pytest_runtest_logreport(report):
    """Each test's setup and call as the runner reports them (under pytest-xdist, the workers' reports
    reach the controlling process, where the summary below is written)."""
    if (FAST_LIMIT and report.when in ("setup", "call") and report.duration > FAST_LIMIT
            and "slow" not in report.keywords):
        _over_fast_limit.append((report.nodeid, report.when, report.duration))


# The longest files, longest first (their setup and calls summed, 2 cores, 2026-12-24): run first,
# so that under pytest-xdist's --dist loadfile (one file to one worker) the workers end together.
# A schedule only; a file missing here runs after them in the collection's order.
LONGEST_FILES = ["test_waves.py", "test_mpi.py", "test_second_order_waves.py", "test_static_loads.py",
                 "test_open_boundaries.py", "test_hydrostatic.py", "test_floating.py", "test_regression.py",
                 "test_absorption.py", "test_mdbc.py", "test_mesh.py", "test_dambreak.py"]


def pytest_configure(config):
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False  # xdist's own order (most tests first) would undo ours


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(LONGEST_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: each file's own order kept


def pytest_terminal_summary(terminalreporter):
    if _over_fast_limit:
        terminalreporter.section(f"fast tier: tests not marked slow that took over {FAST_LIMIT:g} s")
        for nodeid, phase, took in _over_fast_limit:
            terminalreporter.line(f"{took:6.1f} s  {phase:5s}  {nodeid}  (mark it @pytest.mark.slow or make it cheaper)")


def taichisph_cli(*args, timeout=600):
    """`python -m taichisph ARGS` in a child process (its output captured)."""
    env = dict(os.environ, TI_SKIP_VERSION_CHECK="ON")
    return subprocess.run([sys.executable, "-m", "taichisph", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def case_path(name):
    return os.path.join(CASES, name)


@pytest.fixture
def quiet(tmp_path):
    """Overrides that keep a test's run off the terminal and inside its tmp folder."""
    return {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
            "output.dir": str(tmp_path / "out")}


sys.path.insert(0, ROOT)


def validation(name, tmp_path, keep_particles=False, unjudged=(), **overrides):
    """The test tier of the validation spec `name` (taichisph/validation/specs/), run on 2 CPU
    threads under `tmp_path`, and asserted: every measure its tolerances name (but those in
    `unjudged`, which this tier's resolution leaves unjudged) was judged, and held.
    Returns the report (its `records` hold each run's case, excluded count and, with
    `keep_particles`, its particles at the start and the end, for further checks)."""
    from taichisph.validation.spec import run_spec
    from taichisph.validation.specs import SPECS

    spec = SPECS[name]
    report = run_spec(spec, "test", str(tmp_path), CASES, keep_particles=keep_particles,
                      overrides={"solver.arch": "cpu", "solver.threads": 2, **overrides})
    assert {row.key for row in report.judged} == set(spec.tolerance) - set(unjudged), "a tolerance with no measure"
    assert not report.failures, "\n".join(f"{r.measure}: error {r.error} > {r.tolerance}" for r in report.failures)
    return report


# pressure sensors on the walls of cases/still_water.yaml (the floor, a corner, both sides)
WALL_SENSORS = [{"type": "pressure", "name": "floor", "at": [0.5, 0.0], "wall_normal": [0, 1]},
                {"type": "pressure", "name": "corner", "at": [0.04, 0.0], "wall_normal": [0, 1]},
                {"type": "pressure", "name": "left", "at": [0.0, 0.1], "wall_normal": [1, 0]},
                {"type": "pressure", "name": "right", "at": [1.0, 0.25], "wall_normal": [-1, 0]},
                {"type": "pressure", "name": "high", "at": [0.0, 0.4], "wall_normal": [1, 0]}]


@pytest.fixture(scope="session")
def still_water(tmp_path_factory):
    """run(kernel, integrator, boundary) -> (case, fluid particles excluded, gauges for t >= 0.5 s):
    cases/still_water.yaml to t = 1 s, each variant run once for the whole session (test_hydrostatic.py
    and test_mdbc.py read the same runs). Under mDBC with Fourtakas' diffusion and WALL_SENSORS
    besides the probes. Not the simulation itself: the next Taichi start frees its fields."""
    import numpy as np
    import yaml

    import taichisph as ts

    runs = {}

    def run(kernel, integrator, boundary):
        if (kernel, integrator, boundary) not in runs:
            overrides = {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
                         "output.dir": str(tmp_path_factory.mktemp("still")), "time.end": 1.0,
                         "output.vtk": False, "output.hdf5": False, "output.frames": False,
                         "physics.kernel": kernel, "solver.integrator": integrator, "physics.boundary": boundary}
            if boundary == "mdbc":
                with open(case_path("still_water.yaml")) as f:
                    probes = yaml.safe_load(f)["gauges"]
                overrides.update({"physics.density_diffusion.type": "fourtakas", "gauges": probes + WALL_SENSORS})
            case = ts.load_case(case_path("still_water.yaml"), overrides=overrides)
            sim = ts.Simulation(case)
            sim.run()
            data = np.genfromtxt(f"{case.output.dir}/gauges.csv", delimiter=",", names=True)
            runs[kernel, integrator, boundary] = (case, sim.excluded, data[data["time"] >= 0.5])  # after the start-up
        return runs[kernel, integrator, boundary]

    return run


def fluid_block(quiet, box_min=(0.0, 0.0), box_max=(1.0, 1.0), physics=None, solver=None, **extra):
    """A 2D block of fluid at rest in the unit domain, no gravity, f64, dp = 0.02, no outputs:
    the set-up of the operator tests (one PI evaluation on a known field)."""
    import taichisph as ts
    from taichisph.config.case import case_from_dict

    raw = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 0.1},
           "physics": {"gravity": [0.0, 0.0], "speed_of_sound": 10.0, **(physics or {})},
           "solver": {"precision": "f64", **(solver or {})},
           "geometry": [{"fluid": {"box": {"min": list(box_min), "max": list(box_max)}}}], **extra}
    return ts.Simulation(case_from_dict(raw, quiet), outputs=False)

