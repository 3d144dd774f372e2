"""This process's particles and state: every particle in one process, or over several ranks this
rank's slab of them, built without holding the others (parallel/build.py, parallel/slabs.py)."""
import numpy as np

from ..geometry.buffers import flow_axis, zone_body, zone_thickness
from ..geometry.particles import build_particles
from ..geometry.roles import moves
from ..parallel.build import BuildSummary, Census
from ..parallel.slabs import plan_slabs, slab_axis
from ..sph.open_boundary import planned_capacity
from ..sph.params import grid_bounds
from ..sph.state import ParticleState
from ..sph.viscosity import MODELS as VISCOSITY_MODELS


def partition(comm, case, params, real):
    """(this process's ParticleState, the slab plan or None, the build's summary, the cell grid
    (lo, cells per axis, cell sizes)): every particle in one process; over several ranks, this
    rank's slab of them (with room for migrants and ghosts), built without holding the others
    (parallel/build.py)."""
    shifting = params.shift_coef != 0
    options = dict(shifting=shifting, layout=case.solver.layout,
                   reference=any(moves(b) for b in case.geometry), slip=params.wall_velocity != "body",
                   fields=VISCOSITY_MODELS[params.viscosity].fields(case.dim),
                   zone_bodies=zone_body(case, 0) if case.open_boundaries else None)
    if comm is None:
        particles = build_particles(case)
        summary = BuildSummary.of(case, particles)
        grid = grid_bounds(case, summary.lo, summary.hi, params.cell_size)
        capacity = planned_capacity(case, particles.n, particles.n_fluid)
        return ParticleState(particles, real, capacity=capacity, **options), None, summary, grid
    census, grid, plan = slab_plan(case, params, comm.Get_size())
    particles, ids = census.share(lambda coords: plan.owns_coords(coords, comm.Get_rank()))
    state = ParticleState(particles, real, capacity=plan.capacity, ids=ids, roles=True, **options)
    return state, plan, census.summary, grid


def slab_plan(case, params, ranks):
    """(the census of every initial particle, the cell grid, the slab plan) of `case` cut for
    `ranks` ranks, as a run on that many ranks cuts it at its start (`taichisph check --ranks`
    prints it); CaseError naming the key where it cannot be cut."""
    census = Census(case, slab_axis(case))
    summary, walls = census.summary, census.wall_offsets
    grid = grid_bounds(case, summary.lo, summary.hi, params.cell_size)
    mirrors = 0.0 if walls is None else float(np.linalg.norm(walls, axis=1).max(initial=0.0))
    mirrors = max([mirrors] + [2 * zone_thickness(z) for z in case.open_boundaries  # a buffer's mirror images,
                               if flow_axis(z)[0] == census.axis])                  # along its flow
    plan = plan_slabs(case, params.h, ranks, census.axis, census.coords, census.fluid, *grid, mirror_reach=mirrors)
    return census, grid, plan
