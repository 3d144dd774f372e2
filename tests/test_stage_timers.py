"""Stage timers: every step timed on the CPU; on CUDA only every n-th step waits for the device,
and the totals are those steps' times scaled to all steps (no host round trip on the others)."""
import itertools
import time

import pytest

from taichisph.driver.timers import StageTimers


@pytest.fixture
def ticking_clock(monkeypatch):
    """perf_counter advancing by 1 s per reading: a stage read twice lasts 1 s."""
    ticks = itertools.count()
    monkeypatch.setattr(time, "perf_counter", lambda: float(next(ticks)))


def run_steps(timers, steps):
    """What Simulation._advance does: NL, then SU with PI nested in it; then one output."""
    for _ in range(steps):
        timers.begin_step()
        with timers("NL"):
            pass
        with timers("SU"):
            with timers("PI"):
                pass
    with timers("output"):
        pass


def test_every_step_is_timed_when_sampling_every_step(ticking_clock):
    syncs = []
    timers = StageTimers(lambda: syncs.append(1))
    run_steps(timers, 6)
    assert len(syncs) == 6 * 3 + 1  # each stage's end, no wait at a step's start
    # NL: 1 s a step; PI: 1 s; SU: its 3 s (two readings of its own, two of PI's) less PI's
    assert timers.totals() == {"NL": 6.0, "PI": 6.0, "SU": 12.0, "output": 1.0}
    assert timers.report(10).endswith(f"{6 * 10 / 24.0:,.0f} particle-steps/s")


def test_sampled_steps_wait_and_scale(ticking_clock):
    syncs = []
    timers = StageTimers(lambda: syncs.append(1), sample_every=3)
    run_steps(timers, 6)
    assert (timers.steps, timers.timed_steps) == (6, 2)  # steps 0 and 3
    assert len(syncs) == 2 * (1 + 3) + 1  # per timed step: its start and 3 stage ends; the output
    assert timers.seconds == {"NL": 2.0, "PI": 2.0, "SU": 4.0, "output": 1.0}
    assert timers.totals() == {"NL": 6.0, "PI": 6.0, "SU": 12.0, "output": 1.0}
    assert "timed on one step in 3" in timers.report(1)
    timers.reset()
    assert timers.totals() == {"NL": 0.0, "PI": 0.0, "SU": 0.0, "output": 0.0} and timers.steps == 0
