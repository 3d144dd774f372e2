"""The case keys of moving boundaries and wave absorption: `geometry[].motion` and `damping`.

A motion is one mapping or a list of them, run one after another: each moves the body during
[start, stop) and holds what it did afterwards. Translations (linear, sinusoidal, table of
displacements, piston) add up; rotations (rotation, sinusoidal with `angle`, table of angles,
flap) turn the body about one centre (and in 3D one axis) for the whole list, the centre moving
with the translations. Every check names the key, the value and what was expected; a table's file
is read here, so that a missing or unordered file stops the run before any work.
"""
from __future__ import annotations

import math

from ..theory import waves
from .series import read_series
from .schema import CaseError, Choice, Flag, ListOf, Number, Raw, Section, Vector, _join

ROTATIONS = ("rotation", "flap", "flap_spectrum", "flap_focused")
WAVEMAKERS = ("piston", "flap", "piston_spectrum", "flap_spectrum", "piston_focused", "flap_focused",
              "solitary")
SPECTRA = ("piston_spectrum", "flap_spectrum", "piston_focused", "flap_focused")  # wavemakers of many components
BREAKING = 0.78  # H/d at which a solitary wave breaks (McCowan 1894)
TYPES = ("linear", "rotation", "sinusoidal", "table") + WAVEMAKERS

MOTION = Section({
    "type": Choice(TYPES, doc="linear: constant velocity (and acceleration); rotation: constant angular "
                              "velocity (and acceleration) about `centre`; sinusoidal: a translation "
                              "`amplitude` or a rotation `angle`; table: displacement or angle from a CSV "
                              "file; piston, flap: a wavemaker for regular waves of `wave_height` and "
                              "`period` (first-order theory of Biesel & Suquet 1951, docs/formulation.md); "
                              "piston_spectrum, flap_spectrum: the same for an irregular sea from a JONSWAP "
                              "spectrum; piston_focused, flap_focused: a wave group whose components, "
                              "shaped by a JONSWAP spectrum, meet at `focus_distance` at `focus_time`; "
                              "solitary: a piston's stroke that makes one solitary wave of "
                              "`wave_height` (Goring 1978)"),
    "start": Number(0.0, low=0, doc="time the motion begins [s]"),
    "stop": Number(None, low=0, doc="time it ends [s]; default never"),
    "velocity": Vector(None, doc="linear: velocity [m/s]"),
    "acceleration": Raw(None, values="linear: a list of dim numbers [m/s^2]; rotation: a number [rad/s^2]",
                        doc="default 0"),
    "omega": Number(None, doc="rotation: angular velocity [rad/s], counter-clockwise about `axis` (2D: "
                              "from x towards y)"),
    "centre": Vector(None, doc="rotation, sinusoidal angle, table of angles: the centre of rotation; "
                               "flap, flap_spectrum: its hinge [m]"),
    "axis": Raw(None, values="a list of 3 numbers (3D only)", doc="3D rotations: the axis (default [0, 1, 0])"),
    "amplitude": Vector(None, doc="sinusoidal: translation amplitude [m]"),
    "angle": Number(None, doc="sinusoidal: rotation amplitude [rad]"),
    "period": Number(None, low=0, low_open=True, doc="sinusoidal, piston, flap: period [s]"),
    "phase": Number(0.0, doc="sinusoidal, piston, flap: phase [rad]"),
    "file": Raw(None, values="a path, relative to the case file",
                doc="table: a CSV of time and displacement (dim columns) or time and angle, `#` lines "
                    "and a header line allowed; times increasing"),
    "of": Choice(["displacement", "angle"], "displacement", doc="table: what the columns after time hold"),
    "wave_height": Number(None, low=0, low_open=True, doc="piston, flap, solitary: target wave height H [m]"),
    "depth": Number(None, low=0, low_open=True,
                    doc="wavemakers: still-water depth in front of the paddle [m]"),
    "order": Number(1, low=1, high=2, integer=True,
                    doc="piston: 1, or 2 for second-order generation (Madsen 1971)"),
    "absorb": Flag(False, doc="piston: correct the paddle's velocity from the surface measured in front of it "
                              "so that waves coming back leave through it (active absorption, Schäffer & "
                              "Klopman 2000; bodies/absorption.py)"),
    "ramp": Number(2.0, low=0, doc="wavemakers: periods (peak periods for a spectrum) over which the "
                                   "motion grows from rest"),
    "significant_height": Number(None, low=0, low_open=True,
                                 doc="piston_spectrum, flap_spectrum: the sea's significant wave height "
                                     "Hm0 = 4 sqrt(m0) [m]"),
    "peak_period": Number(None, low=0, low_open=True, doc="spectra and focused groups: peak period Tp [s]"),
    "gamma": Number(3.3, low=1, doc="spectra and focused groups: JONSWAP peak enhancement (1: "
                                    "Pierson-Moskowitz)"),
    "components": Number(64, low=1, integer=True,
                         doc="spectra and focused groups: linear waves the spectrum is cut into (equal "
                             "frequency bins: the sea repeats after components / (bandwidth) seconds)"),
    "frequency_range": Raw([0.5, 2.5], values="[low, high], multiples of the peak frequency, 0 < low < high",
                           doc="spectra and focused groups: the band the components cover"),
    "focus_amplitude": Number(None, low=0, low_open=True,
                              doc="piston_focused, flap_focused: the crest of the components' linear sum at "
                                  "the focus [m]"),
    "focus_distance": Number(None, low=0, doc="piston_focused, flap_focused: the focus's distance from the "
                                              "paddle's rest position [m]"),
    "focus_time": Number(None, low=0, doc="piston_focused, flap_focused: the time of the focus [s]"),
    "seed": Number(0, low=0, integer=True, doc="piston_spectrum, flap_spectrum: seed of the components' "
                                               "random phases"),
    "hinge_depth": Number(None, low=0, low_open=True,
                          doc="flap, flap_spectrum: depth of the hinge below the still-water surface [m]; default "
                              "`depth` (hinged at the floor)"),
}, doc="prescribed motion of a boundary body: one motion, or a list run one after another")

DAMPING = Section({
    "from": Vector(doc="a point on the plane where damping begins [m]"),
    "to": Vector(doc="a point on the plane where it is full; the zone's normal is to - from"),
    "strength": Number(10.0, low=0, doc="v <- v (1 - dt strength f^2), f the fraction of the way from "
                                        "`from` to `to`"),
    "velocity": Vector(None, doc="the velocity the zone relaxes the water towards [m/s], v <- V + (v - V) "
                                 "(1 - dt strength f^2): a current's, so that the zone absorbs the waves on it "
                                 "and lets the current through; default at rest"),
}, doc="zones where the fluid's velocity is damped, to absorb waves (DualSPHysics' damping zone)")
DAMPING_LIST = ListOf(DAMPING, default=[], doc="wave absorption zones")

SPECTRUM = ("gamma", "components", "frequency_range", "seed", "ramp")
FOCUSED = ("focus_amplitude", "focus_distance", "focus_time", "peak_period", "depth")
FOCUSED_OPTIONS = ("gamma", "components", "frequency_range", "ramp")
# the keys each type takes beyond type, start and stop (with the ones it needs first)
KEYS = {
    "linear": (("velocity",), ("acceleration",)),
    "rotation": (("omega", "centre"), ("acceleration", "axis")),
    "sinusoidal": (("period",), ("amplitude", "angle", "centre", "axis", "phase")),
    "table": (("file",), ("of", "centre", "axis")),
    "piston": (("wave_height", "period", "depth"), ("phase", "order", "ramp", "absorb")),
    "flap": (("wave_height", "period", "depth", "centre"), ("phase", "ramp", "hinge_depth", "axis")),
    "piston_spectrum": (("significant_height", "peak_period", "depth"), SPECTRUM),
    "flap_spectrum": (("significant_height", "peak_period", "depth", "centre"),
                      SPECTRUM + ("hinge_depth", "axis")),
    "piston_focused": (FOCUSED, FOCUSED_OPTIONS),
    "flap_focused": (FOCUSED + ("centre",), FOCUSED_OPTIONS + ("hinge_depth", "axis")),
    "solitary": (("wave_height", "depth"), ()),
}


def check_motions(raw, path, ctx, case_dir):
    """A boundary entry's `motion` (one mapping or a list) as a list of checked motions."""
    items = raw if isinstance(raw, list) else [raw]
    if not items:
        raise CaseError(path, raw, "a motion or a list of motions")
    motions = []
    for k, item in enumerate(items):
        where = f"{path}[{k}]" if isinstance(raw, list) else path
        motions.append(_check_motion(MOTION.check(item, where, ctx), item, where, ctx, case_dir))
    rotating = [m for m in motions if m.rotates]
    for m in rotating[1:]:
        if m.centre != rotating[0].centre or m.axis != rotating[0].axis:
            raise CaseError(_join(m.path, "centre"), m.centre, f"the centre and axis of the body's first rotation "
                                                              f"({rotating[0].centre}, axis {rotating[0].axis})")
    return motions


def _check_motion(m, raw, path, ctx, case_dir):
    needed, optional = KEYS[m.type]
    allowed = set(needed) | set(optional) | {"type", "start", "stop"}
    for key in raw:
        if key not in allowed:
            raise CaseError(_join(path, key), raw[key], f"no '{key}' for a {m.type} motion; it takes "
                                                        + ", ".join(sorted(allowed)))
    for key in needed:
        if getattr(m, key) is None:
            raise CaseError(_join(path, key), None, f"a value (a {m.type} motion needs it)")
    if m.stop is not None and m.stop <= m.start:
        raise CaseError(_join(path, "stop"), m.stop, f"a time after start ({m.start})")
    m.path = path
    m.rotates = m.type in ROTATIONS or (m.type == "sinusoidal" and m.angle is not None) or \
        (m.type == "table" and m.of == "angle")
    if m.type == "sinusoidal" and (m.amplitude is None) == (m.angle is None):
        raise CaseError(path, raw, "exactly one of 'amplitude' (a translation) or 'angle' (a rotation)")
    if m.rotates and m.centre is None:
        raise CaseError(_join(path, "centre"), None, "the centre of rotation")
    if not m.rotates and m.centre is not None:
        raise CaseError(_join(path, "centre"), m.centre, f"no centre for a {m.type} translation")
    m.axis = _axis(m, path, ctx) if m.rotates else None
    if m.type == "linear":
        m.acceleration = Vector(default=None).check(m.acceleration, _join(path, "acceleration"), ctx) \
            if m.acceleration is not None else [0.0] * ctx["dim"]
    elif m.type == "rotation":
        m.acceleration = 0.0 if m.acceleration is None else Number().check(m.acceleration,
                                                                            _join(path, "acceleration"), ctx)
    if m.type in SPECTRA:
        m.frequency_range = _band(m.frequency_range, _join(path, "frequency_range"))
    if m.type.endswith("_focused"):
        _check_focus(m, path)
    if m.type.startswith("flap") and m.hinge_depth is not None and m.hinge_depth > m.depth + 1e-12:
        raise CaseError(_join(path, "hinge_depth"), m.hinge_depth, f"at most the depth ({m.depth} m)")
    if m.type == "solitary" and m.wave_height >= BREAKING * m.depth:
        raise CaseError(_join(path, "wave_height"), m.wave_height, f"a height below the breaking limit, "
                                                                   f"{BREAKING:g} x depth ({BREAKING * m.depth:g} m)")
    if m.type == "table":
        m.times, m.values = _read_table(m, _join(path, "file"), ctx, case_dir)
        m.start, m.stop = float(m.times[0]), float(m.times[-1])
    return m


def _check_focus(m, path):
    """A focused group's slowest component (the band's highest frequency) must leave the paddle
    after its ramp: it meets the others at the focus only if it set out at t_f - x_f / c_g."""
    slowest = waves.group_velocity(m.peak_period / m.frequency_range[1], m.depth)
    earliest = m.focus_distance / slowest + m.ramp * m.peak_period
    if m.focus_time < earliest:
        raise CaseError(_join(path, "focus_time"), m.focus_time,
                        f"at least {earliest:.3g} s: the ramp ({m.ramp:g} peak periods) and the slowest "
                        f"component's travel to the focus ({m.focus_distance:g} m at {slowest:.3g} m/s, "
                        f"frequency {m.frequency_range[1]:g} / Tp)")


def _band(value, path):
    ok = isinstance(value, (list, tuple)) and len(value) == 2 and \
        all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    if not ok or not 0 < value[0] < value[1]:
        raise CaseError(path, value, "[low, high]: two multiples of the peak frequency, 0 < low < high")
    return [float(v) for v in value]


def _axis(m, path, ctx):
    """The unit axis of a rotation: [0, 0, 1] in 2D (counter-clockwise from x towards y)."""
    if ctx["dim"] == 2:
        if m.axis is not None:
            raise CaseError(_join(path, "axis"), m.axis, "no axis in 2D (rotations turn from x towards y)")
        return [0.0, 0.0, 1.0]
    axis = Vector().check(m.axis, _join(path, "axis"), ctx) if m.axis is not None else [0.0, 1.0, 0.0]
    norm = math.sqrt(sum(a * a for a in axis))
    if norm == 0:
        raise CaseError(_join(path, "axis"), m.axis, "a non-zero vector")
    return [a / norm for a in axis]


def _read_table(m, path, ctx, case_dir):
    """(times, values (n, columns)) of a motion table; columns = dim for displacements, 1 for angles."""
    columns = ctx["dim"] if m.of == "displacement" else 1
    return read_series(m.file, path, case_dir, columns, "the displacement" if columns > 1 else "the angle")


def check_wavemaker_depth(body, fluids, dp):
    """A piston's or flap's `depth` against the still water in front of the paddle (within dp)."""
    dim = len(body.shape.min)
    front = body.shape.max[0]
    for m in body.motion:
        if m.type not in WAVEMAKERS:
            continue
        ahead = [f.shape for f in fluids if f.shape.min[0] >= front - dp and f.shape.min[0] <= front + 2 * dp]
        if not ahead:
            raise CaseError(_join(m.path, "depth"), m.depth, f"water in front of the paddle (a fluid box starting "
                                                             f"at x = {front:g} m)")
        still = max(s.max[dim - 1] for s in ahead) - min(s.min[dim - 1] for s in ahead)
        if abs(still - m.depth) > dp:
            raise CaseError(_join(m.path, "depth"), m.depth, f"the still-water depth in front of the paddle, "
                                                             f"{still:g} m (within dp = {dp:g} m)")
