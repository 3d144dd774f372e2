"""Is this process one of several MPI ranks? mpi4py is imported only when a launcher says so.

mpiexec (MPICH's Hydra, Open MPI, Slurm's PMI) sets environment variables in every process it
starts; without them the run is a single process and mpi4py (which would initialise MPI) is never
imported. With them, mpi4py's COMM_WORLD is returned when it has more than one rank.
"""
import os

LAUNCHER_VARIABLES = ("PMI_SIZE", "PMI_RANK", "OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS")


def launched_by_mpi():
    return any(name in os.environ for name in LAUNCHER_VARIABLES)


def world():
    """COMM_WORLD when this process is one of two or more MPI ranks, else None."""
    if not launched_by_mpi():
        return None
    try:
        from mpi4py import MPI
    except ImportError as err:
        raise RuntimeError("this process was started by mpiexec but mpi4py is not installed: "
                           "pip install 'taichisph[mpi]'") from err
    comm = MPI.COMM_WORLD
    return comm if comm.Get_size() > 1 else None


def ranks_on_this_node(comm):
    """How many ranks share this machine (they split its cores)."""
    from mpi4py import MPI

    return comm.Split_type(MPI.COMM_TYPE_SHARED).Get_size()


def rank_on_this_node(comm):
    """This rank's place among the ranks on its machine (0 ..); None in a single process."""
    if comm is None:
        return None
    from mpi4py import MPI

    return comm.Split_type(MPI.COMM_TYPE_SHARED).Get_rank()


def threads_for(comm, case):
    """CPU threads for this process: the case's `solver.threads`, or with 0 all cores, shared
    between the ranks on this machine."""
    threads = case.solver.threads
    if comm is not None and not threads:
        threads = max(1, (os.cpu_count() or 1) // ranks_on_this_node(comm))
    return threads
