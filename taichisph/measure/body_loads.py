"""The fluid's force and torque on each boundary body, summed on the device (force gauges,
bodies.csv, `Simulation.bodies()`), from the per-particle forces of Interaction.boundary_forces.

The boundary slots are cut into blocks of LOAD_BLOCK: each block sums its particles' loads body by
body in slot order, in parallel with the other blocks; then each body's block sums are added in
block order. The order of every addition is fixed by the slots (which NL sorts the same way every
time), not by thread timing, so a repeated run gives the same bits; and only a few numbers per
body come back to the host, not the boundary particles. Sums in f64.
"""
import numpy as np
import taichi as ti

LOAD_BLOCK = 1024  # boundary slots per block


@ti.data_oriented
class BodyLoads:
    def __init__(self, state, indices, n_entries):
        """`indices`: the bodies (geometry entry indices, as in `state.body`) whose loads are summed,
        in the order loads() returns them; `n_entries`: how many geometry entries the case has."""
        self.state, self.dim = state, state.dim
        self.indices = list(indices)
        self.torque_size = 1 if self.dim == 2 else 3
        self.size = self.dim + self.torque_size  # force, then torque
        rows = max(1, len(self.indices))
        self.row_of = ti.field(ti.i32, max(n_entries, 1))  # geometry entry -> row, -1 if not summed
        table = np.full(self.row_of.shape[0], -1, dtype=np.int32)
        table[self.indices] = np.arange(len(self.indices))
        self.row_of.from_numpy(table)
        self.n_blocks = -(-state.capacity // LOAD_BLOCK)
        self.partial = ti.field(ti.f64, (self.n_blocks, rows, self.size))
        self.total = ti.field(ti.f64, (rows, self.size))
        self.centre = ti.Vector.field(self.dim, ti.f64, rows)

    def loads(self, centres):
        """(force (B, dim), torque (B,) in 2D or (B, 3)) of this process's own boundary particles on
        each body, the torque about `centres` (B, dim); the per-particle forces must be current."""
        n = len(self.indices)
        if n == 0:
            return np.zeros((0, self.dim)), np.zeros((0,) if self.dim == 2 else (0, 3))
        padded = np.zeros((self.centre.shape[0], self.dim))
        padded[:n] = centres
        self.centre.from_numpy(padded)
        self._sum()
        total = self.total.to_numpy()[:n]
        torque = total[:, self.dim] if self.dim == 2 else total[:, self.dim:]
        return total[:, :self.dim], torque

    @ti.kernel
    def _sum(self):
        s = self.state
        first, last = s.n_fluid[None], s.n_live[None]
        blocks = (last - first + LOAD_BLOCK - 1) // LOAD_BLOCK
        for k in range(blocks):  # each block's sums, in slot order
            for row, c in ti.ndrange(self.partial.shape[1], self.size):
                self.partial[k, row, c] = 0.0
            for i in range(first + k * LOAD_BLOCK, ti.min(first + (k + 1) * LOAD_BLOCK, last)):
                row = self.row_of[s.body[i]]
                if row >= 0 and not s.is_ghost(i):
                    force = ti.cast(s.acc[i], ti.f64) * ti.cast(s.mass[i], ti.f64)
                    arm = ti.cast(s.pos[i], ti.f64) - self.centre[row]
                    for c in ti.static(range(self.dim)):
                        self.partial[k, row, c] += force[c]
                    if ti.static(self.dim == 2):
                        self.partial[k, row, 2] += arm[0] * force[1] - arm[1] * force[0]
                    else:
                        moment = arm.cross(force)
                        for c in ti.static(range(3)):
                            self.partial[k, row, 3 + c] += moment[c]
        for row, c in ti.ndrange(self.total.shape[0], self.size):  # the blocks' sums, in block order
            total = ti.cast(0.0, ti.f64)
            for k in range(blocks):
                total += self.partial[k, row, c]
            self.total[row, c] = total
