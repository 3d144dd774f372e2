"""Steps stay on the device: Simulation.advance(n) reads and writes the Taichi fields from the host
the same number of times whatever n is (the clock once at the end, sph/integrate.py), so a GPU run
is not held up by a round trip per step; and a gauge time reads back what the gauges need, not the
particles."""
import pytest
from taichi.lang.field import Field, ScalarField
from taichi.lang.matrix import MatrixField

import taichisph as ts
from conftest import case_path

TRANSFERS = ("to_numpy", "from_numpy", "__getitem__", "__setitem__")


@pytest.fixture
def transfers(monkeypatch):
    """A counter of host reads and writes through Taichi's field API (numpy copies, element access)."""
    count = {"calls": 0, "elements": 0}  # calls, and the numbers they returned
    for cls in (Field, ScalarField, MatrixField):
        for name in TRANSFERS:
            if name in cls.__dict__:
                original = cls.__dict__[name]

                def counted(*args, _original=original, **kwargs):
                    count["calls"] += 1
                    result = _original(*args, **kwargs)
                    count["elements"] += getattr(result, "size", 1)
                    return result

                monkeypatch.setattr(cls, name, counted)
    return count


@pytest.mark.slow
def test_advance_makes_as_many_host_transfers_for_100_steps_as_for_10(quiet, transfers):
    """Under mDBC, whose walls' update adds a pass a step (sph/boundary/mdbc.py): DBC's steps are a subset."""
    case = ts.load_case(case_path("dambreak2d.yaml"), {**quiet, "dp": 0.04, "physics.boundary": "mdbc"})
    sim = ts.Simulation(case, outputs=False)
    sim.advance(2)  # the kernels compile (their first launches may read constants)
    calls = {}
    for steps in (10, 100):
        transfers["calls"] = 0
        sim.advance(steps)
        calls[steps] = transfers["calls"]
    assert calls[10] == calls[100]
    assert 0 < calls[10] <= 5  # the clock, the time step and the failure flag


@pytest.mark.slow
def test_a_gauge_time_reads_back_as_much_whatever_the_particle_count(quiet, transfers):
    """cases/dambreak2d.yaml's gauges (front, wall pressure, height, force on the obstacle) at
    dp 0.04, with the column as it is and twice as long (twice the water, more wall): as many
    numbers come back to the host either way (the probes' sums at their points, some 16 for each
    of the height gauge's 300 points; a few per body), none per particle."""
    elements = {}
    for length in (1.0, 2.0):
        case = ts.load_case(case_path("dambreak2d.yaml"),
                            {**quiet, "dp": 0.04, "geometry.0.fluid.box.max": [length, 2]})
        sim = ts.Simulation(case, outputs=False)
        sim.advance(2)
        sim.solver.update_neighbours(step=False)
        sim.gauge_values()  # compiles the gauges' kernels
        transfers["elements"] = 0
        sim.gauge_values()
        elements[length] = (transfers["elements"], sim.solver.n_initial)
    assert elements[2.0][1] > 1.3 * elements[1.0][1]
    assert 0 < elements[1.0][0] == elements[2.0][0]
