"""Boxes over two or three axes for R ranks (pure numpy): the grid R = Rx x Ry (x Rz) that cuts
a region with the least cut surface, and the halo each rank's box takes from its neighbours,
against slabs (R x 1 x 1). Domínguez et al. 2015 ("Optimisation and SPH tricks", future work):
slabs suit narrow domains; on a wide one each slab's halo is a whole cross-section, so the
communication per rank stays while the work per rank falls as 1/R.

A rank's box is its share of the region's extent; its halo is the shell `width` thick around the
box on the sides that have a neighbour (faces, edges and corners: the neighbours across an edge
or a corner send theirs too). On a periodic axis cut into two boxes or more every box has both
neighbours. A run cuts the grid chosen here (plan.py); tools/halo_model.py models it against slabs."""
import itertools

import numpy as np


def grids(ranks, dim, cuttable=None):
    """Every grid of `dim` whole numbers whose product is `ranks`, 1 along an axis not in
    `cuttable` (default: every axis), in a fixed order."""
    cuttable = range(dim) if cuttable is None else cuttable
    divisors = [d for d in range(1, ranks + 1) if ranks % d == 0]
    found = []
    for grid in itertools.product(divisors, repeat=dim):
        if int(np.prod(grid)) == ranks and all(g == 1 or a in cuttable for a, g in enumerate(grid)):
            found.append(tuple(grid))
    return found


def cut_area(grid, extent, periodic=()):
    """The area of the cuts that split a box of `extent` into `grid`: per axis, its number of
    cuts (one more across a periodic wrap) times the cross-section it cuts."""
    extent = np.asarray(extent, dtype=np.float64)
    total = 0.0
    for a, parts in enumerate(grid):
        cuts = parts if (a in periodic and parts > 1) else parts - 1
        total += cuts * float(np.prod(np.delete(extent, a)))
    return total


def choose_grid(ranks, extent, min_width, periodic=(), cuttable=None):
    """The grid of `ranks` boxes over a region of `extent` with the least cut area whose boxes
    are each at least `min_width` across every axis it cuts (so that a halo comes only from the
    next boxes); ties go to the grid with more boxes along the earlier axes. ValueError where
    no grid fits."""
    extent = np.asarray(extent, dtype=np.float64)
    fitting = [g for g in grids(ranks, len(extent), cuttable)
               if all(parts == 1 or extent[a] / parts >= min_width for a, parts in enumerate(g))]
    if not fitting:
        raise ValueError(f"no grid of {ranks} boxes at least {min_width:.4g} m across fits in "
                         f"{' x '.join(f'{e:.4g}' for e in extent)} m")
    return min(fitting, key=lambda g: (cut_area(g, extent, periodic), tuple(-p for p in g)))


def halo_volumes(grid, extent, width, periodic=()):
    """The volume (area in 2D) of each rank's halo, ranks in C order over the grid: the shell
    `width` thick around its box on each side with a neighbour."""
    extent = np.asarray(extent, dtype=np.float64)
    box = extent / np.asarray(grid, dtype=np.float64)
    volumes = []
    for index in itertools.product(*(range(parts) for parts in grid)):
        sides = [(parts > 1 and (a in periodic or i > 0)) + (parts > 1 and (a in periodic or i < parts - 1))
                 for a, (i, parts) in enumerate(zip(index, grid))]
        volumes.append(float(np.prod(box + width * np.asarray(sides)) - np.prod(box)))
    return np.array(volumes)


def halo_report(grid, extent, width, particles, periodic=()):
    """What `grid` costs over a region of `extent` holding `particles` spread evenly: a dict of
    the grid, each rank's own particles, its halo's (mean and largest), and the ghosts per own
    particle on the busiest rank."""
    volumes = halo_volumes(grid, extent, width, periodic)
    density = particles / float(np.prod(extent))
    own = particles / int(np.prod(grid))
    return {"grid": tuple(grid), "own": own, "halo_mean": float(volumes.mean() * density),
            "halo_max": float(volumes.max() * density), "ratio_max": float(volumes.max() * density / own)}
