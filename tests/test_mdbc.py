"""Modified dynamic boundaries (geometry/walls.py, sph/boundary/mdbc.py; English et al. 2022): where the mirror
nodes lie, that the wall density is the fluid's extrapolated to the wall particle (exact for a
linear field, the first-order consistency of the interpolation), and that a run with it resumes
to the same bits (1 vs 2 ranks: test_mpi.py; still water: test_hydrostatic.py)."""
import math
import os

import h5py
import numpy as np
import pytest
import yaml
import taichisph as ts
from taichisph.measure.gauges import offset_along_face
from taichisph.geometry.particles import build_particles
from conftest import WALL_SENSORS, case_path, taichisph_cli

FLUME = case_path("wave_flume2d.yaml")


def flume(dp=0.04, **extra):
    return ts.load_case(FLUME, overrides={"dp": dp, "physics.boundary": "mdbc", **extra})


def test_walls_mirror_across_the_faces_the_water_meets():
    case = flume()
    dp = case.dp
    p = build_particles(case)
    pos, wall, body = p.pos, p.wall, p.body
    assert not wall[p.kind == 0].any()
    tank, paddle = 1, 2
    reach = 2 * case.physics.coefh * math.sqrt(2) * dp  # the kernel support 2h
    # the floor in open water: straight up, twice the way to the floor's face at y = 0, for the
    # layers within 2h of it; deeper ones meet no water and keep DBC
    open_floor = (body == tank) & (pos[:, 0] > 1.0) & (pos[:, 0] < 5.0) & (pos[:, 1] < 0)
    floor = open_floor & (pos[:, 1] > -reach)
    np.testing.assert_allclose(wall[floor, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(wall[floor, 1], -2 * pos[floor, 1], rtol=1e-12)
    assert not wall[open_floor & ~floor].any()
    # the far wall's corner particle (within 2h of the water): through the corner (8, 0)
    corner = (body == tank) & np.isclose(pos[:, 0], 8 + dp / 2) & np.isclose(pos[:, 1], -dp / 2)
    np.testing.assert_allclose(wall[corner], [[-dp, dp]], rtol=1e-12)
    # the paddle rests on the floor: its bottom row meets the water through its front face (or
    # the air through its back), never the floor; the floor's top row under it mirrors into it (its
    # nodes read the water round the paddle's foot). It is 2.5 dp thick: three rows 0.83 dp apart,
    # whose front one stands 0.42 dp behind its face, and whose middle one is as near its back face
    # as its front face
    bottom = (body == paddle) & np.isclose(pos[:, 1], pos[body == paddle, 1].min())
    assert np.all(wall[bottom, 1] == 0) and np.all(wall[bottom, 0] != 0)
    front = bottom & (pos[:, 0] == pos[bottom, 0].max())
    np.testing.assert_allclose(wall[front], [[-2 * pos[front, 0][0], 0.0]], rtol=1e-12)
    under = (body == tank) & (pos[:, 0] > -0.1) & (pos[:, 0] < 0) & np.isclose(pos[:, 1], -dp / 2)
    assert under.any()
    np.testing.assert_allclose(wall[under], np.tile([0.0, dp], (under.sum(), 1)), atol=1e-12)


@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_the_floor_at_a_box_on_it_reads_the_water_wherever_the_face_cuts_its_rows(fraction):
    """A box standing on a tank's floor, its face `fraction` of a dp past a floor particle: the
    floor's top row mirrors straight up everywhere, in front of the face into the water however
    near the face it stands, and under the box into the box, whose node reads the water round its
    foot; the box's bottom row mirrors through its face, not the floor, where the face is within
    reach. (A mirror used to count as inside a solid when another body's particle stood within
    0.9 dp of it, and a particle whose faces were all blocked kept dynamic boundaries: at SPHERIC
    2's box both left the floor's rows at the box's foot under DBC, whose pressure threw the water
    back off the face; docs/spheric2.md.)"""
    dp = 0.02
    face = 0.51 + fraction * dp  # the floor's rows stand at 0.01 + k dp
    case = ts.load_case(case_path("still_water.yaml"), overrides={
        "dp": dp, "physics.boundary": "mdbc",
        "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [1.0, 0.5]}}, "name": "water"},
                     {"boundary": {"tank": {"min": [0, 0], "max": [1.0, 0.8]}, "open": "top"}, "name": "tank"},
                     {"boundary": {"box": {"min": [0.3, 0], "max": [face, 0.1]}}, "name": "box"}]})
    p = build_particles(case)
    floor = (p.body == 1) & (p.pos[:, 1] < 0) & (p.pos[:, 1] > -dp) & (p.pos[:, 0] > 0.3) & (p.pos[:, 0] < 0.8)
    assert (floor & (p.pos[:, 0] < face)).sum() >= 5 and (floor & (p.pos[:, 0] > face)).sum() >= 5
    np.testing.assert_allclose(p.wall[floor], np.column_stack([np.zeros(floor.sum()), np.full(floor.sum(), dp)]),
                               atol=1e-12)
    box = p.body == 2
    reach = 2 * case.physics.coefh * math.sqrt(2) * dp  # the kernel support 2h
    foot = box & np.isclose(p.pos[:, 1], p.pos[box, 1].min()) & (face - p.pos[:, 0] < reach)
    assert foot.any() and np.all(p.wall[foot, 1] == 0) and np.all(p.wall[foot, 0] > 0)


def test_a_shape_holds_the_points_inside_its_solid_and_on_its_faces():
    """geometry/shapes.py's `holds`, which geometry/walls.py asks whether a mirror node lies inside another body: a
    box holds its inside and its faces, not a point a hundredth of a dp beyond a face; a tank
    holds what lies beyond its closed sides, not its interior nor what is above its open top."""
    from taichisph.geometry.shapes import BoxShape, TankShape
    dp = 0.02
    box = BoxShape([0.3, 0.0], [0.5, 0.1])
    held = box.holds(np.array([[0.4, 0.05], [0.5, 0.05], [0.5 + 0.01 * dp, 0.05], [0.4, 0.1 + 0.01 * dp]]), dp)
    assert held.tolist() == [True, True, False, False]
    tank = TankShape([0.0, 0.0], [1.0, 0.8], ["ymax"], 4)
    points = np.array([[0.5, -0.01 * dp], [-0.01 * dp, 0.5], [1.0 + 0.01 * dp, 0.5], [0.5, 0.4], [0.5, 0.9]])
    assert tank.holds(points, dp).tolist() == [True, True, True, False, False]


def linear_density(x):
    """rho0 (1.01 + 0.002 x + 0.005 y) (x, y in m) at points x."""
    return 1000.0 * (1.01 + 0.002 * x[:, 0] + 0.005 * x[:, 1])


def still_water_of_linear_density(quiet, **extra):
    """Still water under mDBC (f64, dp 0.04) whose fluid holds `linear_density`, not yet stepped."""
    case = ts.load_case(case_path("still_water.yaml"), overrides={
        **quiet, "dp": 0.04, "physics.boundary": "mdbc", "solver.precision": "f64", **extra})
    sim = ts.Simulation(case, outputs=False)
    sim.set_fluid(pressure=lambda x: sim.solver.params.pressure(linear_density(x)))
    return sim


def test_a_linear_density_is_extrapolated_to_the_walls_exactly(quiet):
    """The fluid at a linear density: every floor particle under the water, whose mirror node
    sees the fluid on one side only, gets the field's value at its own place to rounding (f64); a
    zeroth-order (Shepard) node value would be off by the gradient times the way to the node, 1e-5
    to 5e-5 of rho here."""
    sim = still_water_of_linear_density(quiet)
    sim.solver.walls.update()
    n_live, n_fluid = sim.solver.state.counts()
    pos = sim.solver.state.pos.to_numpy()[n_fluid:n_live]
    rho = sim.solver.state.rho.to_numpy()[n_fluid:n_live]
    floor = (pos[:, 1] < 0) & (pos[:, 0] > 0.2) & (pos[:, 0] < 0.8)
    assert floor.sum() >= 3 * 15
    np.testing.assert_allclose(rho[floor], linear_density(pos[floor]), rtol=1e-11)
    # and the side walls under the water, where the same holds
    side = (pos[:, 0] < 0) & (pos[:, 1] > 0.1) & (pos[:, 1] < 0.35)
    np.testing.assert_allclose(rho[side], linear_density(pos[side]), rtol=1e-11)


def test_a_pressure_sensor_on_the_wall_reads_the_face_itself(quiet):
    """Under mDBC a wall sensor reads the density at its point on the face, from the fluid on one
    side of it only: a linear density field gives its own value there to rounding (f64), on the
    floor, beside a corner and on the side walls; the probe sits on the face, not 1.5 h off it."""
    sim = still_water_of_linear_density(quiet, gauges=WALL_SENSORS)
    at = np.array([g["at"] for g in WALL_SENSORS])
    np.testing.assert_array_equal(sim.solver.probes.points_np, at)
    values = sim.gauge_values()
    expected = sim.solver.params.pressure(linear_density(at))
    np.testing.assert_allclose([values[g["name"]] for g in WALL_SENSORS], expected, rtol=1e-9)


def test_a_sensor_on_a_face_reads_the_water_in_front_of_it_not_round_the_edge(quiet):
    """Two blocks stand in the linear density's still water (0.5 m deep): one rises above it, one
    is under it. Sensors on their tops, a dp/4 from an edge, and on a side: the submerged top
    and the side read the field's own value there (f64 rounding) from the water in front of
    them; the dry top reads 0, though the water beside the tall block, below its top, is within
    the kernel's reach of it (extrapolated from that water, the sensor read 27 kPa)."""
    dp = 0.04
    blocks = [{"boundary": {"box": {"min": [0.4, 0.0], "max": [0.6, 0.55]}}, "name": "tall"},
              {"boundary": {"box": {"min": [0.72, 0.0], "max": [0.88, 0.3]}}, "name": "low"}]
    sensors = [{"type": "pressure", "name": "dry_top", "at": [0.4 + dp / 4, 0.55], "wall_normal": [0, 1]},
               {"type": "pressure", "name": "side", "at": [0.6, 0.2], "wall_normal": [1, 0]},
               {"type": "pressure", "name": "wet_top", "at": [0.88 - dp / 4, 0.3], "wall_normal": [0, 1]}]
    with open(case_path("still_water.yaml")) as f:
        geometry = yaml.safe_load(f)["geometry"]
    sim = still_water_of_linear_density(quiet, geometry=geometry + blocks, gauges=sensors)
    values = sim.gauge_values()
    assert values["dry_top"] == 0.0
    for name in ("side", "wet_top"):
        at = np.array([next(g["at"] for g in sensors if g["name"] == name)])
        assert values[name] == pytest.approx(float(sim.solver.params.pressure(linear_density(at))[0]), rel=1e-9), name


def test_a_sensor_on_a_face_above_the_water_reads_dry_and_one_in_a_corner_reads_the_water(quiet):
    """Still water at its hydrostatic pressure (not yet stepped; the water's surface, at y = 0.48
    m, half a dp above its top row): sensors on the left wall from 0.75 h to 2h above the surface
    read 0, where the first-order fit read the water's gradient carried up into the air or
    Shepard's average the top layer's 400 Pa; one h below the surface, and in the floor's corners
    (where the walls take half the kernel's space in front of the face), the sensors read rho0 g
    depth within 1 Pa of its 0.5-4.7 kPa (the fit is exact for a linear density, and the density
    of a linear pressure is not quite linear), and their water, with the walls beside it, is
    centred in front of them (within 0.05 h along the face; in a corner the walls stand where
    water is missing on one side, which alone would centre it 0.46 h off)."""
    dp, h = 0.04, 0.04 * math.sqrt(2)
    surface = 0.48
    dry = [{"type": "pressure", "name": f"dry{k}", "at": [0.0, surface + a * h], "wall_normal": [1, 0]}
           for k, a in enumerate((0.75, 1.0, 1.5, 2.0))]
    wet = [{"type": "pressure", "name": "under", "at": [0.0, surface - h], "wall_normal": [1, 0]},
           {"type": "pressure", "name": "left_corner", "at": [0.0, 0.0], "wall_normal": [0, 1]},
           {"type": "pressure", "name": "right_foot", "at": [1.0, 0.003], "wall_normal": [-1, 0]}]
    case = ts.load_case(case_path("still_water.yaml"), overrides={
        **quiet, "dp": dp, "physics.boundary": "mdbc", "solver.precision": "f64", "gauges": dry + wet})
    sim = ts.Simulation(case, outputs=False)
    water = sim.particles()["pos"][sim.particles()["kind"] == 0]
    assert water[:, 1].max() + dp / 2 == pytest.approx(surface)
    sim.set_fluid(pressure=lambda x: 1000 * 9.81 * (surface - x[:, 1]))
    values = sim.gauge_values()
    assert [values[g["name"]] for g in dry] == [0.0] * len(dry)
    _, _, _, system, walls = sim.solver.probes.read()
    for k, g in enumerate(wet, start=len(dry)):
        assert values[g["name"]] == pytest.approx(1000 * 9.81 * (surface - g["at"][1]), abs=1.0), g["name"]
        normal = np.array(g["wall_normal"], dtype=float)
        assert offset_along_face(system[k], walls[k], normal) < 0.05 * h, g["name"]


@pytest.mark.slow
def test_still_water_presses_on_the_wall_face_with_rho_g_depth(still_water):
    """Still water 0.5 m deep under mDBC with Fourtakas' diffusion, after 1 s (conftest.still_water,
    the run test_hydrostatic.py checks too): each sensor on the floor and the side walls reads
    rho0 g depth within 2 % (the aim of modified boundaries: the pressure at the wall itself; in the
    fluid the probes read 0.5-1 % high). Molteni's diffusion, which leaves the hydrostatic part
    in, lowers the density next to the floor by some 2.5 %."""
    _, _, late = still_water("wendland", "symplectic", "mdbc")
    for sensor in WALL_SENSORS:
        depth = 0.5 - sensor["at"][1]
        expected = 1000 * 9.81 * depth
        assert np.all(np.abs(late[sensor["name"]] / expected - 1) < 0.02), sensor["name"]


@pytest.mark.slow
def test_still_water_stays_in_a_tank_that_is_not_a_multiple_of_dp(quiet):
    """Still water filling cases/still_water.yaml's 1 m tank 0.5 m deep at dp 0.02959 (33.8 dp
    across) under mDBC with free slip, for 1 s: no particle leaves the tank. With the tank's floor
    rows dp apart from its left wall, a 1.8 dp hole opened in the floor by the right wall, and 8
    particles sank through it and were excluded."""
    case = ts.load_case(case_path("still_water.yaml"), overrides={
        **quiet, "dp": 0.02959, "time.end": 1.0, "physics.boundary": "mdbc", "physics.wall_velocity": "free_slip",
        "physics.density_diffusion.type": "fourtakas", "gauges": []})
    sim = ts.Simulation(case, outputs=False)
    n_fluid = sim.solver.state.counts()[1]
    sim.run()
    p = sim.particles()
    water = p["pos"][p["kind"] == 0]
    assert sim.excluded == 0 and len(water) == n_fluid
    assert water[:, 1].min() > 0 and water[:, 0].min() > 0 and water[:, 0].max() < 1.0


@pytest.mark.slow
def test_a_turning_flap_turns_its_mirror_offsets_with_it(quiet):
    """A flap hinged at the floor: after 0.3 s every particle's offset is its first one turned by
    the flap's angle (bodies.csv's rotation), so the mirror nodes stay across its faces."""
    case = flume(**quiet, **{"geometry.2.motion": [{"type": "flap", "wave_height": 0.1, "period": 1.4,
                                                    "depth": 0.4, "ramp": 1, "centre": [0.0, 0.0]}],
                             "solver.precision": "f64"})
    sim = ts.Simulation(case, outputs=False)
    first = sim.solver.state.wall.to_numpy().copy()
    body = sim.solver.state.body.to_numpy()
    pid = sim.solver.state.pid.to_numpy()
    sim.run(until=0.3)
    angle = sim.bodies()["paddle"]["rotation"]
    assert abs(angle) > 1e-3
    turn = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    now_pid, now = sim.solver.state.pid.to_numpy(), sim.solver.state.wall.to_numpy()
    paddle = np.flatnonzero(body == 2)
    before = first[paddle][np.argsort(pid[paddle])]
    slots = np.flatnonzero(sim.solver.state.body.to_numpy() == 2)
    after = now[slots][np.argsort(now_pid[slots])]
    np.testing.assert_allclose(after, before @ turn.T, atol=1e-12)


def test_a_symmetric_body_gets_symmetric_mirrors_through_its_corners():
    """The floating box of cases/validation/floating_still2d.yaml (0.3 m x 0.2 m, dp 0.025): a
    particle as near two faces as each other (on a corner's diagonal) is mirrored through the
    corner, so the offsets mirror the box's symmetry about its vertical axis (choosing one of the
    faces by rounding turned the box); all the box's particles within 2h of a face have nodes."""
    case = ts.load_case(case_path("validation/floating_still2d.yaml"), {"physics.boundary": "mdbc"})
    p = build_particles(case)
    box = p.body == 2
    pos, wall = p.pos[box], p.wall[box]
    centre = 0.5 * (pos[:, 0].min() + pos[:, 0].max())
    twin = np.array([np.argmin(np.linalg.norm(pos - [2 * centre - x, y], axis=1)) for x, y in pos])
    np.testing.assert_allclose(wall[twin], wall * [-1, 1], atol=1e-12)
    corner = np.argmin(np.linalg.norm(pos - [0.3125, 0.3125], axis=1))  # the bottom left particle
    np.testing.assert_allclose(wall[corner], [-0.025, -0.025], atol=1e-12)
    reach = 2 * case.physics.coefh * math.sqrt(2) * case.dp
    near_face = np.minimum(np.minimum(pos[:, 0] - 0.3, 0.6 - pos[:, 0]), np.minimum(pos[:, 1] - 0.3, 0.5 - pos[:, 1]))
    assert np.all((np.linalg.norm(wall, axis=1) > 0) == (near_face < reach))


@pytest.mark.slow
def test_a_floating_box_under_mdbc_turns_its_mirrors_rights_itself_and_floats_at_its_draft(quiet):
    """The light box of cases/validation/floating_still2d.yaml under mDBC, set rolling at 0.3 rad/s:
    every particle's mirror offset is its first one turned by the box's angle, the water's torque
    turns the roll back within 0.6 s, and the draft stays within 2 % of Archimedes' 0.1 m."""
    case = ts.load_case(case_path("validation/floating_still2d.yaml"),
                        {**quiet, "physics.boundary": "mdbc", "geometry.2.floating.omega": 0.3,
                         "solver.precision": "f64"})
    sim = ts.Simulation(case, outputs=False)
    box = np.flatnonzero(sim.solver.state.body.to_numpy() == 2)
    pid = sim.solver.state.pid.to_numpy()
    first = sim.solver.state.wall.to_numpy()[box][np.argsort(pid[box])]
    displaced = sum(sim.solver.floating.properties[k][0] for k in (2, 3)) / 1000.0
    level = (sim.solver.n_fluid0 * case.dp ** 2 + displaced) / 1.5
    roll = []
    while sim.time < 0.6:
        sim.advance(50)
        b = sim.bodies()["light"]
        roll.append((b["omega"], b["rotation"]))
        assert abs((level - (b["centre"][1] - 0.1)) / 0.1 - 1) < 0.02
    omega, angle = np.array(roll).T
    assert omega[0] > 0 and omega[-1] < 0 and 0 < angle.max() < 0.05
    turn = np.array([[math.cos(angle[-1]), -math.sin(angle[-1])], [math.sin(angle[-1]), math.cos(angle[-1])]])
    slots = np.flatnonzero(sim.solver.state.body.to_numpy() == 2)
    now = sim.solver.state.wall.to_numpy()[slots][np.argsort(sim.solver.state.pid.to_numpy()[slots])]
    np.testing.assert_allclose(now, first @ turn.T, atol=1e-12)


def run_cli(*args):
    result = taichisph_cli("run", *args)
    assert result.returncode == 0, result.stderr[-2000:]


@pytest.mark.slow
def test_a_flume_with_mdbc_resumes_to_the_same_bits(tmp_path):
    """The wave flume's first 3 m, 0 -> 0.3 s against 0 -> 0.15 s and a resume to 0.3 s, with
    no-slip walls: the wall densities and the velocity each wall shows the fluid (part of the
    checkpoint: a gauge between steps reads it); with laminar + SPS viscosity, whose stresses the
    next PI reads (sph/viscosity/laminar_sps.py), so they are in the checkpoint too. C_s = 1 (not 0.12) makes the stresses move the water by more
    than f32 rounding in one step, so that a resume that lost them would show."""
    sets = ["--set", "dp=0.04", "--set", "physics.boundary=mdbc", "--set", "physics.wall_velocity=no_slip",
            "--set", "physics.viscosity.type=laminar_sps", "--set", "physics.viscosity.smagorinsky=1.0",
            "--set", "time.output_every=0.05", "--set", "domain.max=[3.0,0.8]", "--set", "geometry.0.fluid.box.max=[3.0,0.4]",
            "--set", "geometry.1.boundary.tank.max=[3.0,0.8]", "--set", "damping.0.from=[2.0,0]", "--set", "damping.0.to=[3.0,0]",
            "--set", "output.frames=false", "--set", "output.vtk=false", "--set", "output.progress_every=0",
            "--arch", "cpu", "--threads", "1"]
    whole, parts = str(tmp_path / "whole"), str(tmp_path / "parts")
    run_cli(FLUME, *sets, "--end", "0.3", "--set", f"output.dir={whole}")
    run_cli(FLUME, *sets, "--end", "0.15", "--set", f"output.dir={parts}")
    run_cli(FLUME, *sets, "--end", "0.3", "--resume", "--set", f"output.dir={parts}")
    frames = []
    for out in (whole, parts):
        with h5py.File(os.path.join(out, "wave_flume2d.h5")) as f:
            last = f["frames"][sorted(f["frames"])[-1]]
            frames.append({k: last[k][()] for k in ("pos", "vel", "rho", "id")})
    for key in frames[0]:
        np.testing.assert_array_equal(frames[0][key], frames[1][key])
    assert np.ptp(frames[0]["rho"]) > 0

