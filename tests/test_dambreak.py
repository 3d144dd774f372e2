"""2D dam break (L = 1 m, H = 2L) against Martin & Moyce (1952), n^2 = 2: the surge front and the
residual column height as the validation spec measures them (taichisph/validation/specs/dambreaks.py,
where its tolerances are argued), and what a dam break must keep: its particles, its water's
volume, its bits from one run to the next.
"""
import numpy as np
import pytest
import yaml

import taichisph as ts
from taichisph.config.case import case_from_dict
from taichisph.validation.specs.dambreaks import without_obstacle
from conftest import case_path, validation


def dam_break_without_obstacle(quiet, **overrides):
    raw = without_obstacle(yaml.safe_load(open(case_path("dambreak2d.yaml"))))
    settings = {"dp": 0.04, "time.gauge_every": 0.005, "time.output_every": 1.0,
                "output.vtk": False, "output.hdf5": False, "output.frames": False}
    settings.update(quiet)
    settings.update(overrides)
    return case_from_dict(raw, settings)


@pytest.fixture(scope="module")
def dam_break(tmp_path_factory):
    """The validation spec's test tier (taichisph/validation/specs/dambreaks.py): the dam break
    without its obstacle at L/25, under the symplectic and the Verlet integrator, its front and
    residual height against Martin & Moyce (5 % and 10 %), each run's particles kept."""
    return validation("dambreak2d", tmp_path_factory.mktemp("dambreak2d"), keep_particles=True, **{"time.output_every": 1.0})


@pytest.mark.slow
def test_surge_front_and_residual_height_follow_martin_and_moyce(dam_break):
    assert [r.run.folder for r in dam_break.records] == ["symplectic", "verlet"]
    assert {r.key for r in dam_break.judged} == {"front", "height"}  # and each held (conftest.validation)


@pytest.mark.slow
def test_no_particle_is_lost_and_the_water_keeps_its_volume(dam_break):
    """Every particle is still there, once, and none was excluded; the water's volume, the sum of
    m/rho over the fluid, stays within 1 % (weakly compressible, coefsound 20: Mach about 0.05,
    density variations about 0.25 %); the walls do not move."""
    for record in dam_break.records:
        start, end = record.start, record.end
        assert record.excluded == 0
        np.testing.assert_array_equal(end["id"], start["id"])  # both ordered by id: none lost or repeated
        fluid0, fluid1 = start["kind"] == 0, end["kind"] == 0
        np.testing.assert_array_equal(fluid0, fluid1)  # no particle changed kind
        volume = lambda p, f: (p["mass"][f] / p["rho"][f]).sum()  # noqa: E731
        assert volume(end, fluid1) == pytest.approx(volume(start, fluid0), rel=0.01)
        assert volume(start, fluid0) == pytest.approx(1.0 * 2.0, rel=0.01)  # the 1 m x 2 m column
        np.testing.assert_array_equal(end["pos"][~fluid1], start["pos"][~fluid0])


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
