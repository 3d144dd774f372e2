"""Geometry: tank walls whole and without holes on every face whatever dp, solids' faces where
the case puts them, hollow obstacles, fluid carved out of solids."""
import numpy as np

from taichisph.config.case import case_from_dict
from taichisph.geometry.particles import build_particles
from taichisph.geometry.shapes import BoxShape, TankShape


def test_tank_walls_are_whole_when_the_tank_is_not_a_multiple_of_dp():
    dp, layers = 0.1, 2
    walls = TankShape([0.0, 0.0], [1.0, 0.67], open_faces=[], layers=layers).boundary_points(dp)
    for axis, (lo, hi) in enumerate(((0.0, 1.0), (0.0, 0.67))):
        below = np.unique(np.round(walls[walls[:, axis] < lo, axis], 9))
        above = np.unique(np.round(walls[walls[:, axis] > hi, axis], 9))
        np.testing.assert_allclose(below, lo - (np.arange(layers)[::-1] + 0.5) * dp)
        np.testing.assert_allclose(above, hi + (np.arange(layers) + 0.5) * dp)
    assert not np.any(np.all((walls > 0) & (walls < [1.0, 0.67]), axis=1))  # none inside



def test_tank_walls_have_no_hole_where_the_tank_is_not_a_multiple_of_dp():
    """The 1.0 x 0.67 tank at dp 0.1: along every wall row the particles stand at most a little
    more than dp apart (the rows span the 0.67 m evenly, 7 of them 0.096 m apart), the corners'
    columns included; rows dp apart from the lower corner left a gap of 1.7 dp before the upper
    wall, a hole the water next to it sank through (test_mdbc.py)."""
    dp = 0.1
    size = [1.0, 0.67]
    walls = TankShape([0.0, 0.0], size, open_faces=[], layers=2).boundary_points(dp)
    for axis in (0, 1):
        across = 1 - axis
        rows = np.unique(np.round(walls[:, across], 9))
        for row in rows[(rows < 0) | (rows > size[across])]:  # the floor's, the lid's, the sides' layers
            along = np.sort(walls[np.isclose(walls[:, across], row), axis])
            assert np.diff(along).max() < 1.05 * dp, (axis, row)


def test_a_solid_box_that_is_not_a_multiple_of_dp_keeps_its_faces():
    """SPHERIC 2's box (0.161 x 0.403 x 0.161 m) at dp 0.03, filled and hollow: the outer rows stand
    half a row inside each face, on both sides of every axis, the rows at most dp (1 + 1/(2n))
    apart, so the mirror nodes of mDBC (across the box's faces) lie as far out as the particles lie
    in. On rows dp apart from min the box came out 0.15 m tall, its top and front 11 mm short."""
    dp, lo, hi = 0.03, np.array([0.6635, 0.295, 0.0]), np.array([0.8245, 0.698, 0.161])
    for layers in (None, 1):
        pts = BoxShape(lo, hi, layers).boundary_points(dp)
        for axis in range(3):
            rows = np.unique(np.round(pts[:, axis], 9))
            n = len(rows)
            assert n == round((hi[axis] - lo[axis]) / dp)
            np.testing.assert_allclose([rows[0] - lo[axis], hi[axis] - rows[-1]], 0.5 * np.diff(rows).mean(), rtol=1e-6)
            assert np.diff(rows).max() <= dp * (1 + 0.5 / n)
        if layers:
            assert len(pts) == 5 * 13 * 5 - 3 * 11 * 3  # the outer shell of 5 x 13 x 5 rows

def test_open_face_and_hollow_obstacle_and_carved_fluid():
    raw = {"dim": 2, "dp": 0.1, "domain": {"min": [0, 0], "max": [2, 2]}, "time": {"end": 1},
           "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2, 1]}}},
                        {"boundary": {"tank": {"min": [0, 0], "max": [2, 2]}, "open": "top", "layers": 2}},
                        {"boundary": {"box": {"min": [0.5, 0], "max": [1.5, 0.8]}, "layers": 1}}]}
    p = build_particles(case_from_dict(raw))
    tank, block, fluid = p.pos[p.body == 1], p.pos[p.body == 2], p.pos[p.kind == 0]
    assert tank[:, 1].max() < 2.0  # no lid
    assert len(block) == 10 * 8 - 8 * 6  # the outer ring of a 10 x 8 lattice
    inside_block = np.all((fluid > [0.5, 0.0]) & (fluid < [1.5, 0.8]), axis=1)
    assert not inside_block.any() and len(fluid) == 20 * 10 - 10 * 8
