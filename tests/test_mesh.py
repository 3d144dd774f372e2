"""Geometry from mesh files: the inside of a closed surface against the analytic solid (sphere,
box, a transformed box), the shell's depth, robustness to small holes and to rays through edges,
water poured around a mesh pier, and the key-named errors."""
import math
import warnings

import meshio
import numpy as np
import pytest

from taichisph.config.case import CaseError, case_from_dict
from taichisph.geometry.particles import FLUID, build_particles
from taichisph.geometry.mesh import rotation_matrix
from taichisph.geometry.primitives import box_surface, cylinder_surface, icosphere


def write(path, surface, binary=True):
    vertices, triangles = surface
    meshio.write(str(path), meshio.Mesh(vertices, [("triangle", triangles)]), binary=binary)
    return str(path)


def case3d(geometry, dp=0.05, size=(1.0, 1.0, 1.0), **extra):
    raw = {"dim": 3, "dp": dp, "domain": {"min": [0, 0, 0], "max": list(size)}, "time": {"end": 0.5},
           "physics": {"hswl": 0.5}, "geometry": geometry, **extra}
    return case_from_dict(raw)


def body_points(case, index):
    p = build_particles(case)
    return p.pos[p.body == index]


def sorted_rows(points):
    return points[np.lexsort(points.T[::-1])]


def test_a_closed_sphere_fills_its_volume_and_its_shell_lies_within_layers_of_the_surface(tmp_path):
    r, dp, layers, centre = 0.2, 0.01, 3, np.array([0.5, 0.5, 0.5])   # r / dp = 20
    sphere = write(tmp_path / "sphere.stl", icosphere(5, r, centre))
    fluid = body_points(case3d([{"fluid": {"mesh": {"file": sphere}}}], dp=dp), 0)
    assert len(fluid) * dp ** 3 == pytest.approx(4 / 3 * math.pi * r ** 3, rel=0.01)
    shell = body_points(case3d([{"fluid": {"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]}}},
                                {"boundary": {"mesh": {"file": sphere}, "layers": layers}}], dp=dp), 1)
    depth = r - np.linalg.norm(shell - centre, axis=1)
    assert depth.min() > 0 and depth.max() <= layers * dp + dp / 2
    # and whole: every lattice point inside the sphere deeper than (layers - 1) dp is left out, none nearer
    assert len(shell) == pytest.approx(np.count_nonzero(np.linalg.norm(fluid - centre, axis=1) > r - layers * dp),
                                       rel=0.03)


@pytest.mark.parametrize("entry", [{"fluid": {}}, {"boundary": {}}, {"boundary": {"layers": 2}}])
def test_a_box_written_as_stl_gives_the_particles_of_the_same_box_entry(tmp_path, entry):
    lo, hi = [0.2, 0.1, 0.0], [0.6, 0.45, 0.3]   # faces on the lattice: rays meet its faces' diagonals
    stl = write(tmp_path / "box.stl", box_surface(lo, hi))
    role = next(iter(entry))
    water = [] if role == "fluid" else [{"fluid": {"box": {"min": [0.7, 0.7, 0], "max": [1, 1, 0.2]}}}]

    def shape(kind):
        return [*water, {role: {kind: {"file": stl} if kind == "mesh" else {"min": lo, "max": hi},
                                **entry[role]}}]
    from_box = body_points(case3d(shape("box")), len(water))
    from_mesh = body_points(case3d(shape("mesh")), len(water))
    assert len(from_mesh) == len(from_box) > 0
    np.testing.assert_allclose(sorted_rows(from_mesh), sorted_rows(from_box), rtol=0, atol=1e-12)


def test_a_box_written_as_stl_gets_the_mirror_nodes_of_the_same_box_entry(tmp_path):
    """Under mDBC a mesh's particles mirror across the surface's nearest points: a hollow box as
    STL, standing on a tank's floor in water, gets the offsets of the box entry to the file's
    float32 rounding, those on an edge's diagonal through the edge; through the bottom face (it
    rests on the floor) only a few of the bottom row, whose other faces within the kernel's reach
    are blocked too (geometry/walls.py: then the nearest face stands). (Deep inside a solid block, where
    two faces are equally near and the way through their edge is beyond the kernel's reach,
    either face is as good: the two entries may choose differently there.)"""
    lo, hi = [0.2, 0.1, 0.0], [0.7, 0.55, 0.45]  # 10 x 9 x 9 dp: four layers (mDBC's least, 2h) leave it hollow
    layers = 4
    stl = write(tmp_path / "box.stl", box_surface(lo, hi))

    def wall_offsets(shape):
        case = case3d([{"fluid": {"box": {"min": [0, 0, 0], "max": [1, 1, 0.5]}}},
                       {"boundary": {"tank": {"min": [0, 0, 0], "max": [1, 1, 1]}, "open": "top"}},
                       {"boundary": {**shape, "layers": layers}}], physics={"hswl": 0.5, "boundary": "mdbc"})
        p = build_particles(case)
        mine = p.body == 2
        order = np.lexsort(p.pos[mine].T[::-1])
        return p.pos[mine][order], p.wall[mine][order]

    box_pos, box_wall = wall_offsets({"box": {"min": lo, "max": hi}})
    mesh_pos, mesh_wall = wall_offsets({"mesh": {"file": stl}})
    np.testing.assert_allclose(mesh_pos, box_pos, rtol=0, atol=1e-12)
    np.testing.assert_allclose(mesh_wall, box_wall, rtol=0, atol=1e-7)
    assert np.count_nonzero(np.linalg.norm(mesh_wall, axis=1)) > 0.5 * len(mesh_wall)
    edge = np.isclose(mesh_pos[:, 0], 0.225) & np.isclose(mesh_pos[:, 1], 0.125) & (mesh_pos[:, 2] > 0.1)
    np.testing.assert_allclose(mesh_wall[edge][:, :2], -0.05, atol=1e-7)  # through the vertical edge
    down = mesh_wall[:, 2] < -1e-9
    assert down.sum() < 0.1 * len(mesh_wall)
    np.testing.assert_allclose(mesh_wall[down], np.column_stack([0 * mesh_pos[down, :2], -2 * mesh_pos[down, 2]]),
                               atol=1e-7)


@pytest.mark.slow
def test_a_mesh_spheres_mirror_nodes_lie_across_its_surface_along_the_radius(tmp_path):
    """A sphere's shell under mDBC: each particle within the kernel's reach of the surface has its
    node across the nearest facet, as far outside as it is inside: twice its depth to the facets'
    sag (r (1 - cos) of half an edge's angle, some 4e-5 m here), along the radius to the facets'
    tilt (about a degree); the rest have none. (A sum of the feet on two neighbouring facets, as
    if at a corner, would be twice as long.)"""
    r, dp, centre = 0.2, 0.02, np.array([0.5, 0.5, 0.5])
    sphere = write(tmp_path / "sphere.stl", icosphere(5, r, centre))
    case = case3d([{"fluid": {"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]}}},
                   {"boundary": {"mesh": {"file": sphere}, "layers": 4}}], dp=dp,
                  physics={"hswl": 0.1, "boundary": "mdbc"})
    p = build_particles(case)
    shell, wall = p.pos[p.body == 1], p.wall[p.body == 1]
    radial = (shell - centre) / np.linalg.norm(shell - centre, axis=1)[:, None]
    depth = r - np.linalg.norm(shell - centre, axis=1)
    reach = 2 * case.physics.coefh * math.sqrt(3) * dp
    near, far = depth < reach - 1e-4, depth > reach + 1e-4
    assert near.sum() > 0.5 * len(shell) and far.any()
    length = np.linalg.norm(wall[near], axis=1)
    assert np.abs(length - 2 * depth[near]).max() < 2e-4
    cosine = np.einsum("ij,ij->i", wall[near], radial[near]) / length
    assert cosine.min() > math.cos(math.radians(2))
    assert not wall[far].any()


def test_a_scaled_rotated_translated_mesh_gives_the_transformed_shape(tmp_path):
    # a 1 x 2 x 0.5 box at the origin, scaled to 0.3, turned 20 degrees about x and 30 about z, moved
    stl = write(tmp_path / "unit.stl", box_surface([0, 0, 0], [1.0, 2.0, 0.5]), binary=False)
    scale, angles, shift = 0.3, [20.0, 0.0, 30.0], np.array([0.5, 0.2, 0.3])
    got = body_points(case3d([{"fluid": {"mesh": {"file": stl, "transform": {
        "scale": scale, "rotate": angles, "translate": shift.tolist()}}}}], dp=0.02), 0)
    # the analytic shape: lattice points whose pre-image lies in the box
    axes = [0.01 + 0.02 * np.arange(50)] * 3
    lattice = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    back = (lattice - shift) @ rotation_matrix(angles) / scale     # R^-1 = R^T, applied to rows
    margin = 1e-9
    expected = lattice[np.all((back > margin) & (back < [1.0 - margin, 2.0 - margin, 0.5 - margin]), axis=1)]
    assert len(got) == len(expected) > 1000
    np.testing.assert_allclose(sorted_rows(got), sorted_rows(expected), atol=1e-12)


def test_small_holes_do_not_change_the_inside_and_are_named_in_a_warning(tmp_path):
    vertices, triangles = icosphere(4, 0.2, (0.5, 0.5, 0.5))
    whole = write(tmp_path / "whole.stl", (vertices, triangles))
    holed = write(tmp_path / "holed.stl", (vertices, np.delete(triangles, [10, 400, 2000, 3000], axis=0)))
    water = {"fluid": {"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]}}}
    expected = body_points(case3d([water, {"boundary": {"mesh": {"file": whole}, "solid": True}}], dp=0.02), 1)
    with pytest.warns(UserWarning, match="12 edges belong to one triangle"):
        case = case3d([water, {"boundary": {"mesh": {"file": holed}, "solid": True}}], dp=0.02)
    np.testing.assert_array_equal(sorted_rows(body_points(case, 1)), sorted_rows(expected))


def test_degenerate_triangles_are_skipped_with_a_warning(tmp_path):
    vertices, triangles = box_surface([0.2, 0.2, 0.2], [0.6, 0.6, 0.6])
    middle = 0.5 * (vertices[4] + vertices[5])            # halfway along an edge of the top face
    sliver = np.array([[4, 8, 5]])                         # three points on one line: no area
    stl = write(tmp_path / "sliver.stl", (np.concatenate([vertices, [middle]]), np.concatenate([triangles, sliver])))
    with pytest.warns(UserWarning, match="1 triangles of zero area skipped"):
        case = case3d([{"fluid": {"mesh": {"file": stl}}}])
    assert len(body_points(case, 0)) == 8 ** 3


@pytest.mark.slow
def test_water_poured_around_a_mesh_pier_stays_out_of_it(tmp_path):
    import taichisph as ts

    pier = write(tmp_path / "pier.stl", cylinder_surface([0.45, 0.3, 0.0], [0.45, 0.3, 0.5], 0.12, 40))
    raw = {"dim": 3, "dp": 0.04, "domain": {"min": [0, 0, 0], "max": [0.9, 0.6, 0.6]},
           "physics": {"hswl": 0.36}, "time": {"end": 0.25},
           "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [0.9, 0.6, 0.36]}}, "name": "water"},
                        {"boundary": {"tank": {"min": [0, 0, 0], "max": [0.9, 0.6, 0.6]}, "open": "top"}},
                        {"boundary": {"mesh": {"file": pier}}, "name": "pier"}]}
    case = case_from_dict(raw)
    start = build_particles(case)
    fluid0 = start.pos[start.kind == FLUID]
    assert not case.geometry[2].shape.covers(fluid0, case.dp).any()
    assert len(fluid0) < 22 * 15 * 9 - 0.8 * math.pi * 0.12 ** 2 * 0.36 / 0.04 ** 3  # the pier took its share
    sim = ts.Simulation(case, outputs=False)
    sim.run()
    end = sim.particles()
    fluid = end["pos"][end["kind"] == FLUID]
    assert len(fluid) == len(fluid0)
    # The lattice points next to the surface start up to dp/10 outside it, and the water settles
    # against the pier's particles by about dp/40: none may be inside by dp/4 or more, nor closer
    # than dp/2 to a particle of the pier.
    from taichisph.geometry.shapes import MeshShape
    inner = MeshShape(*cylinder_surface([0.45, 0.3, -0.01], [0.45, 0.3, 0.49], 0.12 - 0.01, 40), case.domain.min, layers=1)
    assert not inner.covers(fluid, case.dp).any()
    pier_particles = end["pos"][end["body"] == 2]
    gaps = np.linalg.norm(fluid[:, None, :] - pier_particles[None, :, :], axis=2).min()
    assert gaps > 0.5 * case.dp


def test_bad_mesh_input_names_the_key_and_the_file(tmp_path):
    water = {"fluid": {"box": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}}}

    def fails(entry, match, dim=3):
        with pytest.raises(CaseError, match=match):
            if dim == 3:
                case3d([water, entry])
            else:
                case_from_dict({"dim": 2, "dp": 0.05, "domain": {"min": [0, 0], "max": [1, 1]},
                                "time": {"end": 1}, "geometry": [entry]})

    fails({"boundary": {"mesh": {"file": str(tmp_path / "absent.stl")}}},
          r"'geometry\[1\]\.boundary\.mesh\.file'.*absent\.stl.*an existing mesh file")
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"\x00\x01 this is not a mesh" * 3)
    fails({"boundary": {"mesh": {"file": str(garbage)}}}, r"mesh\.file'.*garbage\.stl.*a mesh file meshio can read")
    lines = tmp_path / "lines.vtu"
    meshio.write(str(lines), meshio.Mesh(np.eye(3), [("line", np.array([[0, 1], [1, 2]]))]))
    fails({"boundary": {"mesh": {"file": str(lines)}}}, r"mesh\.file'.*a mesh with triangles.*line")
    far = write(tmp_path / "far.stl", box_surface([5, 5, 5], [6, 6, 6]))
    fails({"boundary": {"mesh": {"file": far}}}, r"'geometry\[1\]\.boundary\.mesh\.file'.*far\.stl.*reaches into the domain")
    fails({"fluid": {"mesh": {"file": far}}}, r"'geometry\[1\]\.fluid\.mesh'.*inside the domain")
    vertices, triangles = box_surface([0.1, 0.1, 0.1], [0.4, 0.4, 0.4])
    lid_off = write(tmp_path / "open.stl", (vertices, triangles[2:]))   # without the bottom face
    fails({"fluid": {"mesh": {"file": lid_off}}}, r"fluid\.mesh\.file'.*open\.stl.*closed surface.*4 of its edges")
    fails({"floating": {"mesh": {"file": lid_off}}, "density": 500},
          r"floating\.mesh\.file'.*closed surface for a floating body")
    fails({"boundary": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "solid": True}}, r"boundary\.solid'.*only on a mesh")
    box = write(tmp_path / "box.stl", box_surface([0.1, 0.1, 0.1], [0.4, 0.4, 0.4]))
    fails({"boundary": {"mesh": {"file": box}, "solid": True, "layers": 2}}, r"boundary\.layers'.*no layers on a solid")
    fails({"boundary": {"mesh": {"file": box, "transform": {"scale": -1}}}}, r"transform\.scale'.*> 0")
    fails({"boundary": {"mesh": {"file": box, "transform": {"rotate": [1, 2]}}}}, r"transform\.rotate'.*3 numbers")
    fails({"fluid": {"mesh": {"file": box}}}, r"'geometry\[0\]\.fluid\.mesh'.*a 3D case", dim=2)


def test_a_floating_mesh_is_a_filled_body(tmp_path):
    sphere = write(tmp_path / "ball.stl", icosphere(3, 0.1, (0.5, 0.5, 0.5)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        case = case3d([{"fluid": {"box": {"min": [0, 0, 0], "max": [1, 1, 0.3]}}},
                       {"floating": {"mesh": {"file": sphere}}, "density": 500, "name": "ball"}], dp=0.02)
    ball = body_points(case, 1)
    filled = body_points(case3d([{"fluid": {"mesh": {"file": sphere}}}], dp=0.02), 0)
    np.testing.assert_array_equal(sorted_rows(ball), sorted_rows(filled))   # all of it, not a shell


def test_a_ray_through_an_edge_or_a_vertex_crosses_the_surface_once():
    from taichisph.geometry.mesh import _crossings

    vertices, triangles = box_surface([0, 0, 0], [1, 1, 1])  # each face split along a diagonal
    s = np.linspace(0.0, 1.0, 11)[1:-1]
    on_diagonals = np.concatenate([np.column_stack([s, s]), np.column_stack([s, 1 - s])])
    on_the_centre = np.array([[0.5, 0.5]])                   # where both diagonals meet
    columns = np.unique(np.concatenate([on_diagonals, on_the_centre]), axis=0)
    col, along, sign = _crossings(vertices, triangles, 2, columns, 0.1)
    assert np.array_equal(np.bincount(col, minlength=len(columns)), np.full(len(columns), 2))
    assert np.array_equal(np.bincount(col, weights=sign), np.zeros(len(columns)))


def test_check_preview_writes_the_initial_particles_with_body_kind_and_outward_normals(tmp_path, capsys):
    import yaml

    from taichisph.cli import main

    write(tmp_path / "pier.stl", cylinder_surface([0.5, 0.3, 0.0], [0.5, 0.3, 0.45], 0.12, 40))
    case = {"dim": 3, "dp": 0.04, "domain": {"min": [0, 0, 0], "max": [1.0, 0.6, 0.6]}, "time": {"end": 1},
            "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [0.3, 0.6, 0.3]}}, "name": "water"},
                         {"boundary": {"tank": {"min": [0, 0, 0], "max": [1.0, 0.6, 0.6]}, "open": "top"}},
                         {"boundary": {"mesh": {"file": "pier.stl"}}, "name": "pier"}]}
    (tmp_path / "case.yaml").write_text(yaml.safe_dump(case))
    assert main(["check", str(tmp_path / "case.yaml"), "--preview", str(tmp_path / "preview.vtu")]) in (0, None)
    assert "preview.vtu" in capsys.readouterr().out
    data = meshio.read(tmp_path / "preview.vtu")
    body, kind, normal, pos = data.point_data["body"], data.point_data["kind"], data.point_data["normal"], data.points
    expected = build_particles(case_from_dict(case, source=str(tmp_path / "case.yaml")))
    assert len(pos) == expected.n and np.array_equal(np.bincount(body), np.bincount(expected.body))
    assert np.array_equal(kind[body == 0], np.zeros(expected.n_fluid))
    assert np.all(normal[kind == 0] == 0)
    # the pier's side: normals radial and outward (within 25 degrees: a radius of 3 dp is blocky on
    # the lattice); the tank floor's top row: up, into the tank
    # (its outer ring, further than the normals' reach of 4 dp from its ends)
    radial = pos[:, :2] - [0.5, 0.3]
    side = (body == 2) & (pos[:, 2] > 0.17) & (pos[:, 2] < 0.28) & (np.linalg.norm(radial, axis=1) > 0.07)
    radial = radial[side] / np.linalg.norm(radial[side], axis=1)[:, None]
    assert side.sum() > 40 and np.all((normal[side][:, :2] * radial).sum(axis=1) > 0.9)
    top_of_floor = (body == 1) & np.isclose(pos[:, 2], -0.02) & np.all((pos[:, :2] > 0.1) & (pos[:, :2] < 0.5), axis=1)
    assert top_of_floor.sum() > 20 and np.allclose(normal[top_of_floor], [0, 0, 1], atol=1e-6)


def test_the_bundled_jacket_is_what_its_script_writes(tmp_path):
    import importlib.util
    import os

    from conftest import ROOT

    spec = importlib.util.spec_from_file_location("make_jacket", os.path.join(ROOT, "tools", "make_jacket.py"))
    make_jacket = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_jacket)
    make_jacket.main(["--out", str(tmp_path / "jacket.stl")])
    bundled = os.path.join(ROOT, "cases", "structures", "jacket.stl")
    assert (tmp_path / "jacket.stl").read_bytes() == open(bundled, "rb").read()


def test_the_lattice_path_and_the_point_path_count_the_same_winding_numbers():
    from taichisph.geometry.mesh import winding_numbers, winding_on_lattice

    vertices, triangles = icosphere(3, 0.2, (0.5, 0.5, 0.5))
    triangles = np.delete(triangles, [3, 100, 700], axis=0)          # holes: the counts disagree near them
    axes = [0.27 + 0.02 * np.arange(24), 0.26 + 0.021 * np.arange(23), 0.25 + 0.019 * np.arange(27)]
    grid = winding_on_lattice(vertices, triangles, axes)
    z, y, x = np.meshgrid(*[np.arange(len(a)) for a in axes[::-1]], indexing="ij")
    points = np.column_stack([axes[0][x.ravel()], axes[1][y.ravel()], axes[2][z.ravel()]])
    pointwise = winding_numbers(vertices, triangles, points, 0.019)
    assert np.any((pointwise % 1) != 0)                               # some rays did pass through holes
    np.testing.assert_array_equal(grid.ravel(), pointwise)


def sheet(corners):
    """A quad of two triangles, normal by the right-hand rule over the corners' order."""
    return np.asarray(corners, float), np.array([[0, 1, 2], [0, 2, 3]])


def test_an_open_sheet_has_its_layers_behind_it_or_in_front_with_flip(tmp_path):
    floor = write(tmp_path / "floor.stl", sheet([[0, 0, 0.2], [1, 0, 0.2], [1, 1, 0.2], [0, 1, 0.2]]))  # normal up
    water = {"fluid": {"box": {"min": [0, 0, 0.4], "max": [1, 1, 0.6]}}}

    def layer_box(lo, hi):
        return body_points(case3d([water, {"boundary": {"box": {"min": [0, 0, lo], "max": [1, 1, hi]}}}]), 1)
    below = body_points(case3d([water, {"boundary": {"mesh": {"file": floor}, "layers": 3}}]), 1)
    np.testing.assert_allclose(sorted_rows(below), sorted_rows(layer_box(0.05, 0.2)), atol=1e-12)
    above = body_points(case3d([water, {"boundary": {"mesh": {"file": floor}, "layers": 2, "flip": True}}]), 1)
    np.testing.assert_allclose(sorted_rows(above), sorted_rows(layer_box(0.2, 0.3)), atol=1e-12)


def test_a_sloping_sheet_makes_the_ground_a_terrain_of_the_same_slope_makes(tmp_path):
    # a plane rising 1 in 2 along x over the whole width, normal up-and-back
    slope = write(tmp_path / "slope.stl", sheet([[0, 0, 0.1], [1, 0, 0.6], [1, 1, 0.6], [0, 1, 0.1]]))
    grid = tmp_path / "slope.csv"
    np.savetxt(grid, [[x, y, 0.1 + 0.5 * x] for x in (0.0, 1.0) for y in (0.0, 1.0)], delimiter=",")
    water = {"fluid": {"box": {"min": [0, 0, 0], "max": [1, 1, 0.4]}}}     # poured over it, to 0.4 m
    sheet_case = build_particles(case3d([water, {"boundary": {"mesh": {"file": slope}, "layers": 3}}], dp=0.02))
    grid_case = build_particles(case3d([water, {"boundary": {"terrain": {"file": str(grid)}, "layers": 3}}], dp=0.02))
    # the slab's ends are square to the slope, the terrain's vertical: compare away from them
    middle = lambda p: p[(p[:, 0] > 0.1) & (p[:, 0] < 0.9)]   # noqa: E731
    np.testing.assert_allclose(sorted_rows(middle(sheet_case.pos[sheet_case.body == 1])),
                               sorted_rows(middle(grid_case.pos[grid_case.body == 1])), atol=1e-12)
    # the water under the sheet is taken away, as under the terrain: the same water everywhere
    fluid = sheet_case.pos[sheet_case.kind == FLUID]
    assert np.all(fluid[:, 2] > 0.1 + 0.5 * fluid[:, 0])
    np.testing.assert_array_equal(fluid, grid_case.pos[grid_case.kind == FLUID])


def test_an_inside_out_closed_mesh_is_turned_the_right_way(tmp_path):
    vertices, triangles = box_surface([0.2, 0.1, 0.0], [0.6, 0.45, 0.3])
    inverted = write(tmp_path / "inverted.stl", (vertices, triangles[:, ::-1]))
    right = write(tmp_path / "right.stl", (vertices, triangles))
    np.testing.assert_array_equal(body_points(case3d([{"fluid": {"mesh": {"file": inverted}}}]), 0),
                                  body_points(case3d([{"fluid": {"mesh": {"file": right}}}]), 0))


def test_flip_only_on_an_open_sheet(tmp_path):
    box = write(tmp_path / "box.stl", box_surface([0.1, 0.1, 0.1], [0.4, 0.4, 0.4]))
    water = {"fluid": {"box": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}}}
    with pytest.raises(CaseError, match=r"'geometry\[1\]\.boundary\.flip'.*only on an open mesh"):
        case3d([water, {"boundary": {"mesh": {"file": box}, "flip": True}}])
    with pytest.raises(CaseError, match=r"boundary\.flip'.*only on an open mesh"):
        case3d([water, {"boundary": {"box": {"min": [0.1, 0.1, 0.1], "max": [0.4, 0.4, 0.4]}, "flip": True}}])


@pytest.mark.slow
def test_a_moving_mesh_and_a_floating_mesh_run_like_the_same_boxes(tmp_path):
    """The shape changes only which particles there are: a paddle and a floating block written as
    STL move, step for step, exactly as the same `box` entries do."""
    import taichisph as ts

    paddle = {"min": [0.1, 0.0, 0.0], "max": [0.2, 0.4, 0.4]}
    block = {"min": [0.5, 0.1, 0.2], "max": [0.7, 0.3, 0.35]}
    files = {k: write(tmp_path / f"{k}.stl", box_surface(b["min"], b["max"])) for k, b in
             (("paddle", paddle), ("block", block))}

    def run(kind):
        def shape(name, box):
            return {"mesh": {"file": files[name]}} if kind == "mesh" else {"box": box}
        case = case_from_dict({
            "dim": 3, "dp": 0.05, "domain": {"min": [0, 0, 0], "max": [1.0, 0.4, 0.6]}, "time": {"end": 1},
            "physics": {"hswl": 0.3},
            "geometry": [{"fluid": {"box": {"min": [0, 0, 0], "max": [1.0, 0.4, 0.3]}}},
                         {"boundary": {"tank": {"min": [0, 0, 0], "max": [1.0, 0.4, 0.6]}, "open": "top"}},
                         {"boundary": shape("paddle", paddle), "name": "paddle",
                          "motion": {"type": "sinusoidal", "amplitude": [0.02, 0, 0], "period": 0.5}},
                         {"floating": shape("block", block), "density": 500, "name": "block"}]})
        sim = ts.Simulation(case, outputs=False)
        sim.advance(40)
        return sim.particles(), sim.bodies()
    box_particles, box_bodies = run("box")
    mesh_particles, mesh_bodies = run("mesh")
    for key in ("pos", "vel", "rho", "body"):
        np.testing.assert_array_equal(mesh_particles[key], box_particles[key])
    np.testing.assert_array_equal(mesh_bodies["block"]["centre"], box_bodies["block"]["centre"])
    assert np.linalg.norm(box_bodies["paddle"]["velocity"]) > 0    # it did move


@pytest.mark.parametrize("suffix", ["obj", "ply", "vtu"])
def test_quads_in_other_formats_make_the_same_solid(tmp_path, suffix):
    lo, hi = np.array([0.2, 0.1, 0.0]), np.array([0.6, 0.45, 0.3])
    corner = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    quads = np.array([(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)])
    path = str(tmp_path / f"box.{suffix}")
    meshio.write(path, meshio.Mesh(lo + corner * (hi - lo), [("quad", quads)]))
    from_quads = body_points(case3d([{"fluid": {"mesh": {"file": path}}}]), 0)
    from_box = body_points(case3d([{"fluid": {"box": {"min": lo.tolist(), "max": hi.tolist()}}}]), 0)
    np.testing.assert_allclose(sorted_rows(from_quads), sorted_rows(from_box), atol=1e-12)
