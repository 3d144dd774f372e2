"""Running a case: the Taichi runtime (backend.py), the particles and stages stepped together
(solver.py), the run with its outputs, gauges, checkpoints and signals around the steps
(simulation.py) and the time per stage (timers.py)."""
