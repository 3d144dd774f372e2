"""Validation against exact solutions: the hydrostatic tank, transient Poiseuille flow, the
Taylor-Green vortex and a standing gravity wave's own damping."""
import math

import numpy as np

from ...theory import waves
from .. import references as ref
from ..measures import first_harmonic
from ..spec import Run, Spec, gauge_table


def hydrostatic_measure(report, run, case, sim):
    sim.run()
    data = gauge_table(case)
    late = data["time"] >= 0.5
    report.panel("t [s]", "P [Pa]")
    for g in case.gauges:
        if g.type == "pressure":
            depth = 0.5 - g.at[1]
            expected = 1000 * 9.81 * depth
            column = data[g.name.replace(".", "")]
            mean = float(column[late].mean())
            report.row(f"P at depth {depth:.2f} m [Pa]", mean, expected, abs(mean - expected) / expected)
            report.curve(f"depth {depth:.2f} m", data["time"], column)
            report.curve(None, data["time"], np.full(len(data), expected), "k:")


HYDROSTATIC = Spec(
    name="hydrostatic", title="Hydrostatic tank (cases/still_water.yaml)",
    definition="error = |mean P over t >= 0.5 s - rho0 g depth| / (rho0 g depth)",
    case="still_water.yaml", measure=hydrostatic_measure,
    tiers={"quick": [Run("", {"time.end": 1.0})], "full": [Run("", {"dp": 0.01, "time.end": 2.0})]})


NU, FORCE, WIDTH = 1e-6, 2e-4, 1e-3  # cases/validation/poiseuille.yaml: viscosity, body force, plate gap
POISEUILLE_TIMES = (0.0225, 0.045, 0.1125, 0.225, 1.0)  # Morris et al.'s times, then steady


def poiseuille_measure(report, run, case, sim):
    label, outside = run.params["label"], run.params["outside"]
    w = WIDTH + 2 * outside * case.dp
    u_max = FORCE * w ** 2 / (8 * NU)
    for t in POISEUILLE_TIMES:
        sim.run(until=t)
        p = sim.particles()
        fluid = p["kind"] == 0
        y = p["pos"][fluid, 1] + outside * case.dp
        u = p["vel"][fluid, 0]
        exact = ref.poiseuille_velocity(y, sim.time, w, NU, FORCE)
        report.row(f"u(y) at t = {sim.time:.4f} s, {label}", float(u.max()), float(exact.max()),
                   float(np.abs(u - exact).max() / u_max), key=f"profile, {label}")
        yy = np.linspace(0, w, 100)  # the series solution for this wall, dashed for mDBC's
        report.curve(None, ref.poiseuille_velocity(yy, sim.time, w, NU, FORCE) * 1e6, (yy - outside * case.dp) * 1e3,
                     "k-" if label == "DBC" else "k--")
        order = np.argsort(y)
        report.curve(f"t = {t:g} s, {label}" if t == 1.0 else None, u[order] * 1e6, p["pos"][fluid, 1][order] * 1e3,
                     "o" if label == "DBC" else "x")


def poiseuille_runs(resolution):
    """DBC puts the wall at the first row of wall particles, dp/2 outside the plate's face; mDBC
    with no-slip wall velocities at the face itself ("outside", in dp)."""
    return [Run("DBC", resolution, {"label": "DBC", "outside": 0.5}),
            Run("mDBC_no-slip", {"physics.boundary": "mdbc", "physics.wall_velocity": "no_slip", **resolution},
                {"label": "mDBC no-slip", "outside": 0.0})]


POISEUILLE = Spec(
    name="poiseuille", title="Transient Poiseuille flow (cases/validation/poiseuille.yaml)",
    definition="error = max over particles |u - u_series| / u_max,steady (the series solution of Morris, Fox & "
               "Zhu 1997); with dynamic boundaries (DBC) the walls at the first wall-particle rows (width L + dp), "
               "with modified ones and no-slip wall velocities (mDBC no-slip) at the plates' faces (width L)",
    case="validation/poiseuille.yaml", measure=poiseuille_measure,
    begin=lambda report, tier: report.panel("u [um/s]", "y [mm]"),
    tiers={"test": poiseuille_runs({}), "quick": poiseuille_runs({}), "full": poiseuille_runs({"dp": 2.5e-5})},
    # DBC: 5 % of the steady u_max, as its wall is only known to about dp/4 (English et al. 2021), which
    # moves u_max by about 2.5 % at L/dp = 20; mDBC no-slip: its wall is the face, exactly, and 3 % is
    # the scheme's own error at L/dp = 20 (2.4 % at steady state)
    tolerance={"profile, DBC": 0.05, "profile, mDBC no-slip": 0.03})


TG_REYNOLDS = 100.0


def taylor_green_measure(report, run, case, sim):
    sim.set_fluid(velocity=ref.taylor_green_velocity, pressure=ref.taylor_green_pressure)
    times, speeds = [0.0], [1.0]
    for t in np.arange(0.1, case.time.end + 1e-9, 0.1):
        sim.run(until=t)
        p = sim.particles()
        times.append(sim.time)
        speeds.append(float(np.linalg.norm(p["vel"], axis=1).max()))
        exact = math.exp(-8 * math.pi ** 2 * sim.time / TG_REYNOLDS)
        report.row(f"max speed at t = {sim.time:.2f} s", speeds[-1], exact, abs(speeds[-1] - exact) / exact,
                   key="max speed")
        field = ref.taylor_green_velocity(p["pos"], sim.time)
        l2 = float(np.sqrt(((p["vel"] - field) ** 2).sum(1).mean() / (field ** 2).sum(1).mean()))
        report.row(f"velocity field, relative L2 difference at t = {sim.time:.2f} s", None, None, l2, key="field")
    tt = np.linspace(0, case.time.end, 100)
    report.panel("t [s]", "max|u| [m/s]")
    report.curve("taichisph", np.array(times), np.array(speeds), "o")
    report.curve("exp(-8 pi^2 t/Re)", tt, np.exp(-8 * math.pi ** 2 * tt / TG_REYNOLDS), "k-")


TAYLOR_GREEN = Spec(
    name="taylor_green", title="Taylor-Green vortex, Re = 100 (cases/validation/taylor_green.yaml)",
    definition="max speed: error = abs(max speed - exp(-8 pi^2 t / Re)) / exp(-8 pi^2 t / Re); velocity "
               "field: the relative L2 norm of the difference from the exact field",
    case="validation/taylor_green.yaml", measure=taylor_green_measure,
    tiers={"test": [Run("", {"time.end": 0.5})], "quick": [Run("", {"time.end": 0.5})],
           "full": [Run("", {"dp": 0.01})]},
    # 3 % on max|u| and 5 % on the field at 50 x 50 with shifting: published WCSPH/TVF results at 50^2
    # (Adami et al. 2013) stay within 1-2 %, and the field's norm carries the particle noise too
    tolerance={"max speed": 0.03, "field": 0.05})


SW_AMPLITUDE, SW_LENGTH, SW_DEPTH, G = 0.05, 2.4, 0.4, 9.81
SW_K = 2 * math.pi / SW_LENGTH
SW_OMEGA = math.sqrt(G * SW_K * math.tanh(SW_K * SW_DEPTH))
SW_GROUP = waves.group_velocity(2 * math.pi / SW_OMEGA, SW_DEPTH, G)


def standing_wave_run(dp, coefh):
    floor = -math.ceil(2 * coefh * math.sqrt(2) - 1e-9) * dp  # the floor as deep as the support 2h
    return Run(f"dp{dp:g}_h{coefh:g}", {"dp": dp, "physics.coefh": coefh, "domain.min": [0, floor],
                                        "geometry.1.boundary.box.min": [0, floor]})


def standing_wave_measure(report, run, case, sim):
    sim.set_fluid(velocity=lambda x: ref.standing_wave_velocity(x, SW_AMPLITUDE, SW_K, SW_DEPTH, 1.2))
    sim.run()
    data = gauge_table(case)
    t, eta = data["time"], data["crest"] - SW_DEPTH
    label = f"dp = {case.dp:g} m, coefh {case.physics.coefh:g}"
    late = t >= 0.5
    period = 2 * math.pi / SW_OMEGA
    measured = float(np.diff(waves.up_crossings(t[late], eta[late])).mean())
    report.row(f"period [s], {label}", measured, period, abs(measured / period - 1))
    times, heights = first_harmonic(t, eta, SW_OMEGA)
    rate = -float(np.polyfit(times, np.log(heights), 1)[0])
    report.row(f"decay rate [1/s], {label}", rate)
    report.row(f"loss of height per wavelength, {label}", 1 - math.exp(-rate * SW_LENGTH / SW_GROUP))
    report.curve(label, t, eta)


STANDING_WAVE = Spec(
    name="standing_wave", title="A standing wave in a periodic channel (cases/validation/standing_wave2d.yaml)",
    definition=f"L = {SW_LENGTH:g} m, d = {SW_DEPTH:g} m, a = {SW_AMPLITUDE:g} m; period: mean zero up-crossing "
               "period at the crest over t >= 0.5 s, against linear theory; decay rate: the slope against t of log "
               "of the crest's first-harmonic amplitude over windows one period long, half a period apart, where "
               f"water's own viscosity gives 2 nu k^2 = {2e-6 * SW_K * SW_K:.1e} /s; loss per wavelength: the height "
               "a progressive wave of this period would lose travelling one wavelength at the group velocity "
               f"({SW_GROUP:.2f} m/s) at that rate",
    case="validation/standing_wave2d.yaml", measure=standing_wave_measure,
    begin=lambda report, tier: report.panel("t [s]", "surface at the crest [m]", "the crest's elevation"),
    tiers={"quick": [standing_wave_run(0.02, 1.0), standing_wave_run(0.02, 1.5)],
           "full": [standing_wave_run(dp, h) for dp, h in ((0.02, 1.0), (0.02, 1.5), (0.0125, 1.5), (0.01, 1.5))]})
