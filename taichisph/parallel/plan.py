"""Where the boxes of an R-rank run lie (pure numpy): the grid, the faces along each cut axis, who
owns a point, which ranks are a rank's neighbours, and the slots a rank needs.

The ranks are numbered in C order over the grid (Rx x Ry (x Rz) boxes). Along an axis cut into n
boxes the inner faces f_0 < ... < f_{n-2} split it (faces.py), and rank r's box is the product
over the axes of the intervals its index picks: f_{i-1} <= x < f_i, open-ended at the outer
boxes (along a periodic axis they end at the period's ends). A rank's ghosts are the other ranks'
particles inside its box grown by the halo width along every cut axis (the nearest image across
a periodic wrap). No box is thinner than the halo along an axis it cuts, so the ghosts come from
the ranks whose index differs by at most one along every axis: across faces, edges and corners
(up to 8 neighbours in 2D, 26 in 3D). Slabs are the grid with one axis cut.

The grid is `parallel.grid`, or slabs along `parallel.axis`, or the grid of least cut area over the
domain's extent (grid.choose_grid); the faces along each cut axis split the fluid evenly at the
start and move with it (parallel/domain.py).
"""
import itertools
from dataclasses import dataclass, replace

import numpy as np

from .faces import HALO_WIDTH, balanced_faces, owners as interval_of
from .grid import choose_grid


@dataclass(frozen=True)
class BoxPlan:
    """The boxes of an R-rank run: the grid (boxes per axis), the faces' lattice per axis (lo to
    hi, the cell grid's extent, in steps of `step`), the inner faces per axis (an empty array
    along an axis not cut), the halo width, the slots per rank and the periodic axes."""
    grid: tuple
    lo: np.ndarray
    hi: np.ndarray
    step: float
    faces: tuple
    halo_width: float
    capacity: int
    periodic: tuple

    @property
    def ranks(self):
        return int(np.prod(self.grid))

    @property
    def cut_axes(self):
        return tuple(a for a, parts in enumerate(self.grid) if parts > 1)

    def with_faces(self, faces):
        return replace(self, faces=tuple(np.asarray(f, dtype=np.float64) for f in faces))

    def index(self, rank):
        """The rank's place in the grid, one index per axis."""
        return tuple(int(i) for i in np.unravel_index(rank, self.grid))

    def owners(self, coords):
        """The rank that owns each point of `coords` (N, len(cut_axes)): its coordinates along
        the cut axes, in order (points[:, plan.cut_axes]; the others do not choose a box)."""
        coords = np.asarray(coords).reshape(-1, len(self.cut_axes))
        index = [np.zeros(len(coords), dtype=np.int64) for _ in self.grid]
        for c, a in enumerate(self.cut_axes):
            index[a] = interval_of(coords[:, c], self.faces[a])
        return np.ravel_multi_index(index, self.grid)

    def owns_along(self, axis, coords, rank):
        """Which coordinates along `axis` lie in the rank's interval of it."""
        return interval_of(coords, self.faces[axis]) == self.index(rank)[axis]

    def box(self, rank):
        """(lo, hi) of the rank's box per axis: its faces, the period's ends along a periodic
        axis, else -inf / +inf at the outer boxes."""
        lo, hi = np.full(len(self.grid), -np.inf), np.full(len(self.grid), np.inf)
        for a, i in enumerate(self.index(rank)):
            wraps = a in self.periodic
            ends = np.concatenate([[self.lo[a] if wraps else -np.inf], self.faces[a], [self.hi[a] if wraps else np.inf]])
            lo[a], hi[a] = ends[i], ends[i + 1]
        return lo, hi

    def period(self, axis):
        """The length an axis wraps over; 0 where it does not."""
        return float(self.hi[axis] - self.lo[axis]) if axis in self.periodic else 0.0

    def near(self, coords, rank):
        """Which points of `coords` (as `owners` takes them) lie in the rank's box grown by the
        halo width along every cut axis (nearest image along a periodic one): its own and its
        ghosts."""
        coords = np.asarray(coords).reshape(-1, len(self.cut_axes))
        lo, hi = self.box(rank)
        inside = np.ones(len(coords), dtype=bool)
        for c, a in enumerate(self.cut_axes):
            x, length = coords[:, c], self.period(a)
            gap = outside_by(x, lo[a], hi[a])
            if length:
                gap = np.minimum(gap, np.minimum(outside_by(x + length, lo[a], hi[a]), outside_by(x - length, lo[a], hi[a])))
            inside &= gap < self.halo_width
        return inside

    def neighbours(self, rank):
        """The other ranks whose index differs from this one's by at most one along every axis
        (cyclically along a periodic one), ascending: those a halo comes from and goes to."""
        found = set()
        for shift in itertools.product((-1, 0, 1), repeat=len(self.grid)):
            index = [i + s for i, s in zip(self.index(rank), shift)]
            index = [i % n if a in self.periodic else i for a, (i, n) in enumerate(zip(index, self.grid))]
            if all(0 <= i < n for i, n in zip(index, self.grid)):
                found.add(int(np.ravel_multi_index(index, self.grid)))
        found.discard(rank)
        return sorted(found)

    def own_and_ghosts(self, coords):
        """(own, ghosts) per rank for the points of `coords` (as `owners` takes them): those in
        its box, and those of other boxes within the halo width of it."""
        own = np.bincount(self.owners(coords), minlength=self.ranks)
        ghosts = np.array([int(self.near(coords, r).sum()) for r in range(self.ranks)]) - own
        return own, ghosts

    def describe(self):
        """The grid and its faces in words (a run's log, `taichisph check --ranks`)."""
        faces = "; ".join(f"{'xyz'[a]} {np.round(self.faces[a], 4).tolist()}" for a in self.cut_axes)
        if len(self.cut_axes) == 1:
            return f"slabs along {'xyz'[self.cut_axes[0]]}, faces {faces[2:]}"
        return f"a {' x '.join(str(n) for n in self.grid)} grid of boxes, faces {faces}"


def outside_by(x, lo, hi):
    """How far each x lies outside [lo, hi] (0 inside)."""
    return np.maximum(np.maximum(lo - x, x - hi), 0.0)


def halo_width(h, reach=0.0):
    """The halo: HALO_WIDTH h, and 2h + `reach` more where ghosts' mirror nodes reach `reach` from
    them (a ghost wall particle takes its density from the fluid within 2h of its node)."""
    return HALO_WIDTH * h + ((2.0 * h + reach) if reach > 0 else 0.0)


def grid_of(case, ranks, h):
    """(boxes per axis, the key that chose them) of `case` on `ranks` ranks: `parallel.grid`,
    slabs along `parallel.axis`, or grid.choose_grid over the domain's extent with boxes at least
    the halo (`halo_width(h)`: mirror nodes widen it later, plan_boxes checks) across; CaseError
    naming the key where none fits."""
    from ..config.case import CaseError

    periodic = ["xyz".index(a) for a in case.domain.periodic]
    extent = np.asarray(case.domain.max, dtype=np.float64) - np.asarray(case.domain.min, dtype=np.float64)
    width = halo_width(h)
    if case.parallel.grid != "auto":
        grid = tuple(case.parallel.grid)
        if int(np.prod(grid)) != ranks:
            raise CaseError("parallel.grid", case.parallel.grid,
                            f"boxes per axis whose product is the run's {ranks} ranks")
        return grid, "parallel.grid"
    if case.parallel.axis != "auto":
        grid = [1] * case.dim
        grid[("xyz".index(case.parallel.axis))] = ranks
        return tuple(grid), "parallel.axis"
    try:
        return choose_grid(ranks, extent, width, periodic), "parallel.grid"
    except ValueError as err:
        raise CaseError("parallel.grid", "auto", f"a grid of {ranks} boxes at least the halo ({width:.4g} m) "
                        f"across along each axis it cuts ({err}); fewer ranks") from None


def check_solver(case):
    """CaseError naming the solver key a multi-process run cannot take."""
    from ..config.case import CaseError

    if case.solver.neighbour_list != "cells":
        raise CaseError("solver.neighbour_list", case.solver.neighbour_list, "cells in a multi-process run")
    if case.solver.pairs != "gather":
        raise CaseError("solver.pairs", case.solver.pairs, "gather in a multi-process run")


def plan_boxes(case, h, grid, key, coords, fluid, grid_lo, ncell, cell_sizes, mirror_reach=0.0, flow_reach=None):
    """The decomposition of a case into `grid` (chosen by `key`: grid_of), from every initial
    particle's coordinates along the cut axes (`coords`, as BoxPlan.owners takes them) and a mask
    of the fluid ones: the faces along each cut axis balanced by the count of fluid particles;
    CaseError naming the key where the boxes are thinner than the halo. `mirror_reach`: the
    largest wall offset to a mirror node (sph/boundary/mdbc.py), 0 without (halo_width);
    `flow_reach`: {axis: reach} of the mirror images that reach along one axis only (an open
    boundary's buffer), counted where the grid cuts that axis."""
    from ..config.case import CaseError

    lo = np.asarray(grid_lo, dtype=np.float64)
    hi = lo + np.asarray(cell_sizes, dtype=np.float64) * np.asarray(ncell)
    step = case.dp / 2  # the faces' lattice: a face fits between any two layers of particles
    width = halo_width(h, max([mirror_reach] + [r for a, r in (flow_reach or {}).items() if grid[a] > 1]))
    value = case.parallel.grid if key == "parallel.grid" else case.parallel.axis
    cut = [a for a, parts in enumerate(grid) if parts > 1]
    coords = np.asarray(coords).reshape(-1, len(cut))
    faces = [np.zeros(0) for _ in grid]
    for c, a in enumerate(cut):
        if hi[a] - lo[a] < grid[a] * width:
            raise CaseError(key, value, f"boxes at least {width:.4g} m wide (the halo, mirror nodes included) "
                            f"along each axis they cut; {grid[a]} along {'xyz'[a]} span {hi[a] - lo[a]:.4g} m")
        faces[a] = balanced_faces(coords[fluid, c], 1.0, grid[a], lo[a], hi[a], step, width)
    periodic = tuple("xyz".index(a) for a in case.domain.periodic)
    plan = BoxPlan(tuple(grid), lo, hi, step, tuple(faces), width, 0, periodic)
    own, ghosts = plan.own_and_ghosts(coords)
    # a redistribution appends the new ghosts before the sort drops the old: up to 2n slots
    capacity = min(2 * len(coords), int(np.ceil(case.parallel.capacity * int((own + ghosts).max()))))
    return replace(plan, capacity=capacity)
