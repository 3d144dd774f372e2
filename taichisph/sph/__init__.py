"""The SPH stages: NL (cells.py), PI (forces.py), SU (integrate.py), with kernels and parameters."""
