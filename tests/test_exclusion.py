"""Bad particles are excluded and counted, never kept silently; a run that cannot go on stops."""
import subprocess
import sys

import numpy as np
import pytest
import yaml

import taichisph as ts
from taichisph.config.case import case_from_dict
from taichisph.output import checkpoint


def tank_case():
    """A 2D water column in an open tank: 1 m square, dp = 0.05 m."""
    return {"name": "tank", "output": {"frames": False}, "dim": 2, "dp": 0.05,
            "domain": {"min": [0, 0], "max": [1, 1]}, "time": {"end": 0.05},
            "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [0.5, 0.5]}}},
                         {"boundary": {"tank": {"min": [0, 0], "max": [1, 1]}, "open": "top"}}]}


def small_tank(quiet, outputs=False, **overrides):
    return ts.Simulation(case_from_dict(tank_case(), {**quiet, **overrides}), outputs=outputs)


@pytest.mark.parametrize("precision", ["f32", "f64"])
def test_particles_leaving_the_domain_or_going_nan_are_excluded(quiet, precision):
    sim = small_tank(quiet, **{"solver.dt": 1e-4, "solver.precision": precision})
    pos, vel = sim.solver.state.pos.to_numpy(), sim.solver.state.vel.to_numpy()
    # three particles set apart, out of reach of the rest (a bad particle spoils its neighbours)
    pos[0] = [0.75, 1.05]           # above the domain
    pos[1], vel[1] = [0.75, 0.90], [np.nan, 0.0]     # not finite
    pos[2], vel[2] = [0.75, 0.70], [2000.0, 0.0]     # 0.2 m in one step: more than 0.9 of a cell
    pos[3] = [1.01, 0.9]  # outside the domain by less than dp/2, before the right wall's first row: kept
    sim.solver.state.pos.from_numpy(pos.astype(sim.solver.state.np_real))
    sim.solver.state.vel.from_numpy(vel.astype(sim.solver.state.np_real))
    ids = sim.solver.state.pid.to_numpy()[:4]
    n_fluid = sim.solver.state.counts()[1]
    sim.step()
    sim.step()
    p = sim.particles()
    assert sim.excluded == 3
    assert not np.isin(ids[:3], p["id"]).any() and ids[3] in p["id"]
    assert np.count_nonzero(p["kind"] == 0) == n_fluid - 3
    assert np.all(np.isfinite(p["pos"]))


def test_time_step_collapse_stops_the_run(quiet):
    sim = small_tank(quiet)
    vel = sim.solver.state.vel.to_numpy()
    vel[:] = 0.0
    vel[5] = [0.0, 1e6]  # a speed no CFL step can follow: dt falls below 0.05 h / c0
    sim.solver.state.vel.from_numpy(vel.astype(sim.solver.state.np_real))
    with pytest.raises(ts.UnstableRun, match=r"dt_min .* at t = 0 s, step 0; largest acceleration at particle id"):
        sim.step()


def test_lost_boundary_particle_stops_the_run(quiet):
    sim = small_tank(quiet)
    n_live, n_fluid = sim.solver.state.counts()
    rho = sim.solver.state.rho.to_numpy()
    rho[n_fluid] = np.nan
    sim.solver.state.rho.from_numpy(rho.astype(sim.solver.state.np_real))
    with pytest.raises(ts.UnstableRun, match=r"boundary particle density .* at t = .* step .* id"):
        sim.run(until=0.001)


def test_too_large_a_time_step_stops_with_a_diagnosis_and_leaves_state(quiet, tmp_path):
    """A fixed dt 20 times the CFL step: the run stops, says what, when and where, and leaves a
    final output and a checkpoint to look at."""
    sim = small_tank({**quiet, "output.dir": str(tmp_path / "out")}, outputs=True, **{"solver.dt": 2e-3})
    with pytest.raises(ts.UnstableRun, match=r"at t = .* s, step \d+") as err:
        sim.run(until=0.5)
    assert sim.time < 0.5
    assert checkpoint.candidates(str(tmp_path / "out"))
    assert sim.output_times[-1] == sim.time
    log = (tmp_path / "out" / "run.log").read_text()
    assert "unstable" in log and str(err.value) in log


@pytest.mark.slow
def test_cli_says_once_why_a_run_is_unstable(tmp_path):
    """`taichisph run` on a case whose fixed dt is 20 times the CFL step: exit code 3, the reason
    on the console once (and in run.log)."""
    raw = tank_case()
    raw.update(output={"frames": False, "dir": str(tmp_path / "out")}, time={"end": 0.5}, solver={"dt": 2e-3})
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(raw))
    run = subprocess.run([sys.executable, "-m", "taichisph", "run", str(path), "--arch", "cpu", "--threads", "1"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 3, run.stderr
    assert run.stderr.count("unstable: ") == 1 and "step" in run.stderr
    assert "unstable: " in (tmp_path / "out" / "run.log").read_text()
