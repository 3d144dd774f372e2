"""Multi-process runs (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5): the
domain cut into slabs, one per MPI rank.

slabs.py decides where the faces go (pure numpy); comm.py finds out whether this process is one
of several MPI ranks; domain.py moves particles between ranks (migration, halos) and reduces
over them; local.py is the same interface for a single process, which never imports mpi4py.
"""


def partition(comm, case, params, particles, real, grid):
    """(this process's ParticleState, the slab plan or None): every particle in one process, or
    this rank's slab of them (with room for migrants and ghosts) when `comm` has several ranks.
    `grid`: (lo, cells per axis, cell sizes) of the cell grid."""
    import numpy as np

    from ..bodies import moves
    from ..geometry import FLUID
    from ..state import ParticleState
    from .slabs import plan_slabs

    shifting = params.shift_coef != 0
    reference = any(moves(b) for b in case.geometry)
    slip = params.wall_velocity != "body"
    sps = params.viscosity == "laminar_sps"
    if comm is None:
        return ParticleState(particles, real, shifting, layout=case.solver.layout, reference=reference,
                             slip=slip, sps=sps), None
    mirrors = 0.0 if particles.wall is None else float(np.linalg.norm(particles.wall, axis=1).max(initial=0.0))
    plan = plan_slabs(case, params.h, comm.Get_size(), particles.pos, particles.kind == FLUID, *grid,
                      mirror_reach=mirrors)
    mine = plan.owns(particles.pos, comm.Get_rank())
    state = ParticleState(particles.subset(mine), real, shifting, capacity=plan.capacity,
                          ids=np.nonzero(mine)[0], roles=True, layout=case.solver.layout, reference=reference,
                          slip=slip, sps=sps)
    return state, plan


def make_domain(comm, plan, case, state, grid, forces, verlet, integrator):
    """The domain object of this process: LocalDomain alone, SlabDomain as one of several ranks."""
    if comm is None:
        from .local import LocalDomain

        return LocalDomain(state, grid, forces, verlet, integrator)
    from .domain import SlabDomain

    return SlabDomain(comm, state, grid, forces, plan, case.parallel.balance, case.parallel.balance_every,
                      integrator)
