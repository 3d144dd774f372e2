"""Boxes over several axes (parallel/grid.py): the grid of least cut area, each rank's halo against
a count of lattice points, and the surface-over-volume fall of the halo that slabs do not have."""
import itertools
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from taichisph.parallel.grid import choose_grid, cut_area, grids, halo_report, halo_volumes


def test_grids_are_every_factorisation_and_keep_uncut_axes_whole():
    assert sorted(grids(12, 2)) == [(1, 12), (2, 6), (3, 4), (4, 3), (6, 2), (12, 1)]
    assert all(int(np.prod(g)) == 8 for g in grids(8, 3)) and len(grids(8, 3)) == 10
    assert grids(6, 3, cuttable=(0, 1)) == [(1, 6, 1), (2, 3, 1), (3, 2, 1), (6, 1, 1)]


def test_the_grid_follows_the_regions_shape():
    """A square basin is cut into squares, a long channel into slabs, a wide shallow basin not
    across its depth until the plan is cut as far as it goes; a periodic axis costs one cut more."""
    assert choose_grid(16, [4.0, 4.0, 0.4], 0.1) == (4, 4, 1)
    assert choose_grid(16, [40.0, 1.0, 0.4], 0.1) == (16, 1, 1)
    assert choose_grid(8, [2.0, 2.0, 2.0], 0.1) == (2, 2, 2)
    assert choose_grid(4, [4.0, 4.0], 0.1) == (2, 2)
    assert choose_grid(2, [1.0, 1.0], 0.1) == (2, 1)  # a tie: the earlier axis
    assert choose_grid(2, [1.0, 1.0], 0.1, periodic=(0,)) == (1, 2)
    assert cut_area((4, 1), [1.0, 2.0], periodic=(0,)) == 4 * 2.0
    assert cut_area((4, 1), [1.0, 2.0]) == 3 * 2.0


def test_no_box_is_thinner_than_the_halo():
    """Where squares would be thinner than min_width along an axis, fewer cuts go along it;
    where nothing fits, the error says what was asked."""
    assert choose_grid(16, [4.0, 1.0], 0.3) == (8, 2)  # (4, 4) would be 0.25 m along y
    with pytest.raises(ValueError, match="no grid of 64 boxes at least 0.3 m"):
        choose_grid(64, [4.0, 1.0], 0.3)


def lattice_halos(grid, extent, width, cells_per_width=10):
    """Each box's halo counted on a lattice fine enough that every box edge and every halo edge
    falls on a cell boundary: the cells within `width` of the box (L-infinity) that lie in the
    region outside the box, times the cell volume."""
    cell = width / cells_per_width
    counts = [int(round(e / cell)) for e in extent]
    centres = np.stack(np.meshgrid(*[(np.arange(n) + 0.5) * cell for n in counts], indexing="ij"), -1)
    centres = centres.reshape(-1, len(extent))
    box = np.asarray(extent) / np.asarray(grid)
    volumes = []
    for index in itertools.product(*(range(g) for g in grid)):
        lo, hi = np.asarray(index) * box, (np.asarray(index) + 1) * box
        outside = np.any((centres < lo) | (centres > hi), axis=1)
        near = np.all((centres > lo - width) & (centres < hi + width), axis=1)
        volumes.append((outside & near).sum() * cell ** len(extent))
    return np.array(volumes)


@pytest.mark.parametrize("grid, extent", [((4, 1), [2.0, 1.0]), ((3, 2), [1.5, 1.0]), ((2, 2, 2), [1.0, 1.0, 1.0])])
def test_each_ranks_halo_is_the_shell_its_neighbours_fill(grid, extent):
    """Faces, edges and corners: the shell on the sides with a neighbour is what a count of the
    lattice cells near each box, in the region and outside the box, gives (to rounding)."""
    width = 0.1
    np.testing.assert_allclose(halo_volumes(grid, extent, width), lattice_halos(grid, extent, width), rtol=1e-9)


def test_a_periodic_axis_gives_every_box_both_neighbours():
    volumes = halo_volumes((4, 1), [2.0, 1.0], 0.1, periodic=(0,))
    np.testing.assert_allclose(volumes, 2 * 0.1 * 1.0)
    assert halo_volumes((4, 1), [2.0, 1.0], 0.1)[0] == pytest.approx(0.1)


def test_a_grid_halo_falls_as_surface_over_volume_where_slabs_stay():
    """Water 4 m x 4 m x 0.4 m, halo 0.05 m: 16 slabs' busiest halo is two whole cross-sections,
    as at 64 slabs; a 4 x 4 grid's mean halo is under half the slabs' (0.415), its busiest box's
    half and its corners (4 w + 4 w^2 against 8 w per metre of depth, boxes 1 m wide: 0.525), and
    from 16 to 64 boxes the busiest box's halo falls as 1/sqrt(R) (its sides halve), but for its
    corners: (2 w + 4 w^2) / (4 w + 4 w^2) = 0.524."""
    extent, width, n = [4.0, 4.0, 0.4], 0.05, 1.0e6
    slabs16, slabs64 = (halo_report((r, 1, 1), extent, width, n) for r in (16, 64))
    grid16, grid64 = (halo_report(choose_grid(r, extent, width), extent, width, n) for r in (16, 64))
    assert slabs64["halo_max"] == pytest.approx(slabs16["halo_max"])
    assert (grid16["grid"], grid64["grid"]) == ((4, 4, 1), (8, 8, 1))
    assert grid16["halo_mean"] <= 0.5 * slabs16["halo_mean"]
    assert grid16["halo_max"] / slabs16["halo_max"] == pytest.approx((4 * width + 4 * width ** 2) / (8 * width))
    assert grid64["halo_max"] / grid16["halo_max"] == pytest.approx((2 * width + 4 * width ** 2) / (4 * width + 4 * width ** 2))


def test_the_halo_model_prints_slabs_and_grids():
    run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "halo_model.py"), "--ranks", "16", "1024"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "16 x 1 x 1" in run.stdout and "4 x 4 x 1" in run.stdout
    assert "slabs thinner than the halo" in run.stdout  # 1,024 slabs of the oil rig's basin
