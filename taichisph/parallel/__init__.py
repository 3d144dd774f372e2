"""Multi-process runs (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5): the
domain cut into a grid of boxes over one, two or three axes, one box per MPI rank.

grid.py chooses the grid and models its halos, faces.py places the faces along one axis and
plan.py puts them together into each rank's box and neighbours (pure numpy); build.py makes a
rank's share of the initial particles; comm.py finds out whether this process is one of several
MPI ranks; domain.py moves particles between ranks (migration, halos) and reduces over them;
local.py is the same interface for a single process, which never imports mpi4py.
"""


def make_domain(comm, plan, case, state, grid, forces, verlet, integrator):
    """The domain object of this process: LocalDomain alone, GridDomain as one of several ranks."""
    if comm is None:
        from .local import LocalDomain

        return LocalDomain(state, grid, forces, verlet, integrator)
    from .domain import GridDomain

    return GridDomain(comm, state, grid, forces, plan, case.parallel.balance, case.parallel.balance_every,
                      integrator)
