"""Terrain from a grid of heights: the ground's layers lie under the surface within layers dp of
it (normal to the slope), water poured over it keeps above it, CSV and .npy grids agree, and bad
files get key-named errors."""
import numpy as np
import pytest

from taichisph.case import CaseError, case_from_dict
from taichisph.geometry import FLUID, build_particles


def case2d(terrain, fluid_top=0.3, dp=0.02, layers=3, **entry):
    return case_from_dict({
        "dim": 2, "dp": dp, "domain": {"min": [0, 0], "max": [2.0, 0.6]}, "time": {"end": 1},
        "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2.0, fluid_top]}}},
                     {"boundary": {"terrain": terrain, "layers": layers, **entry}, "name": "beach"}]})


def write_csv(path, columns, header="x,z"):
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="")
    return str(path)


def test_flat_ground_is_the_box_of_its_layers(tmp_path):
    x = np.linspace(0.0, 2.0, 5)
    ground = write_csv(tmp_path / "flat.csv", [x, np.full(5, 0.2)])
    p = build_particles(case2d({"file": ground}))
    from_terrain = p.pos[p.body == 1]
    box = case_from_dict({"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [2.0, 0.6]}, "time": {"end": 1},
                          "geometry": [{"fluid": {"box": {"min": [0, 0.2], "max": [2.0, 0.3]}}},
                                       {"boundary": {"box": {"min": [0, 0.14], "max": [2.0, 0.2]}}}]})
    q = build_particles(box)
    np.testing.assert_allclose(from_terrain, q.pos[q.body == 1], atol=1e-12)
    np.testing.assert_allclose(p.pos[p.kind == FLUID], q.pos[q.kind == FLUID], atol=1e-12)   # none below it


def test_a_slope_has_its_layers_normal_to_it_and_the_water_above_it(tmp_path):
    slope, dp, layers = 0.5, 0.02, 3
    x = np.array([0.0, 0.8, 2.0])
    z = np.array([0.05, 0.05, 0.05 + slope * 1.2])          # flat, then rising 1 in 2
    ground = write_csv(tmp_path / "beach.csv", [x, z])
    p = build_particles(case2d({"file": ground}, dp=dp, layers=layers))
    beach, fluid = p.pos[p.body == 1], p.pos[p.kind == FLUID]
    surface = np.interp(beach[:, 0], x, z)
    on_slope = beach[:, 0] > 0.85
    normal_depth = (surface - beach[:, 1]) / np.sqrt(1 + slope ** 2)
    assert normal_depth.min() > 0
    assert normal_depth[on_slope].max() <= layers * dp + 1e-12
    # thick enough to hold the water: measured vertically, 3 dp would reach only 3 dp cos(slope) =
    # 2.68 dp normal to it
    assert normal_depth[on_slope].max() > (layers - 0.25) * dp
    assert np.all(fluid[:, 1] >= np.interp(fluid[:, 0], x, z))
    gaps = np.linalg.norm(fluid[:, None, :] - beach[None, :, :], axis=2).min()
    assert gaps == pytest.approx(dp)                             # one lattice: dp from the ground


def test_an_npy_grid_and_a_csv_of_the_same_heights_make_the_same_ground(tmp_path):
    xs, ys = np.linspace(0.0, 1.0, 6), np.linspace(0.0, 0.6, 4)
    heights = 0.1 + 0.1 * xs[None, :] + 0.05 * np.sin(3 * ys[:, None])   # [y, x]
    np.save(tmp_path / "bed.npy", heights)
    gx, gy = np.meshgrid(xs, ys)
    csv = write_csv(tmp_path / "bed.csv", [gx.ravel(), gy.ravel(), heights.ravel()], header="x,y,z")

    def ground(terrain):
        case = case_from_dict({"dim": 3, "dp": 0.04, "domain": {"min": [0, 0, 0], "max": [1.0, 0.6, 0.6]},
                               "time": {"end": 1},
                               "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [1.0, 0.6, 0.3]}}},
                                            {"boundary": {"terrain": terrain, "layers": 2}}]})
        p = build_particles(case)
        return p.pos[p.body == 1], p.pos[p.kind == FLUID]
    a, fa = ground({"file": str(tmp_path / "bed.npy"), "origin": [0.0, 0.0], "spacing": [0.2, 0.2]})
    b, fb = ground({"file": csv})
    assert len(a) > 100
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(fa, fb)
    # bilinear between the nodes: every ground particle under the surface and within 2 dp of it
    # vertically (slopes here are below 1 in 5), the water over it

    def surface(points):
        rows = np.array([np.interp(points[:, 0], xs, row) for row in heights])   # along x on each y row
        return np.array([np.interp(y, ys, rows[:, k]) for k, y in enumerate(points[:, 1])])
    depth = surface(a) - a[:, 2]
    assert depth.min() > 0 and depth.max() <= 2 * 0.04 * np.sqrt(1 + 0.2 ** 2) + 1e-12
    assert np.all(fa[:, 2] >= surface(fa))


def test_bad_terrain_input_names_the_key(tmp_path):
    def fails(terrain, match, **entry):
        with pytest.raises(CaseError, match=match):
            case2d(terrain, **entry)
    fails({"file": str(tmp_path / "none.csv")}, r"'geometry\[1\]\.boundary\.terrain\.file'.*an existing terrain file")
    holes = write_csv(tmp_path / "holes.csv", [[0, 1, 0, 1, 0], [0, 0, 1, 1, 2], [0.1] * 5], header="x,y,z")
    with pytest.raises(CaseError, match=r"terrain\.file'.*one row per node of a grid \(1 of its 6 nodes missing"):
        case_from_dict({"dim": 3, "dp": 0.1, "domain": {"min": [0, 0, 0], "max": [1, 2, 1]}, "time": {"end": 1},
                        "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [1, 2, 0.5]}}},
                                     {"boundary": {"terrain": {"file": holes}}}]})
    three = write_csv(tmp_path / "three.csv", [[0, 1], [0, 1], [0, 1]], header="x,y,z")
    fails({"file": three}, r"terrain\.file'.*rows of 2 numbers \(x, z\)")
    np.save(tmp_path / "h.npy", np.zeros(5))
    fails({"file": str(tmp_path / "h.npy")}, r"terrain\.origin'.*for an \.npy terrain")
    fails({"file": str(tmp_path / "h.npy"), "origin": [0], "spacing": [-1]}, r"terrain\.spacing'.*> 0")
    fails({"file": write_csv(tmp_path / "t.csv", [[0, 1], [0.1, 0.1]]), "origin": [0]}, r"terrain\.origin'.*no origin")
    far = write_csv(tmp_path / "far.csv", [[5, 6], [0.1, 0.1]])
    fails({"file": far}, r"terrain\.file'.*reaches into the domain")
    fails({"file": write_csv(tmp_path / "ok.csv", [[0, 2], [0.1, 0.1]])}, r"boundary\.layers'.*no layers on a solid terrain",
          solid=True)
