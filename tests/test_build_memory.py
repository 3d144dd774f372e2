"""Building a case holds one copy of its particles (#17: 30 million particles in 24 GB): the
tank's walls are made without the lattice of the box around them, the particle arrays are joined
without a second copy, and filling the fields keeps no host copy alive. numpy's allocations are
traced (tracemalloc sees them); the fields themselves live in Taichi's memory."""
import tracemalloc

import numpy as np
import pytest

import taichisph as ts
from taichisph.geometry.particles import build_particles
from taichisph.geometry.shapes import TankShape

from conftest import case_path


def traced(work):
    """(result, peak bytes of numpy allocations during `work`, bytes still held after it)."""
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        result = work()
        held, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return result, peak - before, held - before


def particle_bytes(p):
    return sum(a.nbytes for a in (p.pos, p.vel, p.rho, p.mass, p.kind, p.body))


def test_a_tanks_walls_are_built_without_the_box_around_them():
    """Two layers around a 3D box of 120 x 60 x 80 dp: the walls are some 40,000 points, the box
    around them 640,000. The build may hold the walls twice (the planes, then joined) and the
    lattice of one plane, not the box's."""
    walls, peak, _ = traced(lambda: TankShape([0, 0, 0], [1.2, 0.6, 0.8], ["zmax"], 2).boundary_points(0.01))
    assert len(walls) > 30_000
    assert peak < 2.5 * walls.nbytes, peak / walls.nbytes


def test_building_a_case_holds_one_copy_of_its_particles():
    """The 3D dam break at dp 0.02 (about 33,000 particles): what the build allocates at its
    peak is within half as much again of the particles it returns."""
    case = ts.load_case(case_path("dambreak3d.yaml"), {"dp": 0.02})
    particles, peak, _ = traced(lambda: build_particles(case))
    assert particles.n > 30_000
    assert peak < 1.5 * particle_bytes(particles), peak / particle_bytes(particles)


@pytest.mark.parametrize("precision", ["f32", "f64"])
def test_filling_the_fields_keeps_no_copy_of_the_particles(precision, monkeypatch):
    """ParticleState from the particles, in blocks of 4,096 particles: what stays allocated on the
    host side afterwards (Taichi keeps the arguments of the call that compiled a kernel, and
    compiling leaves its own objects) does not grow with the particle count: from 13,436 to
    63,680 particles by less than a block. And the fields hold the particles, fluid first."""
    from taichisph.driver import backend
    from taichisph.sph import state as state_module

    monkeypatch.setattr(state_module, "FILL_ROWS", 4096)
    held = []
    for dp in (0.03, 0.015):
        particles = build_particles(ts.load_case(case_path("dambreak3d.yaml"), {"dp": dp}))
        real = backend.init("cpu", 1, precision)[1]
        state, _, kept = traced(lambda: state_module.ParticleState(particles, real))
        held.append(kept)
    assert particles.n > 12 * 4096
    block = 4096 * (particles.pos.shape[1] * 8 + 8)  # one block of f64 positions and ids
    assert held[1] - held[0] < block, (held[1] - held[0]) / block
    order = np.argsort(particles.kind, kind="stable")
    np.testing.assert_array_equal(state.pos.to_numpy()[:particles.n], particles.pos[order].astype(state.np_real))
    np.testing.assert_array_equal(state.pid.to_numpy()[:particles.n], order)
