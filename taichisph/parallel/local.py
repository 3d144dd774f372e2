"""The domain of a run in one process: the interface of GridDomain (domain.py) with nothing to
exchange. Every reduction and gather returns its argument, so the driver (driver/simulation.py) has one
code path for one rank and for R."""

import numpy as np


class LocalDomain:
    rank, size = 0, 1

    def __init__(self, state, grid, forces, verlet, integrator):
        self.state, self.grid, self.forces, self.verlet = state, grid, forces, verlet
        self.integrator = integrator

    # ------------------------------------------------------------------ the stages
    def update_neighbours(self, steps, step, force):
        """NL: the cell sort, or with Verlet lists a rebuild when due or `force`d."""
        if self.verlet is None:
            self.grid.update()
        else:
            self.verlet.update(step, force)

    def interact(self):
        self.forces.compute()

    def excluded(self):
        """Fluid particles excluded so far."""
        return int(self.integrator.n_excluded[None])

    def count_excluded(self):
        return self.excluded()

    def resume_excluded(self, total):
        """The excluded count this process's integrator carries on from a checkpoint's total."""
        return total

    def sharing(self):
        """What a checkpoint keeps of how the particles are shared out: one process, nothing."""
        return {}

    def adopt_sharing(self, saved):
        """A checkpoint's sharing out (`sharing`), before its particles are read: nothing to adopt."""

    # ------------------------------------------------------------------ reductions and gathers
    def sum(self, value):
        return value

    def max(self, value):
        return value

    def sum_array(self, array):
        return np.asarray(array, dtype=np.float64)

    def sum_field(self, field):
        """Sum a small device field over ranks, in place (one process: nothing to add)."""

    def max_field(self, field):
        """The largest of a small device field's entries over ranks, in place (one process: as it is)."""

    def refresh_ghosts(self):
        """The ghosts from their owners (one process: no ghosts)."""

    def bcast(self, value):
        return value

    def allgather(self, value):
        return [value]

    def owns(self, points):
        """Every point is this process's."""
        return np.ones(np.asarray(points).reshape(-1, self.state.dim).shape[0], dtype=bool)

    def gather_snapshot(self, snap):
        return snap

    def agree(self, stop, save):
        return stop, save

    # ------------------------------------------------------------------ reports
    def describe(self):
        return ""

    def gather_reports(self, steps):
        return []

    def resume_balance_table(self, folder, steps):
        """One process has no faces to balance: no table to go on with."""

    def write_balance_table(self, folder):
        """One process has no faces to balance: no table."""
