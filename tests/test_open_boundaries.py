"""Open boundaries (sph/open_boundary.py, config/open_boundaries.py): inlets that make water,
outlets that free it, in fixed slots, with ids that follow from the lattice, and the flows they
must carry: a steady open channel (cases/open_channel2d.yaml) and plane Poiseuille flow fed by an
inlet and drained by an outlet (cases/validation/poiseuille_open.yaml).
"""
import h5py
import numpy as np
import pytest

import yaml

import taichisph as ts
from taichisph.config.case import case_from_dict
from taichisph.config.schema import CaseError
from taichisph.measure.flux import volume_flux
from taichisph.sph.integrate import UnstableRun
from conftest import case_path, taichisph_cli

CHANNEL = case_path("open_channel2d.yaml")
NO_FILES = {"output.vtk": False, "output.hdf5": False, "output.frames": False}
DP, U, DEPTH, COLUMNS, LAYERS = 0.01, 0.2, 0.1, 10, 4  # the channel's spacing, inflow, depth, inlet lattice


def channel(quiet, **overrides):
    return ts.Simulation(ts.load_case(CHANNEL, {**quiet, **NO_FILES, **overrides}), outputs=False)


def on_two_ranks(case_file, end, out, name, *settings):
    """The particles by id of `case_file` run to `end` on two ranks (no rebalancing, a thread each),
    from its HDF5 output's last frame."""
    extra = [arg for setting in settings for arg in ("--set", setting)]
    run = taichisph_cli("run", str(case_file), "--end", str(end), "--ranks", "2", "--set", f"output.dir={out}",
                        "--set", "output.vtk=false", "--set", "output.frames=false", "--set", "output.hdf5=true",
                        "--set", f"time.output_every={end}", "--set", "parallel.balance=none",
                        "--set", "solver.threads=1", *extra, timeout=400)
    assert run.returncode == 0, run.stderr
    with h5py.File(out / f"{name}.h5") as f:
        last = f["frames"][sorted(f["frames"])[-1]]
        two = {k: last[k][()] for k in ("pos", "vel", "rho", "id", "zone")}
    order = np.argsort(two["id"])
    return {k: v[order] for k, v in two.items()}


@pytest.fixture(scope="module")
def at_one_tenth(tmp_path_factory):
    """The channel's particles at the start and at t = 0.1 s, and the water excluded by then."""
    quiet = {"solver.arch": "cpu", "solver.threads": 2, "output.progress_every": 0,
             "output.dir": str(tmp_path_factory.mktemp("channel"))}
    sim = channel(quiet)
    first = sim.particles()
    sim.run(until=0.1)
    return first, sim.particles(), sim.excluded


def test_inlet_particles_join_the_water_and_new_ones_take_their_place(at_one_tenth):
    """By t = 0.1 s each inlet column's front particle (x = 0.035 m at 0.2 m/s) has crossed the
    face at x = 0.04 m twice (t = 0.025 and 0.075 s): 20 new particles, each `layers` dp behind the
    one it replaces, with the id `layers` C larger, so an id names its column; the buffer keeps
    its 40 particles on the lattice, and the ids stay unique."""
    first, p, _ = at_one_tenth
    base = first["id"].max() + 1 - COLUMNS * LAYERS  # the first inlet particle's id
    new = p["id"] > first["id"].max()
    assert new.sum() == 2 * COLUMNS
    assert len(np.unique(p["id"])) == len(p["id"])
    inlet = p["zone"] == 1
    assert inlet.sum() == COLUMNS * LAYERS
    assert np.all(p["id"][inlet] >= base)
    column = (p["id"][inlet] - base) % COLUMNS
    np.testing.assert_allclose(p["pos"][inlet, 1], (column + 0.5) * DP, atol=1e-4 * DP)
    x = p["pos"][inlet, 0]
    assert x.min() >= 0 and x.max() < LAYERS * DP
    np.testing.assert_allclose(np.sort(x)[::COLUMNS], np.sort(x)[COLUMNS - 1::COLUMNS], atol=1e-6)  # whole layers
    np.testing.assert_allclose(p["vel"][inlet], [[U, 0.0]] * inlet.sum(), rtol=1e-6)


def test_an_outlet_frees_the_water_that_leaves(at_one_tenth):
    """The water past x = 0.96 m becomes the outlet's (zone 2) and is freed at x = 1 m: the
    particle count stays that of the start while 20 particles come in."""
    first, p, excluded = at_one_tenth
    outlet = p["zone"] == 2
    assert outlet.any() and p["pos"][outlet, 0].min() >= 0.96 - 1e-6 and p["pos"][outlet, 0].max() <= 1.0 + 0.02 * DP
    assert abs(len(p["id"]) - len(first["id"])) <= 2
    assert excluded == 0


def test_an_inlet_speed_from_a_series_moves_the_buffer_by_its_integral(quiet, tmp_path):
    """A speed ramped from 0 to 0.2 m/s over 0.1 s, then held (a CSV series): the buffer has moved
    d(t) = t^2 by 0.1 s and 0.01 + 0.2 (t - 0.1) m after, so at 0.05 s no particle has crossed (its
    front layer at 0.035 + 0.0025 m, moving at 0.1 m/s) and by 0.15 s two per column have (at
    d = 0.005 and 0.015 m: 0.071 and 0.125 s), each to within the lag of a step."""
    series = tmp_path / "speed.csv"
    series.write_text("time, speed\n0, 0\n0.1, 0.2\n1.0, 0.2\n")
    sim = channel(quiet, **{"open_boundaries.0.velocity": {"series": str(series)},
                            "geometry.0.fluid.velocity": [0.0, 0.0]})
    n0 = len(sim.particles()["id"])
    sim.run(until=0.05)
    p = sim.particles()
    inlet = p["zone"] == 1
    assert p["id"].max() == n0 - 1
    t = sim.time  # the first step past 0.05 s; the speed is the series' at the step's start
    np.testing.assert_allclose(p["vel"][inlet, 0], 2 * t, rtol=0.01)
    np.testing.assert_allclose(p["pos"][inlet, 0].max(), 0.035 + t ** 2, atol=0.01 * DP)
    sim.run(until=0.15)
    p = sim.particles()
    assert (p["id"] >= n0).sum() == 2 * COLUMNS
    np.testing.assert_allclose(p["vel"][p["zone"] == 1, 0], U, rtol=1e-6)


def test_running_out_of_slots_stops_the_run_naming_the_key(quiet):
    sim = channel(quiet, **{"solver.max_particles": 1305})
    with pytest.raises(UnstableRun, match=r"solver\.max_particles"):
        sim.run(until=0.1)


@pytest.mark.parametrize("change, key, expected", [
    ({"open_boundaries.0.box.max": [0.045, 0.1]}, "open_boundaries[0].box", "whole number of dp"),
    ({"open_boundaries.0.box.max": [0.02, 0.1]}, "open_boundaries[0].box", "kernel support"),
    ({"open_boundaries.0.velocity": -0.1}, "open_boundaries[0].velocity", "> 0"),
    ({"open_boundaries.0.velocity": {"profile": [[0.1, 0.2], [0.0, 0.1]]}}, "open_boundaries[0].velocity.profile",
     "increasing"),
    ({"open_boundaries.1.velocity": 0.2}, "open_boundaries[1].velocity", "no velocity at an outlet"),
    ({"open_boundaries.0.velocity": {"series": "missing.csv"}}, "open_boundaries[0].velocity.series",
     "an existing CSV file"),
    ({"open_boundaries.1.box.min": [0.02, 0]}, "open_boundaries[1].box", "does not overlap"),
    ({"open_boundaries.0.box.min": [0, -0.02]}, "open_boundaries[0].box", "inside the domain"),
    ({"open_boundaries.0.flow": "+z"}, "open_boundaries[0].flow", "2D case"),
    ({"solver.neighbour_list": "verlet"}, "solver.neighbour_list", "cells with open_boundaries"),
])
def test_zones_are_checked_before_any_work(change, key, expected):
    with pytest.raises(CaseError) as error:
        ts.load_case(CHANNEL, change)
    assert error.value.path == key and expected in error.value.expected


def test_a_zone_inside_a_wall_is_refused():
    with open(CHANNEL) as f:
        raw = yaml.safe_load(f)
    raw["geometry"].append({"boundary": {"box": {"min": [0.01, 0.03], "max": [0.03, 0.05]}}})
    with pytest.raises(CaseError, match=r"geometry\[2\]'s box lies in it") as error:
        case_from_dict(raw)
    assert error.value.path == "open_boundaries[0].box"


@pytest.mark.slow
def test_an_open_channel_stays_steady(quiet):
    """Uniform flow, 0.1 m deep at 0.2 m/s, 0.5 to 2.5 s: what comes in goes out (the count of
    water particles changes by under 1 % of the 400 that enter), the depth halfway stays within
    1 % of 0.1 m and the speed there within 3 % of 0.2 m/s in every row of particles."""
    sim = channel(quiet)
    sim.run(until=0.5)
    n_start = len(sim.particles()["id"])
    for t in (1.0, 1.5, 2.0, 2.5):
        sim.run(until=t)
        p = sim.particles()
        water = (p["kind"] == 0) & (p["zone"] == 0)
        mid = water & (np.abs(p["pos"][:, 0] - 0.5) < 0.05)
        assert abs(len(p["id"]) - n_start) <= 0.01 * 2.0 * U / DP * COLUMNS, t
        assert abs(p["pos"][mid, 1].max() + DP / 2 - DEPTH) <= 0.01 * DEPTH, t
        rows = np.round(p["pos"][mid, 1] / DP - 0.5).astype(int)
        profile = np.bincount(rows, p["vel"][mid, 0]) / np.bincount(rows)  # the mean speed of each row
        np.testing.assert_allclose(profile, U, rtol=0.03, err_msg=f"t = {t}")
    assert sim.excluded == 0


@pytest.mark.slow
def test_an_open_channel_resumes_to_the_same_bits(quiet, tmp_path):
    """0 -> 0.1 s whole against 0 -> 0.05 s and a resume: particles made and freed on both sides
    of the checkpoint, whose arrays hold the zones' state."""
    def frame(out):
        with h5py.File(out / "open_channel2d.h5") as f:
            last = f["frames"][sorted(f["frames"])[-1]]
            arrays = {k: last[k][()] for k in ("pos", "vel", "rho", "id", "zone")}
        order = np.argsort(arrays["id"])
        return {k: v[order] for k, v in arrays.items()}

    runs = {}
    for name in ("whole", "half"):
        runs[name] = ts.load_case(CHANNEL, {**quiet, "output.vtk": False, "output.frames": False,
                                            "output.dir": str(tmp_path / name), "time.output_every": 0.025})
    ts.Simulation(runs["whole"]).run(until=0.1)
    ts.Simulation(runs["half"]).run(until=0.05)
    ts.Simulation(runs["half"], resume=True).run(until=0.1)
    a, b = frame(tmp_path / "whole"), frame(tmp_path / "half")
    assert (a["id"] > 1299).sum() == 2 * COLUMNS  # a crossing per column before the checkpoint, one after
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.slow
def test_poiseuille_flow_through_an_inlet_and_an_outlet(quiet):
    """Uniform inflow U = 0.01 m/s between no-slip plates H = 20 mm apart (Re = 1): halfway
    along, the profile averaged over 1.0-1.3 s is 6 U (y/H)(1 - y/H) within 3 % of its peak
    (the mDBC no-slip walls put the plates at their faces), and it carries U H within 2 %."""
    case = ts.load_case(case_path("validation/poiseuille_open.yaml"), quiet)
    sim = ts.Simulation(case, outputs=False)
    height, speed = 0.02, 0.01
    profiles = []
    for t in np.arange(1.0, 1.3 + 1e-9, 0.05):
        sim.run(until=t)
        p = sim.particles()
        water = (p["kind"] == 0) & (np.abs(p["pos"][:, 0] - 0.05) < 0.005)
        rows = np.round(p["pos"][water, 1] / case.dp - 0.5).astype(int)
        profiles.append(np.bincount(rows, p["vel"][water, 0]) / np.bincount(rows))
    u = np.mean(profiles, axis=0)
    y = (np.arange(len(u)) + 0.5) * case.dp
    exact = 6 * speed * (y / height) * (1 - y / height)
    assert np.abs(u - exact).max() <= 0.03 * 1.5 * speed
    assert abs(u.mean() / speed - 1) <= 0.02


@pytest.mark.slow
def test_two_ranks_give_the_bits_of_one(tmp_path):
    """The channel to 0.1 s on two ranks, cut across the flow halfway: water made at the inlet on
    rank 0, freed at the outlet on rank 1, migrating between them; the particles bit for bit those
    of one process. (No slab face crosses a zone here: the wave inlet's test below cuts one.)"""
    two = on_two_ranks(CHANNEL, 0.1, tmp_path / "two", "open_channel2d")
    sim = channel({"solver.arch": "cpu", "solver.threads": 1, "output.progress_every": 0,
                   "output.dir": str(tmp_path / "one")})
    sim.run(until=0.1)
    one = sim.particles()
    assert (one["id"] > 1299).sum() == 2 * COLUMNS
    for key in two:
        np.testing.assert_array_equal(two[key], one[key], err_msg=key)


def test_the_slots_planned_cover_the_inflow_up_to_what_the_domain_holds():
    """1,300 particles and 200 a second for 4 s, x 1.25, with the 40 buffer particles; for 100 s
    that would be 26,340, past what the 1 m x 0.3 m domain holds: its 300 wall particles, 1.1 x
    3,000 lattice cells of water and the buffers."""
    from taichisph.sph.open_boundary import planned_capacity

    assert planned_capacity(ts.load_case(CHANNEL), 1300, 1000) == 1300 + 1000 + 40
    assert planned_capacity(ts.load_case(CHANNEL, {"time.end": 100.0}), 1300, 1000) == 300 + 3300 + 40
    assert planned_capacity(ts.load_case(CHANNEL, {"solver.max_particles": 5000}), 1300, 1000) == 5000


SMALL_WAVES = {"height": 0.06, "period": 1.0, "ramp": 1}  # in 0.2 m of water: kd = 1.0, L = 1.26 m, H/dp = 3
WAVE_DEPTH = 0.2


def small_wave_flume(tmp_path, waves=None, overrides=None, current=0.0):
    """A 2.2 m flume 0.2 m deep at dp 0.02 whose waves come from an inlet at x = 0 - 0.1 m (5
    layers, the kernel support at coefh 1.5), a damping zone over its last 1.2 m, a gauge 0.4 m
    from the inlet's face: 1,800 particles (1,100 of them water). With a `current` the water
    starts at its speed, the inlet's waves ride on it, the damping zone (1.0 - 2.0 m) relaxes the
    water towards it, and an outlet over the last 0.1 m holds the surface and frees the water (a
    file's speeds hold the current: `waves` with a `file` is left as it is)."""
    raw = {
        "name": "small_wave_inlet", "dim": 2, "dp": 0.02,
        "domain": {"min": [0, 0], "max": [2.2, 0.5]},
        "physics": {"gravity": [0, -9.81], "coefsound": 10, "hswl": WAVE_DEPTH, "coefh": 1.5, "boundary": "mdbc",
                    "viscosity": {"type": "laminar", "nu": 1.0e-6}, "density_diffusion": {"type": "fourtakas"}},
        "solver": {"cfl": 0.2, "arch": "cpu", "threads": 2},
        "time": {"end": 4.0, "output_every": 1.0, "gauge_every": 0.01},
        "geometry": [{"fluid": {"box": {"min": [0, 0], "max": [2.2, WAVE_DEPTH]}}, "name": "water"},
                     {"boundary": {"tank": {"min": [0, 0], "max": [2.2, 0.5]}, "open": ["xmin", "top"]}, "name": "flume"}],
        "open_boundaries": [{"name": "waves", "type": "inlet", "box": {"min": [0, 0], "max": [0.1, 0.3]},
                             "flow": "+x", "elevation": WAVE_DEPTH, "velocity": {"waves": dict(waves or SMALL_WAVES)}}],
        "damping": [{"from": [1.0, 0], "to": [2.2, 0], "strength": 10}],
        "gauges": [{"type": "height", "name": "near", "at": [0.5]}],
        "output": {"dir": str(tmp_path / "out"), "progress_every": 0, "vtk": False, "hdf5": False, "frames": False},
    }
    if current:
        raw["geometry"][0]["fluid"]["velocity"] = [current, 0]
        raw["geometry"][1]["boundary"]["open"].append("xmax")
        waves = raw["open_boundaries"][0]["velocity"]["waves"]
        if "file" not in waves:  # a file's speeds hold their current
            waves["current"] = current
        raw["open_boundaries"].append({"name": "out", "type": "outlet", "box": {"min": [2.1, 0], "max": [2.2, 0.5]},
                                       "flow": "+x", "elevation": WAVE_DEPTH})
        raw["damping"] = [{"from": [1.0, 0], "to": [2.0, 0], "strength": 10, "velocity": [current, 0]}]
    case = tmp_path / "case.yaml"
    case.write_text(yaml.safe_dump(raw))
    return ts.load_case(str(case), overrides)


def wave_table(tmp_path):
    """The small flume's theory as the inlet tables it: (times, eta, speeds, levels)."""
    from taichisph.config.open_boundaries import WAVE_LEVELS
    from taichisph.theory.waves import inlet_waves

    levels = np.linspace(0.0, 1.0, WAVE_LEVELS)
    return (*inlet_waves(0.06, 1.0, WAVE_DEPTH, 1, 1, 4.0, levels), levels)


@pytest.fixture(scope="module")
def small_waves(tmp_path_factory):
    """The small flume to 4 s: its particles at a crest (3.25 s) with the time, the water's mass
    every half period, and the gauge."""
    tmp = tmp_path_factory.mktemp("waves")
    sim = ts.Simulation(small_wave_flume(tmp))
    counts, crest = {}, None
    for t in (1.0, 1.5, 2.0, 2.5, 3.0, 3.25, 3.5, 4.0):
        sim.run(until=t)
        p = sim.particles()
        crest = (p, sim.time) if t == 3.25 else crest
        counts[round(t, 2)] = p["mass"][(p["kind"] == 0) & (p["zone"] == 0)].sum() / (1000 * 0.02 ** 2)
    gauges = np.genfromtxt(tmp / "out" / "gauges.csv", delimiter=",", names=True)
    return crest, counts, gauges


@pytest.fixture(scope="module")
def waves_on_current(tmp_path_factory):
    """The small flume on a current of 0.1 m/s to 3.5 s: its particles at 0.1 s (for the file's run
    to match) and at 1.5 s (for two ranks to match), the volume flux through a slab 0.2 m wide
    just in front of the inlet's face 50 times a period over 1.5 - 3.5 s, and the gauge."""
    tmp = tmp_path_factory.mktemp("current")
    sim = ts.Simulation(small_wave_flume(tmp, current=0.1))
    sim.run(until=0.1)
    early = sim.particles()
    sim.run(until=1.5)
    middle = sim.particles()
    fluxes = []
    for t in 1.5 + np.arange(1, 101) * 0.02:
        sim.run(until=t)
        fluxes.append(volume_flux(sim.particles(), 0.3, 0.2))
    gauges = np.genfromtxt(tmp / "out" / "gauges.csv", delimiter=",", names=True)
    return early, middle, np.array(fluxes), gauges


@pytest.mark.slow
def test_a_wave_inlets_buffer_rises_and_falls_with_its_surface(small_waves, tmp_path):
    """Each column of the buffer stretches with the surface: a particle keeps its fraction sigma
    of the water column, so under a crest (3.25 s) its height is (j + 1/2) dp (d + eta) / d for its row j,
    to 1 % of dp; it moves at the table's speed at its sigma; the buffer holds its 5 x 10
    particles (a crossing particle replaced behind, one carried back past the box moved to its
    front), and the ids stay unique."""
    p, t = small_waves[0]
    times, eta, speeds, levels = wave_table(tmp_path)
    now = np.interp(t, times, eta)
    buffer = p["zone"] == 1
    assert buffer.sum() == 5 * 10 and len(np.unique(p["id"])) == len(p["id"])
    sigma = p["pos"][buffer, 1] / (WAVE_DEPTH + now)
    rows = sigma * WAVE_DEPTH / 0.02 - 0.5
    np.testing.assert_allclose(rows, np.round(rows), atol=0.01)
    assert np.ptp(np.round(rows)) == 9  # every row is there
    u = [np.interp(s, levels, [np.interp(t, times, speeds[:, k]) for k in range(len(levels))]) for s in sigma]
    np.testing.assert_allclose(p["vel"][buffer, 0], u, atol=0.01 * np.abs(speeds).max())


@pytest.mark.slow
def test_a_wave_inlet_keeps_the_flumes_water(small_waves):
    """The water in the flume (its mass, in particles of rho0 dp^2), a whole period apart after
    the ramp, changes by under half of what the drift the inlet's return current balances
    would bring in a period, g H^2 / (8 c) T / dp^2 = 8.8 particles (c = L / T = 1.26 m/s); the
    waves carry some 30 particles to and fro in each half period. Measured: 2.3 particles lost
    over the two periods; 17 without the buffer's mass following its stretch (a particle that
    crosses under a crest carries (d + eta) / d of rho0 dp^2)."""
    counts = small_waves[1]
    whole = [counts[t] for t in (2.0, 3.0, 4.0)]
    drift = 9.81 * 0.06 ** 2 / (8 * 1.26) * 1.0 / 0.02 ** 2
    assert max(whole) - min(whole) <= drift / 2, counts
    assert max(counts.values()) - min(counts.values()) >= 20  # the waves do move water in and out


@pytest.mark.slow
def test_a_wave_inlet_makes_its_wave(small_waves):
    """The first harmonic at the gauge 0.4 m from the inlet's face over t = 2-4 s (two periods
    after the ramp and the waves' arrival) within 10 % of H/2 (measured 6.6 % short; 16 % short
    with the buffer's mass kept at rho0 dp^2 as its column stretches): the inlet's wave is the
    theory's, at H/dp = 3, with what SPH takes from it over 0.3 L. At H/dp 5, in the 0.4 m flume
    of cases/wave_inlet2d.yaml, the heights are within 2.2 % of H to two wavelengths
    (docs/open_boundaries.md)."""
    from taichisph.theory.waves import harmonic_amplitudes

    gauges = small_waves[2]
    t, eta = gauges["time"], gauges["near"]
    window = (t >= 2.0) & (t < 4.0)
    amplitude = harmonic_amplitudes(t[window], eta[window], 2 * np.pi / 1.0, 2)[0]
    assert abs(amplitude / 0.03 - 1) <= 0.10, amplitude


@pytest.mark.slow
def test_a_wave_inlet_runs_from_a_file_as_from_its_theory(waves_on_current, tmp_path):
    """tools/inlet_waves.py writes the table the theory makes, in the layout a wave model's output
    takes (its speeds with the current): the flume on its current driven by that file is bit for
    bit the one driven by its theory (0.1 s)."""
    import subprocess
    import sys

    from conftest import ROOT

    table = tmp_path / "waves.csv"
    run = subprocess.run([sys.executable, f"{ROOT}/tools/inlet_waves.py", "--height", "0.06", "--period", "1.0",
                          "--depth", str(WAVE_DEPTH), "--ramp", "1", "--current", "0.1", "--end", "4.0",
                          "-o", str(table)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    sim = ts.Simulation(small_wave_flume(tmp_path, {"file": "waves.csv"}, current=0.1))
    sim.run(until=0.1)
    one, two = waves_on_current[0], sim.particles()
    for key in ("pos", "vel", "rho", "id", "zone"):
        np.testing.assert_array_equal(one[key], two[key], err_msg=key)


@pytest.mark.parametrize("waves, key, expected", [
    ({"height": 0.06}, "open_boundaries[0].velocity.waves.period", "a value"),
    ({"height": 0.3, "period": 1.0}, "open_boundaries[0].box", "highest crest"),
    ({"file": "waves.csv", "height": 0.06, "period": 1.0}, "open_boundaries[0].velocity.waves", "not both"),
    ({"file": "waves.csv", "current": 0.1}, "open_boundaries[0].velocity.waves", "a file's speeds hold its current"),
    ({"height": 0.06, "period": 1.0, "current": -0.1}, "open_boundaries[0].velocity.waves.current", ">= 0"),
    ({"file": "missing.csv"}, "open_boundaries[0].velocity.waves.file", "an existing CSV file"),
    ({"file": "bad_header.csv"}, "open_boundaries[0].velocity.waves.file", "a header line"),
])
def test_wave_inlets_are_checked_before_any_work(tmp_path, waves, key, expected):
    (tmp_path / "bad_header.csv").write_text("time, eta, u\n0, 0, 0\n1, 0, 0\n")
    (tmp_path / "waves.csv").write_text("time,elevation,u@0,u@1\n0,0,0,0\n1,0,0,0\n")
    with pytest.raises(CaseError) as error:
        small_wave_flume(tmp_path, waves)
    assert error.value.path == key and expected in error.value.expected


def test_a_wave_inlet_needs_modified_dynamic_walls(tmp_path):
    with pytest.raises(CaseError) as error:
        small_wave_flume(tmp_path, overrides={"physics.boundary": "dbc"})
    assert error.value.path == "physics.boundary" and "mdbc with a wave inlet" in error.value.expected


@pytest.mark.slow
def test_two_ranks_cut_through_a_wave_inlet_give_the_bits_of_one(waves_on_current, tmp_path):
    """The small flume on its current to 1.5 s on two ranks cut across the depth (parallel.axis y:
    the face lies at y = 0.21 m, a dp above the still water, so the buffer's top rows cross it
    under each crest, and every buffer particle is a ghost of the upper rank): water made, drawn
    back and freed at the inlet, taken and freed at the outlet, relaxed towards the current in
    the damping zone, the surface level in front of each zone the maximum over both ranks, the
    buffers' ghosts refreshed after the zones set them (their mass too); the particles bit for
    bit those of one process."""
    small_wave_flume(tmp_path, current=0.1)  # the case file
    two = on_two_ranks(tmp_path / "case.yaml", 1.5, tmp_path / "two", "small_wave_inlet", "parallel.axis=y")
    one = waves_on_current[1]
    assert (one["id"] > waves_on_current[0]["id"].max()).sum() >= 10  # water made by 1.5 s
    for key in two:
        np.testing.assert_array_equal(two[key], one[key], err_msg=key)


@pytest.mark.slow
def test_waves_on_a_current_carry_its_mean_flow(waves_on_current):
    """The small flume's waves on a current of 0.1 m/s, out through an outlet at its far end: over
    the two periods from 1.5 s (the ramp's end has passed), the volume flux through a slab 0.2 m
    wide just in front of the inlet's face (sampled 50 times a period), over the still depth, is
    the current within 3 % (measured 1.6 % short; 12 % over if the inlet did not take the wave's
    own drift out of its table). Further along, the start's long wave between the inlet (which
    holds the flux) and the outlet (which holds the level) moves the flux of a period by up to
    6 %; over 7 periods it is 1.4 % short halfway to the damping zone. The gauge's first harmonic
    is H/2 within 10 % (measured 3.7 % short) at the absolute period: the table's velocities are
    the wave's seen from the moving water, its wavenumber the Doppler-shifted one (theory/waves.py)."""
    from taichisph.theory.waves import harmonic_amplitudes

    _, _, fluxes, gauges = waves_on_current
    assert abs(fluxes.mean() / WAVE_DEPTH / 0.1 - 1) <= 0.03, fluxes.mean() / WAVE_DEPTH
    window = gauges["time"] >= 1.5
    amplitude = harmonic_amplitudes(gauges["time"][window], gauges["near"][window], 2 * np.pi / 1.0, 2)[0]
    assert abs(amplitude / 0.03 - 1) <= 0.10, amplitude


@pytest.mark.parametrize("current", [0.0, 0.1, 0.3])
def test_an_inlets_waves_on_a_current_are_dopplers(current):
    """The theory a wave inlet tables on a current U (theory/waves.py): k solves (omega - k U)^2 =
    g k tanh(kd) to round-off; the surface's velocity under the crest less that under the trough
    is a sigma (cosh k (d + a) + cosh k (d - a)) / sinh kd (sigma = omega - k U: the wave seen from
    the moving water) to round-off; over a period the flux over the column, the integral of
    u (d + eta) over sigma, is U d to 1e-6 of it: the mean flow is the current, the wave's drift
    taken out."""
    import math

    from taichisph.theory.waves import inlet_waves, wavenumber

    period, depth, a = 1.0, WAVE_DEPTH, 0.03
    k, omega = wavenumber(period, depth, current=current), 2 * math.pi / period
    sigma = omega - k * current
    assert abs(sigma ** 2 - 9.81 * k * math.tanh(k * depth)) <= 1e-12 * sigma ** 2
    levels = np.linspace(0.0, 1.0, 21)
    times, eta, u = inlet_waves(2 * a, period, depth, 1, 0, 1.0, levels, rows_per_period=400, current=current)
    crest, trough = 100, 300  # t = T/4 and 3T/4
    swing = a * sigma * (math.cosh(k * (depth + a)) + math.cosh(k * (depth - a))) / math.sinh(k * depth)
    assert abs(u[crest, -1] - u[trough, -1] - swing) <= 1e-9 * swing
    one = slice(0, 400)
    column = 0.5 * ((u[one, 1:] + u[one, :-1]) * np.diff(levels)).sum(axis=1) * (depth + eta[one])
    assert abs(column.mean() - current * depth) <= 1e-6 * max(current, 0.1) * depth


def test_check_reports_the_zones_and_the_slots(capsys):
    """`taichisph check` on cases/wave_current2d.yaml: each zone, the wave inlet's table and its
    wavelength on the current (Doppler-shifted: 2.746 m, 2.393 m in still water), the slots."""
    from taichisph.cli import main

    assert main(["check", case_path("wave_current2d.yaml")]) in (0, None)
    out = capsys.readouterr().out
    assert "open_boundaries[0]: inlet waves" in out and "20 columns x 5 layers, water up to 0.4 m" in out
    assert "L = 2.746 m on a current of 0.2 m/s" in out
    assert "open_boundaries[1]: outlet outflow" in out and "particle slots: 18640" in out
