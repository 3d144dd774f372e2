"""Multi-process runs (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5): the
domain cut into slabs, one per MPI rank.

slabs.py decides where the faces go (pure numpy); build.py makes a rank's share of the initial
particles; comm.py finds out whether this process is one of several MPI ranks; domain.py moves
particles between ranks (migration, halos) and reduces over them; local.py is the same interface
for a single process, which never imports mpi4py.
"""


def partition(comm, case, params, real):
    """(this process's ParticleState, the slab plan or None, the build's summary, the cell grid
    (lo, cells per axis, cell sizes)): every particle in one process; over several ranks, this
    rank's slab of them (with room for migrants and ghosts), built without holding the others
    (build.py)."""
    import numpy as np

    from ..bodies.report import moves
    from ..geometry.particles import build_particles
    from ..sph.params import grid_bounds
    from ..sph.state import ParticleState
    from .build import BuildSummary, Census

    shifting = params.shift_coef != 0
    options = dict(shifting=shifting, layout=case.solver.layout,
                   reference=any(moves(b) for b in case.geometry), slip=params.wall_velocity != "body",
                   sps=params.viscosity == "laminar_sps")
    if comm is None:
        particles = build_particles(case)
        summary = BuildSummary.of(case, particles)
        grid = grid_bounds(case, summary.lo, summary.hi, params.cell_size)
        return ParticleState(particles, real, **options), None, summary, grid
    from .slabs import plan_slabs, slab_axis

    census = Census(case, slab_axis(case))
    summary, walls = census.summary, census.wall_offsets
    grid = grid_bounds(case, summary.lo, summary.hi, params.cell_size)
    mirrors = 0.0 if walls is None else float(np.linalg.norm(walls, axis=1).max(initial=0.0))
    plan = plan_slabs(case, params.h, comm.Get_size(), census.axis, census.coords, census.fluid, *grid,
                      mirror_reach=mirrors)
    particles, ids = census.share(lambda coords: plan.owns_coords(coords, comm.Get_rank()))
    state = ParticleState(particles, real, capacity=plan.capacity, ids=ids, roles=True, **options)
    return state, plan, summary, grid


def make_domain(comm, plan, case, state, grid, forces, verlet, integrator):
    """The domain object of this process: LocalDomain alone, SlabDomain as one of several ranks."""
    if comm is None:
        from .local import LocalDomain

        return LocalDomain(state, grid, forces, verlet, integrator)
    from .domain import SlabDomain

    return SlabDomain(comm, state, grid, forces, plan, case.parallel.balance, case.parallel.balance_every,
                      integrator)
