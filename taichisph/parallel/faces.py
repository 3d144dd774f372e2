"""The faces along one cut axis of a multi-process run (pure numpy): where they go, and which
interval between them a coordinate falls in.

Along an axis cut into n boxes, box i holds the coordinates with faces[i-1] <= x < faces[i]
(faces[-1] = -inf, faces[n-1] = +inf): n boxes have n-1 inner faces. The faces are placed so that
every box carries the same share of a weight (Domínguez et al. 2015, "Optimisation and SPH
tricks", section 5: the particle count, or the particles weighted by the measured time per
particle of their rank), on a lattice of `step` (dp/2), and no box is thinner than `min_width`
(the halo), so that a halo only ever comes from the next boxes (plan.py).
"""

import numpy as np

# Halo width, in h: the support 2h plus a margin for motion within a step. Between the NL that
# chooses the ghosts and the last PI of the step a particle moves at most |v| dt <= CFL h |v| / c
# <= 0.02 h (the time step's sound term uses c >= 10 max|v|), two particles 0.04 h closer.
HALO_WIDTH = 2.2


def owners(coords, faces):
    """The interval between `faces` (0 .. len(faces)) that each coordinate falls in."""
    return np.searchsorted(np.asarray(faces), np.asarray(coords), side="right")


def balanced_faces(coords, weights, parts, lo, hi, step, min_width):
    """`parts` - 1 inner faces between lo and hi that split the total weight of the points at
    `coords` into `parts` equal shares, each face on the lattice lo + k step, each box at least `min_width`
    wide (the outermost boxes measured from lo and hi). `coords` and `weights` may hold any
    points (the caller sums histograms over ranks with `histogram` instead, see below)."""
    edges, hist = histogram(coords, weights, lo, hi, step)
    return faces_from_histogram(edges, hist, parts, min_width)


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


def faces_from_histogram(edges, hist, parts, min_width):
    """Inner faces at the bin edges where the cumulative weight comes nearest to k/parts of the
    total (k = 1 .. parts - 1), then pushed apart to `min_width`: forward from lo, back from hi."""
    if parts == 1:
        return np.zeros(0)
    span = edges[-1] - edges[0]
    if span < parts * min_width:
        raise ValueError(f"{parts} boxes of at least {min_width:.4g} m do not fit in "
                         f"{span:.4g} m along the axis")
    cumulative = np.concatenate([[0.0], np.cumsum(hist)])
    total = cumulative[-1]
    if total <= 0:
        targets = edges[0] + span * np.arange(1, parts) / parts
    else:
        shares = total * np.arange(1, parts) / parts
        above = np.searchsorted(cumulative, shares, side="left").clip(1, len(edges) - 1)
        nearer_below = shares - cumulative[above - 1] < cumulative[above] - shares
        targets = edges[np.where(nearer_below, above - 1, above)]
    faces = np.asarray(targets, dtype=np.float64)
    for k in range(parts - 1):  # forward: each box at least min_width from the one below
        low = (faces[k - 1] if k else edges[0]) + min_width
        faces[k] = max(faces[k], _on_lattice(low, edges, up=True))
    for k in range(parts - 2, -1, -1):  # back: room for the boxes above
        high = (faces[k + 1] if k < parts - 2 else edges[-1]) - min_width
        faces[k] = min(faces[k], _on_lattice(high, edges, up=False))
    return faces


def relax_faces(faces, target, share, edges, min_width):
    """Faces moved `share` of the way to `target` in whole lattice steps, at least one step when
    the target is elsewhere; where that would leave a box thinner than min_width, the target."""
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
