"""This process's particles and state: every particle in one process, or over several ranks this
rank's box of them, built without holding the others (parallel/build.py, parallel/plan.py)."""
import numpy as np

from ..geometry.buffers import flow_axis, zone_body, zone_thickness
from ..geometry.particles import build_particles
from ..geometry.roles import moves
from ..parallel.build import BuildSummary, Census
from ..parallel.plan import check_solver, grid_of, plan_boxes
from ..sph.open_boundary import planned_capacity
from ..sph.params import grid_bounds
from ..sph.state import ParticleState
from ..sph.viscosity import MODELS as VISCOSITY_MODELS


def partition(comm, case, params, real):
    """(this process's ParticleState, the box plan or None, the build's summary, the cell grid
    (lo, cells per axis, cell sizes)): every particle in one process; over several ranks, this
    rank's box of them (with room for migrants and ghosts), built without holding the others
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
    census, grid, plan = box_plan(case, params, comm.Get_size())
    particles, ids = census.share(plan, comm.Get_rank())
    state = ParticleState(particles, real, capacity=plan.capacity, ids=ids, roles=True, **options)
    return state, plan, census.summary, grid


def box_plan(case, params, ranks):
    """(the census of every initial particle, the cell grid, the box plan) of `case` cut for
    `ranks` ranks, as a run on that many ranks cuts it at its start (`taichisph check --ranks`
    prints it); CaseError naming the key where it cannot be cut."""
    check_solver(case)
    grid, key = grid_of(case, ranks, params.h)
    census = Census(case, [a for a, parts in enumerate(grid) if parts > 1])
    summary, walls = census.summary, census.wall_offsets
    cells = grid_bounds(case, summary.lo, summary.hi, params.cell_size)
    mirrors = 0.0 if walls is None else float(np.linalg.norm(walls, axis=1).max(initial=0.0))
    buffers = {}  # a buffer's mirror images lie along its flow, 2 thicknesses away at most
    for zone in case.open_boundaries:
        axis = flow_axis(zone)[0]
        buffers[axis] = max(buffers.get(axis, 0.0), 2 * zone_thickness(zone))
    plan = plan_boxes(case, params.h, grid, key, census.coords, census.fluid, *cells, mirror_reach=mirrors,
                      flow_reach=buffers)
    return census, cells, plan
