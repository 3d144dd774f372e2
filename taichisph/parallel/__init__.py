"""Multi-process runs (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5): the
domain cut into slabs, one per MPI rank.

slabs.py decides where the faces go (pure numpy); comm.py finds out whether this process is one
of several MPI ranks; domain.py moves particles between ranks (migration, halos) and gathers
outputs. A single process never imports mpi4py.
"""
