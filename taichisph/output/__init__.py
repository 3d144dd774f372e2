"""Writers that observe a run: VTK + .pvd (vtk.py), HDF5 (hdf5.py), PNG frames (frames.py),
gauge CSV (table.py). Each reads one numpy snapshot per output time, never the kernels."""
