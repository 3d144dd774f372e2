"""The walk over neighbours: the one loop that every sum over neighbours runs through.

A sum over neighbours is written as a pair body, a `ti.func`

    pair(group, i, j, r, r2, acc)

that adds neighbour j's term to `acc`, a ti.Struct holding the sum's accumulators and whatever of
particle i (or of the point) the body reads; `group` is FLUID_GROUP or BOUNDARY_GROUP (a
compile-time constant), i the particle whose neighbours these are (-1 round a point), r = x_i - x_j
(the nearest image along periodic axes) and r2 = |r|^2. The walk is inlined with its body
(`ti.func` and template arguments are compile-time), so a sum costs what its hand-written loop
did, and it visits the neighbours in slot order, the order that makes runs bit-identical (the
Verlet lists hold the cell rows' slots in that order too).

- `around(x, group, radius2, i, pair, acc)`: the slots of `group` in the cell rows round the point
  x with r2 < radius2, i left out: probes, mirror nodes, the Verlet lists' build, diagnostics.
- `of_particle(i, group, pair, acc)`: particle i's neighbours within 2h, from its Verlet list when
  the run keeps them (sph/verlet_lists.py), else from the cell rows round it.
- `of_particle(i, group, pair, acc, later=True)`: those in slots after i's only, for the fluid
  group (the symmetric pair loop of sph/forces.py: each fluid-fluid pair once). The cell rows cut
  their slot ranges at i + 1; a Verlet list skips the earlier slots.
"""

import taichi as ti

from .cells import BOUNDARY_GROUP, FLUID_GROUP


@ti.data_oriented
class Neighbours:
    def __init__(self, state, grid, support2, verlet=None):
        """`support2`: (2h)^2; `verlet`: the VerletList whose lists `of_particle` reads, or None."""
        self.state, self.grid, self.verlet = state, grid, verlet
        self.support2 = support2
        self.use_verlet = verlet is not None

    @ti.func
    def around(self, x, group: ti.template(), radius2, i, pair: ti.template(), acc: ti.template(), first=0):
        """pair(group, i, j, r, r2, acc) for every slot j != i of `group` in the cell rows round
        x with r2 < radius2 (and j >= first)."""
        s, grid = self.state, self.grid
        cell = grid.cell_coord(x)
        for row in range(grid.n_rows):
            begin, end = grid.row_range(group, cell, row)
            for j in range(ti.max(begin, first), end):
                r = grid.separation(x, s.pos[j])
                r2 = r.dot(r)
                if r2 < radius2 and j != i:
                    pair(group, i, j, r, r2, acc)

    @ti.func
    def of_particle(self, i, group: ti.template(), pair: ti.template(), acc: ti.template(),
                    later: ti.template() = False):
        """pair(group, i, j, r, r2, acc) for every neighbour j != i of particle i in `group`
        within 2h; `later`: in slots after i's only (fluid group)."""
        s = self.state
        after = ti.static(later and group == FLUID_GROUP)
        if ti.static(self.use_verlet):
            grid, verlet = self.grid, self.verlet
            x = s.pos[i]
            begin, end = verlet.row_range(group, i)
            for k in range(begin, end):
                j = verlet.slot(k)
                keep = j != i
                if ti.static(after):
                    keep = j > i
                if keep:
                    r = grid.separation(x, s.pos[j])
                    r2 = r.dot(r)
                    if r2 < self.support2:
                        pair(group, i, j, r, r2, acc)
        else:
            first = 0
            if ti.static(after):
                first = i + 1
            self.around(s.pos[i], group, self.support2, i, pair, acc, first)

    # ------------------------------------------------------------------ diagnostics
    @ti.kernel
    def count(self, count: ti.template(), id_sum: ti.template()):
        """Neighbours within 2h of every live particle (itself excluded), and the sum of their ids,
        from the cell rows: the test against brute force, and the benchmark's neighbours per
        particle."""
        s = self.state
        for i in range(s.n_live[None]):
            tally = ti.Struct(n=0, ids=0)
            for group in ti.static((FLUID_GROUP, BOUNDARY_GROUP)):
                self.around(s.pos[i], group, self.support2, i, self._tally, tally)
            count[i] = tally.n
            id_sum[i] = tally.ids

    @ti.func
    def _tally(self, group: ti.template(), i, j, r, r2, tally: ti.template()):
        tally.n += 1
        tally.ids += self.state.pid[j]
