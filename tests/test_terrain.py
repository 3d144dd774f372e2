"""Terrain from a grid of heights: the ground's layers lie under the surface within layers dp of
it (normal to the slope), water poured over it keeps above it, CSV and .npy grids agree, and bad
files get key-named errors."""
import numpy as np
import pytest

from taichisph.config.case import CaseError, case_from_dict
from taichisph.geometry.particles import FLUID, build_particles


def case2d(terrain, fluid_top=0.3, dp=0.02, layers=3, physics=None, **entry):
    return case_from_dict({
        "dim": 2, "dp": dp, "domain": {"min": [0, 0], "max": [2.0, 0.6]}, "time": {"end": 1},
        **({"physics": physics} if physics else {}),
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


def test_under_mdbc_the_ground_mirrors_across_its_surface(tmp_path):
    """A plane slope z = 0.05 + 0.2 x: each particle within the kernel's reach of the surface has
    its mirror node across it, the midpoint on the surface and the offset along its normal
    (-0.2, 1); those deeper keep dynamic boundaries (no mirror)."""
    ground = write_csv(tmp_path / "plane.csv", [np.array([0.0, 2.0]), np.array([0.05, 0.45])])
    p = build_particles(case2d({"file": ground}, fluid_top=0.55, layers=4, physics={"boundary": "mdbc"}))
    beach = p.body == 1
    pos, wall = p.pos[beach], p.wall[beach]
    reach = 2 * np.sqrt(2) * 0.02
    depth = (0.05 + 0.2 * pos[:, 0] - pos[:, 1]) / np.sqrt(1 + 0.2 ** 2)
    near = depth < reach - 1e-9
    assert near.sum() > 100 and np.all(np.linalg.norm(wall[~near], axis=1) == 0)
    middle = pos[near] + 0.5 * wall[near]
    np.testing.assert_allclose(middle[:, 1], 0.05 + 0.2 * middle[:, 0], atol=1e-12)
    np.testing.assert_allclose(wall[near, 0] / wall[near, 1], -0.2, rtol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(wall[near], axis=1), 2 * depth[near], rtol=1e-9)



@pytest.mark.slow
@pytest.mark.parametrize("wall_velocity", ["free_slip", "body"])
def test_water_slides_over_free_slip_ground(tmp_path, wall_velocity):
    """A layer of water 0.2 m deep set sliding at 1 m/s over flat ground under mDBC (artificial
    viscosity alpha 0.1, whose effective viscosity alpha h c0 / 8 spreads a boundary layer some
    2 dp thick in 0.15 s): free-slip ground shows the water its own velocity along the surface,
    through the ground's mirror nodes, so the bottom two rows move with the water above them
    (within 2 %; the layer as a whole slows by 2 % as its ends spread); ground that shows its own
    velocity (0) holds them back by some 40 %. (A box floor in its place gives the same to 6
    digits.)"""
    import taichisph as ts

    ground = write_csv(tmp_path / "flat.csv", [np.array([0.0, 2.0]), np.array([0.1, 0.1])])
    raw = {"dim": 2, "dp": 0.02, "domain": {"min": [0, 0], "max": [2.0, 0.6]}, "time": {"end": 0.15},
           "physics": {"boundary": "mdbc", "wall_velocity": wall_velocity},
           "solver": {"threads": 2},
           "geometry": [{"fluid": {"box": {"min": [0.2, 0.1], "max": [1.2, 0.3]}, "velocity": [1.0, 0.0]}},
                        {"boundary": {"terrain": {"file": ground}, "layers": 4}, "name": "ground"}],
           "output": {"dir": str(tmp_path / "out"), "vtk": False, "hdf5": False, "frames": False, "progress_every": 0}}
    sim = ts.Simulation(case_from_dict(raw))
    sim.run()
    p = sim.particles()
    x, z = p["pos"][:, 0], p["pos"][:, 1]
    middle = (p["kind"] == 0) & (x > 0.6) & (x < 1.0)  # away from the layer's spreading ends
    bottom, above = p["vel"][middle & (z < 0.14), 0].mean(), p["vel"][middle & (z > 0.18), 0].mean()
    if wall_velocity == "free_slip":
        assert bottom == pytest.approx(above, rel=0.02)
    else:
        assert bottom < 0.8 * above
