"""Bad cases fail in the loader, before any kernel runs, naming key path, value and expectation."""
import copy
import json
import os
import pathlib
import subprocess
import sys

import pytest
import yaml

from taichisph.config.case import CaseError, case_from_dict, load_case
from conftest import CASES, case_path

BASE = yaml.safe_load(open(case_path("dambreak2d.yaml")))


def broken(**changes):
    raw = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        node = raw
        keys = dotted.split("/")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if isinstance(node, list):
            node[int(last)] = value
        elif value is KeyError:
            del node[last]
        else:
            node[last] = value
    return raw


@pytest.mark.parametrize("changes, path, expected", [
    ({"physics/viscosty": {"alpha": 0.1}}, "physics.viscosty", "no such key"),
    ({"dp": -0.01}, "dp", "a number > 0"),
    ({"dp": "fine"}, "dp", "a number > 0"),
    ({"dim": 4}, "dim", "2 or 3"),
    ({"physics/gravity": [0, -9.81, 0]}, "physics.gravity", "a list of 2 finite numbers"),
    ({"physics/kernel": "gaussian"}, "physics.kernel", "one of 'wendland', 'cubic'"),
    ({"solver/cfl": 2.0}, "solver.cfl", "<= 1"),
    ({"solver/threads": 1.5}, "solver.threads", "an integer"),
    ({"time/end": KeyError}, "time.end", "required"),
    ({"domain/max": [4.0, -1.0]}, "domain.max", "max > min"),
    ({"geometry/0": {"fluid": {"box": {"min": [0, 0], "max": [5, 2]}}}}, "geometry[0].fluid.box",
     "inside the domain"),
    ({"geometry/0": {"fluid": {"sphere": {}}}}, "geometry[0].fluid", "exactly one of box"),
    ({"geometry/2": {"boundary": {"box": {"min": [4.5, 0], "max": [4.7, 0.2]}}, "name": "obstacle"}},
     "geometry[2].boundary.box",
     "a box that reaches into the domain"),
    ({"geometry/0": {"fluid": {"box": {"min": [0, 0], "max": [1, 2]}},
                     "boundary": {"box": {"min": [0, 0], "max": [1, 2]}}}}, "geometry[0]",
     "exactly one of the keys"),
    ({"gauges/3": {"type": "force", "name": "F", "body": "wall"}}, "gauges[3].body",
     "the name of a boundary or floating body"),
    ({"gauges/1": {"type": "pressure", "name": "P1", "at": [1.0]}}, "gauges[1].at", "a list of 2"),
    ({"gauges/1": {"type": "pressure", "name": "front"}}, "gauges[1].name", "not used before"),
    ({"gauges/2/wall_normal": [-1, 0]}, "gauges[2].wall_normal", "no 'wall_normal' for a height gauge"),
    ({"gauges/1/wall_normal": [0, 0]}, "gauges[1].wall_normal", "a non-zero vector"),
    ({"gauges/1/wall_normal": [-1]}, "gauges[1].wall_normal", "a list of 2"),
    ({"output/vtk": "yes"}, "output.vtk", "true or false"),
    ({"physics/rho0": float("nan")}, "physics.rho0", "finite"),
    ({"physics/wall_velocity": "no_slip"}, "physics.wall_velocity", "body unless physics.boundary is mdbc"),
    ({"physics/wall_velocity": "slip"}, "physics.wall_velocity", "one of 'body', 'no_slip', 'free_slip'"),
    ({"physics/boundary": "mdbc", "geometry/1/boundary/layers": 2}, "geometry[1].boundary.layers",
     "at least 3 under physics.boundary mdbc: a wall must cover the kernel's support 2h"),
])
def test_bad_case_names_key_value_and_expectation(changes, path, expected):
    with pytest.raises(CaseError) as err:
        case_from_dict(broken(**changes))
    message = str(err.value)
    assert f"'{path}'" in message
    assert expected in message
    assert err.value.path == path


def test_overrides_take_dotted_keys_and_list_indices():
    case = load_case(case_path("dambreak2d.yaml"),
                     overrides={"dp": 0.04, "time.end": 0.5, "geometry.2.name": "block",
                                "gauges.3.body": "block"})
    assert case.dp == 0.04 and case.time.end == 0.5
    assert case.geometry[2].name == "block"
    with pytest.raises(CaseError, match="'geometry.9'"):
        load_case(case_path("dambreak2d.yaml"), overrides={"geometry.9.name": "x"})
    # an index as the errors write it, geometry[2].name
    bracketed = load_case(case_path("dambreak2d.yaml"), overrides={"geometry[2].name": "block", "gauges[3].body": "block"})
    assert bracketed.geometry[2].name == "block" and bracketed.gauges[3].body == "block"


def test_a_case_loads_from_a_pathlib_path_as_from_a_string():
    """run.json records the case's source: a Path given to the Python API is kept as its string."""
    case = load_case(pathlib.Path(case_path("dambreak2d.yaml")))
    assert case.source == str(case_path("dambreak2d.yaml"))
    json.dumps({"source": case.source})


def test_defaults_fill_in():
    raw = {"dim": 2, "dp": 0.05, "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 0.1},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [0.5, 0.5]}}}]}
    case = case_from_dict(raw)
    assert case.physics.kernel == "wendland" and case.solver.integrator == "symplectic"
    assert case.physics.gravity == [0.0, -9.81]
    assert case.time.output_every == pytest.approx(0.002)


def test_zero_gravity_needs_a_speed_of_sound():
    with pytest.raises(CaseError, match="'physics.speed_of_sound'"):
        case_from_dict(broken(**{"physics/gravity": [0, 0]}))


def test_cli_reports_a_bad_case_without_starting_a_run(tmp_path):
    bad = tmp_path / "bad.yaml"
    raw = broken(**{"solver/integrator": "leapfrog"})
    raw["output"]["dir"] = str(tmp_path / "out")
    bad.write_text(yaml.safe_dump(raw))
    run = subprocess.run([sys.executable, "-m", "taichisph", "run", str(bad)], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 2
    assert "'solver.integrator'" in run.stderr and "'leapfrog'" in run.stderr
    assert not (tmp_path / "out").exists()
    missing = subprocess.run([sys.executable, "-m", "taichisph", "check", str(tmp_path / "none.yaml")],
                             capture_output=True, text=True, timeout=120)
    assert missing.returncode == 2 and "case file not found" in missing.stderr


def test_command_line_overrides_read_yaml_values():
    from taichisph.config.case import parse_override

    assert parse_override("dp=1e-3") == ("dp", 0.001)  # YAML 1.1 alone would give the text '1e-3'
    assert parse_override("output.vtk=false") == ("output.vtk", False)
    assert parse_override("physics.gravity=[0, -9.81]") == ("physics.gravity", [0, -9.81])
    assert parse_override("name=run 2") == ("name", "run 2")


@pytest.mark.parametrize("name", sorted(p for p in os.listdir(CASES) if p.endswith(".yaml")))
def test_every_bundled_case_is_valid(name):
    """A case we ship loads and makes its particles (no kernel is compiled)."""
    from taichisph.geometry.particles import build_particles

    case = load_case(os.path.join(CASES, name))
    particles = build_particles(case)
    assert particles.n_fluid > 0 and particles.n > particles.n_fluid
