"""Multi-process runs (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5): the
domain cut into slabs, one per MPI rank.

slabs.py decides where the faces go (pure numpy); build.py makes a rank's share of the initial
particles; comm.py finds out whether this process is one of several MPI ranks; domain.py moves
particles between ranks (migration, halos) and reduces over them; local.py is the same interface
for a single process, which never imports mpi4py.
"""


def make_domain(comm, plan, case, state, grid, forces, verlet, integrator):
    """The domain object of this process: LocalDomain alone, SlabDomain as one of several ranks."""
    if comm is None:
        from .local import LocalDomain

        return LocalDomain(state, grid, forces, verlet, integrator)
    from .domain import SlabDomain

    return SlabDomain(comm, state, grid, forces, plan, case.parallel.balance, case.parallel.balance_every,
                      integrator)
