"""NL stage: the cell-linked neighbour list (Domínguez et al. 2011; Domínguez et al. 2015,
"Optimisation and SPH tricks", section 2.2).

Every step: each live particle gets a bin key = group * n_cells + cell, group 0 for fluid and 1 for
boundary (an excluded particle gets the last bin); bins are counted with atomics, an exclusive
prefix sum gives each bin's first slot (blocked: each block of SCAN_BLOCK bins sums its counts in
parallel with the others, one thread scans the block sums, then each block writes its bins'
starts from its own offset, so no thread walks all the bins; integer sums, so the same starts in
any order), particles are scattered to their bin and, inside a bin, put in (x, particle id)
order: spatial, and independent of thread timing; then every carried field is gathered into that
order. Fluid thus occupies [0, n_fluid) and boundary [n_fluid, n_live), and the
cells of one grid row along x are contiguous, so the neighbours of a particle are found in
(2R+1)^(dim-1) contiguous slot ranges per group ("ranges instead of cells"), R = 1 for 2h cells
and R = 2 for h cells.
"""

import math

import taichi as ti

FLUID_GROUP, BOUNDARY_GROUP = 0, 1
SCAN_BLOCK = 1024  # bins per block of the prefix sum: the serial pass covers n_bins / SCAN_BLOCK sums


@ti.data_oriented
class CellGrid:
    def __init__(self, state, params, lo, ncell, cell_sizes):
        self.state = state
        self.dim = params.dim
        self.lo = [float(v) for v in lo]
        self.ncell = [int(v) for v in ncell]
        self.n_cells = math.prod(self.ncell)
        self.inv_cs = [1.0 / float(v) for v in cell_sizes]
        self.reach = params.cell_reach
        self.by_x = params.cell_order == "x"
        self.periodic = list(params.periodic)
        self.period = [float(n * c) for n, c in zip(ncell, cell_sizes)]
        # a row spans 2R+1 cells along x, unless x wraps: then each x-cell is a row of its own
        self.x_split = 2 * self.reach + 1 if self.periodic[0] else 1
        self.n_rows = (2 * self.reach + 1) ** (self.dim - 1) * self.x_split
        self.support2 = (2.0 * params.h) ** 2
        self.n_bins = 2 * self.n_cells + 1
        self.excluded_bin = 2 * self.n_cells
        cap = state.capacity
        self.count = ti.field(ti.i32, self.n_bins)  # particles per bin; after the scan, its next free slot
        self.start = ti.field(ti.i32, self.n_bins + 1)
        self.n_blocks = -(-(self.n_bins + 1) // SCAN_BLOCK)
        self.block_start = ti.field(ti.i32, self.n_blocks)  # the sum of the counts before each block
        self.key = ti.field(ti.i32, cap)
        self.perm = ti.field(ti.i32, cap)
        self.scratch = {}  # one scratch field per (components, dtype) of the carried fields

    # ------------------------------------------------------------------ helpers used by PI kernels
    @ti.func
    def cell_coord(self, p):
        c = ti.Vector([0] * self.dim)
        for a in ti.static(range(self.dim)):
            k = int(ti.floor((p[a] - self.lo[a]) * self.inv_cs[a]))
            if ti.static(self.periodic[a]):
                c[a] = k % self.ncell[a]  # Python-style modulo: non-negative
            else:
                c[a] = ti.min(ti.max(k, 0), self.ncell[a] - 1)
        return c

    @ti.func
    def separation(self, p, q):
        """p - q, the nearest image along periodic axes (minimum-image convention)."""
        r = p - q
        for a in ti.static(range(self.dim)):
            if ti.static(self.periodic[a]):
                r[a] -= self.period[a] * ti.floor(r[a] / self.period[a] + 0.5)
        return r

    @ti.func
    def cell_index(self, c):
        index = c[self.dim - 1]
        for a in ti.static(range(self.dim - 2, -1, -1)):
            index = index * self.ncell[a] + c[a]
        return index

    @ti.func
    def neighbour_cell(self, c, axis: ti.template(), offset):
        """Cell index c[axis] + offset, wrapped on a periodic axis; -1 when off the grid."""
        k = c[axis] + offset
        if ti.static(self.periodic[axis]):
            k = k % self.ncell[axis]
        elif k < 0 or k >= self.ncell[axis]:
            k = -1
        return k

    @ti.func
    def row_range(self, group, c, row):
        """Slots [begin, end) of `group` in neighbour row `row` (0 <= row < n_rows) around cell c."""
        width = 2 * self.reach + 1
        begin, end = 0, 0
        rest = row // self.x_split
        y = self.neighbour_cell(c, 1, rest % width - self.reach)
        z = 0
        if ti.static(self.dim == 3):
            z = self.neighbour_cell(c, 2, rest // width - self.reach)
        if y >= 0 and z >= 0:
            x0 = ti.max(c[0] - self.reach, 0)
            x1 = ti.min(c[0] + self.reach, self.ncell[0] - 1)
            if ti.static(self.periodic[0]):
                x0 = self.neighbour_cell(c, 0, row % self.x_split - self.reach)
                x1 = x0
            base = group * self.n_cells + self.ncell[0] * (y + self.ncell[1] * z)
            begin = self.start[base + x0]
            end = self.start[base + x1 + 1]
        return begin, end

    @ti.func
    def comes_after(self, a, b):
        """The order inside a cell: by x, then by particle id (solver.cell_order: x), or by id
        alone (cell_order: id, the plain counting sort's order made deterministic). By x, the slots
        then run in x order, so the r < 2h test changes outcome rarely and the branch is well
        predicted (docs/performance.md measures the orders against each other); the id makes the
        order, and so every sum, independent of thread timing."""
        s = self.state
        after = s.pid[a] > s.pid[b]
        if ti.static(self.by_x):
            xa, xb = s.pos[a][0], s.pos[b][0]
            after = xa > xb or (xa == xb and after)
        return after

    # ------------------------------------------------------------------ the NL stage
    def update(self):
        """Sort the live particles by (group, cell, x, id), drop the excluded ones, update the counts.
        The carried fields go to the kernel as a template argument, so that a field carried from
        a later moment on (an integrator's, a body's) compiles a sort that moves it too."""
        self._sort(tuple((f, self._scratch_for(f)) for f in self.state.carried.values()))

    def _scratch_for(self, field):
        shape = (getattr(field, "n", None), field.dtype)
        if shape not in self.scratch:
            n = self.state.capacity
            self.scratch[shape] = (ti.Vector.field(shape[0], field.dtype, n) if shape[0]
                                   else ti.field(field.dtype, n))
        return self.scratch[shape]

    @ti.kernel
    def _sort(self, carried: ti.template()):
        """One launch, its top-level loops run in order: count, scan, scatter, order, gather.
        `carried`: (field, scratch field) pairs, each field gathered into the new order."""
        s = self.state
        n_live, n_fluid = s.n_live[None], s.n_fluid[None]
        for b in range(self.n_bins):
            self.count[b] = 0
        for i in range(n_live):  # bin keys, counted with atomics
            key = self.excluded_bin
            if s.excluded[i] == 0:
                group = BOUNDARY_GROUP if s.is_boundary(i, n_fluid) else FLUID_GROUP
                key = group * self.n_cells + self.cell_index(self.cell_coord(s.pos[i]))
            self.key[i] = key
            ti.atomic_add(self.count[key], 1)
        self._scan()
        for i in range(n_live):  # scatter into bins (slot order inside a bin: thread timing)
            slot = ti.atomic_add(self.count[self.key[i]], 1)
            self.perm[slot] = i
        for b in range(self.excluded_bin):  # insertion sort by (x, id) inside each bin (tens of items)
            first, last = self.start[b], self.start[b + 1]
            for k in range(first + 1, last):
                moving = self.perm[k]
                m = k - 1
                while m >= first:
                    if not self.comes_after(self.perm[m], moving):
                        break
                    self.perm[m + 1] = self.perm[m]
                    m -= 1
                self.perm[m + 1] = moving
        for field, tmp in ti.static(carried):  # each carried field, through its scratch
            for k in range(n_live):
                tmp[k] = field[self.perm[k]]
            for k in range(n_live):
                field[k] = tmp[k]
        s.n_fluid[None] = self.start[self.n_cells]
        s.n_live[None] = self.start[self.excluded_bin]
        for k in range(s.capacity):
            s.excluded[k] = 0

    @ti.func
    def _scan(self):
        """start[b] = the sum of count[0 .. b-1] for b in [0, n_bins], blocked (module docstring);
        count[b] = start[b] (the bins' next free slots for the scatter)."""
        for k in range(self.n_blocks):  # each block's sum
            total = 0
            for b in range(k * SCAN_BLOCK, ti.min((k + 1) * SCAN_BLOCK, self.n_bins)):
                total += self.count[b]
            self.block_start[k] = total
        ti.loop_config(serialize=True)
        for k in range(1):  # the block sums, scanned by one thread
            total = 0
            for m in range(self.n_blocks):
                block = self.block_start[m]
                self.block_start[m] = total
                total += block
        for k in range(self.n_blocks):  # each block's starts from its offset
            total = self.block_start[k]
            for b in range(k * SCAN_BLOCK, ti.min((k + 1) * SCAN_BLOCK, self.n_bins + 1)):
                self.start[b] = total
                if b < self.n_bins:
                    count = self.count[b]
                    self.count[b] = total  # from here on the bin's next free slot
                    total += count
