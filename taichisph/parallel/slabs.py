"""1D decomposition into slabs: the axis, the faces, and who owns a point (pure numpy).

Rank r owns the points with faces[r-1] <= x_axis < faces[r] (faces[-1] = -inf, faces[R-1] = +inf):
R ranks have R-1 inner faces. The faces are placed so that every slab carries the same share of a
weight (Domínguez et al. 2015, "Optimisation and SPH tricks", section 5: the particle count, or the
particles weighted by the measured time per particle of their rank), on a lattice of `step`
(dp/2), and no slab is thinner than `min_width`, so that a halo only ever comes from the two
neighbouring slabs.
"""

from dataclasses import dataclass

import numpy as np

# Halo width, in h: the support 2h plus a margin for motion within a step. Between the NL that
# chooses the ghosts and the last PI of the step a particle moves at most |v| dt <= CFL h |v| / c
# <= 0.02 h (the time step's sound term uses c >= 10 max|v|), two particles 0.04 h closer.
HALO_WIDTH = 2.2


@dataclass
class SlabPlan:
    """Where the slabs of an R-rank run lie: the axis, the lattice the faces sit on (lo to hi,
    the cell grid's extent along the axis, in steps of `step`), the inner faces and the slots
    per rank."""
    axis: int
    lo: float
    hi: float
    step: float
    faces: np.ndarray
    halo_width: float
    capacity: int

    def owns_coords(self, coords, rank):
        """Which of the coordinates along the axis lie in `rank`'s slab."""
        return owners(coords, self.faces) == rank


def slab_axis(case):
    """The axis a case's slabs are cut along (`parallel.axis`, or the longest non-periodic one);
    CaseError naming the key where the case cannot be cut so."""
    from ..config.case import CaseError

    if case.solver.neighbour_list != "cells":
        raise CaseError("solver.neighbour_list", case.solver.neighbour_list, "cells in a multi-process run")
    if case.solver.pairs != "gather":
        raise CaseError("solver.pairs", case.solver.pairs, "gather in a multi-process run")
    periodic = ["xyz".index(a) for a in case.domain.periodic]
    choice = case.parallel.axis
    if choice == "auto":
        axis = choose_axis(case.domain.min, case.domain.max, periodic)
        if axis is None:
            raise CaseError("parallel.axis", choice, "a non-periodic axis to cut into slabs "
                            "(every axis of this domain is periodic)")
        return axis
    axis = "xyz".index(choice)
    if axis in periodic:
        raise CaseError("parallel.axis", choice, "an axis that is not periodic")
    return axis


def plan_slabs(case, h, n_ranks, axis, coords, fluid, grid_lo, ncell, cell_sizes, mirror_reach=0.0):
    """The decomposition of a case over `n_ranks` along `axis` (slab_axis), faces balanced by
    the count of fluid particles (`coords`: every particle's coordinate along the axis, `fluid` a
    mask of them); CaseError (naming the parallel key) where the slabs do not fit.
    `mirror_reach`: the largest wall offset to a mirror node (sph/boundary/mdbc.py), 0 without: a ghost
    wall particle within 2h of the face takes its density from the fluid within 2h of its node,
    so the halo reaches 2h + mirror_reach further."""
    from ..config.case import CaseError

    lo = float(grid_lo[axis])
    hi = lo + float(cell_sizes[axis]) * int(ncell[axis])
    step = case.dp / 2  # the faces' lattice: a face fits between any two layers of particles
    width = HALO_WIDTH * h + ((2.0 * h + mirror_reach) if mirror_reach > 0 else 0.0)
    if hi - lo < n_ranks * width:
        raise CaseError("parallel.axis", case.parallel.axis, f"an axis along which {n_ranks} slabs at least "
                        f"{width:.4g} m wide (the halo) fit; {'xyz'[axis]} spans {hi - lo:.4g} m")
    coords = np.asarray(coords)
    faces = balanced_faces(coords[fluid], 1.0, n_ranks, lo, hi, step, width)
    n = len(coords)
    # a redistribution appends the new ghosts before the sort drops the old: up to 2n slots
    capacity = min(2 * n, int(np.ceil(case.parallel.capacity * largest_share(coords, faces, width))))
    return SlabPlan(axis, lo, hi, step, faces, width, capacity)


def largest_share(coords, faces, width):
    """The most particles any rank holds at the start, its own and its ghosts (those within
    `width` beyond its faces), for the points at `coords` along the axis and the inner `faces`."""
    own, ghosts = own_and_ghosts(coords, faces, width)
    return int((own + ghosts).max())


def own_and_ghosts(coords, faces, width):
    """(own, ghosts) per rank for the points at `coords` along the axis: those between its faces,
    and those within `width` beyond them (its halo)."""
    coords = np.sort(np.asarray(coords))
    bounds = np.concatenate([[-np.inf], faces, [np.inf]])
    own = np.searchsorted(coords, bounds[1:]) - np.searchsorted(coords, bounds[:-1])
    reach = np.searchsorted(coords, bounds[1:] + width) - np.searchsorted(coords, bounds[:-1] - width)
    return own, reach - own


def choose_axis(lo, hi, periodic=()):
    """The axis along which the domain [lo, hi] is longest, periodic axes left out (a slab face
    across a periodic wrap would need a third neighbour)."""
    lengths = [(hi[a] - lo[a], a) for a in range(len(lo)) if a not in periodic]
    if not lengths:
        return None
    return max(lengths)[1]


def owners(coords, faces):
    """The rank that owns each coordinate along the slab axis."""
    return np.searchsorted(np.asarray(faces), np.asarray(coords), side="right")


def balanced_faces(coords, weights, n_ranks, lo, hi, step, min_width):
    """R-1 inner faces between lo and hi that split the total weight of the points at `coords`
    into R equal shares, each face on the lattice lo + k step, each slab at least `min_width`
    wide (the outermost slabs measured from lo and hi). `coords` and `weights` may hold any
    points (the caller sums histograms over ranks with `histogram` instead, see below)."""
    edges, hist = histogram(coords, weights, lo, hi, step)
    return faces_from_histogram(edges, hist, n_ranks, min_width)


def bin_edges(lo, hi, step):
    """The edges of the histogram bins on the lattice lo + k step covering [lo, hi]."""
    n_bins = max(1, int(np.ceil((hi - lo) / step)))
    return lo + step * np.arange(n_bins + 1)


def histogram(coords, weights, lo, hi, step):
    """(edges, weight per bin) on the lattice lo + k step covering [lo, hi] (`bin_edges`); a
    coordinate outside it counts in the first or the last bin."""
    edges = bin_edges(lo, hi, step)
    n_bins = len(edges) - 1
    index = np.clip(((np.asarray(coords) - lo) / step).astype(np.int64), 0, n_bins - 1)
    hist = np.bincount(index, weights=np.broadcast_to(weights, index.shape), minlength=n_bins)
    return edges, hist.astype(np.float64)


def faces_from_histogram(edges, hist, n_ranks, min_width):
    """Inner faces at the bin edges where the cumulative weight comes nearest to k/R of the
    total (k = 1..R-1), then pushed apart to `min_width`: forward from lo, back from hi."""
    if n_ranks == 1:
        return np.zeros(0)
    span = edges[-1] - edges[0]
    if span < n_ranks * min_width:
        raise ValueError(f"{n_ranks} slabs of at least {min_width:.4g} m do not fit in "
                         f"{span:.4g} m along the slab axis")
    cumulative = np.concatenate([[0.0], np.cumsum(hist)])
    total = cumulative[-1]
    if total <= 0:
        targets = edges[0] + span * np.arange(1, n_ranks) / n_ranks
    else:
        shares = total * np.arange(1, n_ranks) / n_ranks
        above = np.searchsorted(cumulative, shares, side="left").clip(1, len(edges) - 1)
        nearer_below = shares - cumulative[above - 1] < cumulative[above] - shares
        targets = edges[np.where(nearer_below, above - 1, above)]
    faces = np.asarray(targets, dtype=np.float64)
    for k in range(n_ranks - 1):  # forward: each slab at least min_width from the one below
        low = (faces[k - 1] if k else edges[0]) + min_width
        faces[k] = max(faces[k], _on_lattice(low, edges, up=True))
    for k in range(n_ranks - 2, -1, -1):  # back: room for the slabs above
        high = (faces[k + 1] if k < n_ranks - 2 else edges[-1]) - min_width
        faces[k] = min(faces[k], _on_lattice(high, edges, up=False))
    return faces


def relax_faces(faces, target, share, edges, min_width):
    """Faces moved `share` of the way to `target` in whole lattice steps, at least one step when
    the target is elsewhere; where that would leave a slab thinner than min_width, the target."""
    step = edges[1] - edges[0]
    now = np.rint((np.asarray(faces) - edges[0]) / step).astype(np.int64)
    goal = np.rint((np.asarray(target) - edges[0]) / step).astype(np.int64)
    moved = now + np.sign(goal - now) * np.ceil(share * np.abs(goal - now)).astype(np.int64)
    snapped = edges[np.clip(moved, 0, len(edges) - 1)]
    ok = np.all(np.diff(np.concatenate([[edges[0]], snapped, [edges[-1]]])) >= min_width - 1e-12)
    return snapped if ok else np.asarray(target, dtype=np.float64)


def _on_lattice(x, edges, up):
    """The first edge at or above x (up) or the last at or below it."""
    k = np.searchsorted(edges, x - 1e-12 if up else x + 1e-12, side="left" if up else "right")
    k = int(np.clip(k if up else k - 1, 0, len(edges) - 1))
    return float(edges[k])
