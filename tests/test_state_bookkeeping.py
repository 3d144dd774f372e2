"""The particle bookkeeping that no physics test would notice when broken: fields added to the
state after the first sort, the dtypes of carried fields, a checkpoint split over ranks, and
outputs started by a run() that follows advance()."""
import os

import numpy as np
import pytest
import taichi as ti

import taichisph as ts
from conftest import case_path


def moving_dam_break(quiet, **overrides):
    """A coarse 2D dam break (about 500 particles) whose particles change cells within a few steps."""
    settings = {"dp": 0.08, "time.end": 0.2, **quiet, **overrides}
    return ts.Simulation(ts.load_case(case_path("dambreak2d.yaml"), settings), outputs=False)


def test_a_field_carried_after_the_first_sort_moves_with_its_particles(quiet):
    """A per-particle field added once the sort kernel has run (as a body's normals or ids will
    be) must be reordered with the particles: it holds each particle's id, so it must keep
    matching `pid` slot for slot."""
    sim = moving_dam_break(quiet)
    state = sim.solver.state
    tag = ti.field(ti.i32, state.capacity)
    tag.from_numpy(state.pid.to_numpy())
    state.add_carried(tag=tag)
    before = state.pid.to_numpy()[: state.counts()[0]].copy()
    sim.advance(40)
    n_live = state.counts()[0]
    after = state.pid.to_numpy()[:n_live]
    assert np.any(after != before[:n_live]), "no particle changed slot: the test proves nothing"
    np.testing.assert_array_equal(tag.to_numpy()[:n_live], after)


def test_carried_fields_keep_their_own_dtype(quiet):
    """A checkpoint round trip of an f64 field in an f32 run and of an i64 field: values that an
    int32 or float32 cannot hold come back exactly."""
    sim = moving_dam_break(quiet)
    state = sim.solver.state
    n_live = state.counts()[0]
    wide = ti.field(ti.f64, state.capacity)
    big = ti.field(ti.i64, state.capacity)
    state.add_carried(wide=wide, big=big)
    values = 1.0 / 3.0 + np.arange(n_live)
    large = 2 ** 40 + np.arange(n_live, dtype=np.int64)
    saved = state.save()
    saved["wide"], saved["big"] = values, large
    state.load(saved)
    np.testing.assert_array_equal(wide.to_numpy()[:n_live], values)
    np.testing.assert_array_equal(big.to_numpy()[:n_live], large)


def test_run_after_advance_starts_every_output(quiet):
    """`advance(n)` then `run()`: the run still creates the HDF5 parts, the frames and the gauge
    table (with its header) from where the steps left off."""
    case = ts.load_case(case_path("dambreak2d.yaml"),
                        {"dp": 0.08, "time.end": 0.02, "time.output_every": 0.01, "output.frame_width": 200,
                         **quiet})
    sim = ts.Simulation(case)
    sim.advance(3)
    started = sim.time
    sim.run()
    out = case.output.dir
    assert os.listdir(os.path.join(out, "frames"))
    assert os.listdir(os.path.join(out, f"{case.name}_h5"))
    with open(os.path.join(out, "gauges.csv")) as f:
        header, first = f.readline(), f.readline()
    assert header.startswith("time,") and 0 < started < 0.01
    assert float(first.split(",")[0]) == pytest.approx(started)
