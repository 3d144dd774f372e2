"""2D dam break (L = 1 m, H = 2L) against Martin & Moyce (1952), n^2 = 2.

Reference: the tabulated surge front Z = x/L against T = t sqrt(2g/L) (taichisph/data). The
experiment's gate takes a moment to lift, so a simulation that starts from a column at rest leads it
by up to dT = 0.2 (taichisph/data/README.md); the comparison takes the best shift in [0, 0.2].
Tolerance 5 % on Z over 1 <= T <= 3: the spread of the experimental references themselves (the two
column sizes of Martin & Moyce differ by about 5 %, two digitisations of Koshizuka & Oka by 8 % at
T = 3). At this coarse resolution (L/25) the model is within 3 %.
"""
import math

import numpy as np
import pytest
import yaml

import taichisph as ts
from taichisph.config.case import case_from_dict
from taichisph.validation.references import front_error, read_csv
from conftest import case_path

G = 9.81
T_END = 3.05  # on the Martin & Moyce axis


def dam_break_without_obstacle(quiet, **overrides):
    raw = yaml.safe_load(open(case_path("dambreak2d.yaml")))
    raw["geometry"] = [g for g in raw["geometry"] if g.get("name") != "obstacle"]
    raw["gauges"] = [{"type": "front", "name": "front"}, {"type": "height", "name": "H0", "at": [0.1]}]
    settings = {"dp": 0.04, "time.gauge_every": 0.005, "time.output_every": 1.0,
                "output.vtk": False, "output.hdf5": False, "output.frames": False}
    settings.update(quiet)
    settings.update(overrides)
    return case_from_dict(raw, settings)


def gauge_table(case):
    return np.genfromtxt(f"{case.output.dir}/gauges.csv", delimiter=",", names=True)


@pytest.fixture(scope="module", params=["symplectic", "verlet"])
def dam_break(request, tmp_path_factory):
    quiet = {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
             "output.dir": str(tmp_path_factory.mktemp(request.param))}
    case = dam_break_without_obstacle(quiet, **{"solver.integrator": request.param})
    sim = ts.Simulation(case)
    start = sim.particles()
    sim.run(until=T_END / math.sqrt(2 * G))
    return case, sim, start


@pytest.mark.slow
def test_surge_front_follows_martin_and_moyce(dam_break):
    case, sim, _ = dam_break
    data = gauge_table(case)
    error, _ = front_error(data["time"], data["front"])
    assert error < 0.05


@pytest.mark.slow
def test_no_particle_is_lost_and_the_water_keeps_its_volume(dam_break):
    """Every particle is still there, once, and none was excluded; the water's volume, the sum of
    m/rho over the fluid, stays within 1 % (weakly compressible, coefsound 20: Mach about 0.05,
    density variations about 0.25 %); the walls do not move."""
    case, sim, start = dam_break
    end = sim.particles()
    assert sim.excluded == 0
    np.testing.assert_array_equal(end["id"], start["id"])  # both ordered by id: none lost or repeated
    fluid0, fluid1 = start["kind"] == 0, end["kind"] == 0
    np.testing.assert_array_equal(fluid0, fluid1)  # no particle changed kind
    volume = lambda p, f: (p["mass"][f] / p["rho"][f]).sum()  # noqa: E731
    assert volume(end, fluid1) == pytest.approx(volume(start, fluid0), rel=0.01)
    assert volume(start, fluid0) == pytest.approx(1.0 * 2.0, rel=0.01)  # the 1 m x 2 m column
    np.testing.assert_array_equal(end["pos"][~fluid1], start["pos"][~fluid0])


@pytest.mark.slow
def test_residual_column_height_falls(dam_break):
    """The column height at the back wall falls with time, as in Martin & Moyce's Table 6 (the
    residual height H = eta/(2L) against tau = t sqrt(g/L)); within 10 % up to tau = 1.5."""
    case, _, _ = dam_break
    data = gauge_table(case)
    tau = data["time"] * math.sqrt(G / 1.0)
    ref = read_csv("mm1952_n2eq2_height_table.csv")
    sel = ref["tau"] <= 1.5
    sim_h = np.interp(ref["tau"][sel], tau, data["H0"]) / 2.0
    np.testing.assert_allclose(sim_h, ref["Hs"][sel], rtol=0.10)


@pytest.mark.slow
def test_repeat_runs_give_identical_bits(quiet):
    """Same case and arch: bit-identical particles, whatever the output frequency and, on the CPU,
    the thread count (every sum runs in the sorted order; the reductions are maxima)."""
    runs = []
    for every, threads in ((0.004, 2), (1.0, 1)):
        case = dam_break_without_obstacle(quiet, **{"time.gauge_every": every, "time.output_every": every,
                                                    "solver.threads": threads})
        sim = ts.Simulation(case)
        sim.run(until=0.03)
        runs.append((sim.steps, sim.particles()))
    (steps_a, a), (steps_b, b) = runs
    assert steps_a == steps_b
    for key in ("pos", "vel", "rho", "id"):
        np.testing.assert_array_equal(a[key], b[key])
