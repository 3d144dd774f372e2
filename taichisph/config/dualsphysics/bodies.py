"""Bodies that move, from GenCase's XML: floating bodies (floatings), wave paddles (wavepaddles) and
prescribed motions (motion/objreal chains) as taichisph's floating entries and motions."""
import math
import os

import numpy as np

from ..series import write_table
from .values import ImportError_, inertia, number, number_vector


def read_floatings(imp):
    """Each floating's body as a floating box: its density or mass, centre, inertia, constraints, initial motion."""
    for k, element in enumerate(imp.root.iterfind("casedef/floatings/floating")):
        where = f"floatings/floating[{k}]"
        entry = imp.body(element.get("mkbound"), where)
        if entry is None:
            continue
        shape = entry.pop("boundary")
        name = entry.pop("name")
        entry.update(floating={"box": shape["box"]} if "box" in shape else shape, name=name)
        if shape.get("layers"):
            imp.notes[imp.case["geometry"].index(entry)] = "drawn hollow: a floating box is filled here"
        rhop, mass = _given(element, "rhopbody"), _given(element, "massbody")
        if rhop is not None:
            entry["density"] = number(rhop, f"{where}.rhopbody")
        elif mass is not None:
            entry["mass"] = number(mass, f"{where}.massbody")
        else:
            raise ImportError_(f"{where}: needs rhopbody or massbody")
        for child in element:
            tag = child.tag
            if tag in ("rhopbody", "massbody") or tag.startswith("_"):
                continue
            if tag == "center":
                entry["centre"] = imp.vector(child)
            elif tag == "inertia" and imp.dim == 2:
                entry["inertia"] = number(child.get("y", child.get("value")), f"{where}/inertia")
            elif tag == "inertia":
                entry["inertia"] = inertia(child, where)
            elif tag in ("translationDOF", "rotationDOF"):
                free = {a: number(child.get(a, "1"), f"{where}/{tag}.{a}") != 0 for a in "xyz"}
                # DualSPHysics' axis -> taichisph's: in 2D its x-z plane is our x-y, its rotation about y ours about z
                axes = ({"x": "x", "z": "y"} if tag == "translationDOF" else {"y": "z"}) if imp.dim == 2 else \
                    {a: a for a in "xyz"}
                key = "translate" if tag == "translationDOF" else "rotate"
                entry.setdefault("constraints", {})[key] = [ours for theirs, ours in axes.items() if free[theirs]]
            elif tag == "velini":
                entry["floating"]["velocity"] = imp.vector(child)
            elif tag == "omegaini":  # in 2D about y: x turns towards -z, clockwise in taichisph's x-y plane
                omega = [number(child.get(a, "0"), f"{where}/omegaini.{a}") for a in "xyz"]
                entry["floating"]["omega"] = -omega[1] if imp.dim == 2 else omega
                imp.notes[imp.case["geometry"].index(entry)] = "omegaini read as rad/s"
            else:
                imp.drop(f"{where}/{tag}", "not read")


def _given(element, name):
    """A floating's value, as an attribute (rhopbody="500") or a child (<rhopbody value="500"/>)."""
    if element.get(name) is not None:
        return element.get(name)
    child = element.find(name)
    return child.get("value") if child is not None else None


def _regular_piston(imp, value, where, paddle=None):
    """A regular piston's motion and the keys it read."""
    motion = {"type": "piston", "wave_height": number(value.get("waveheight"), f"{where}/waveheight"),
              "period": number(value.get("waveperiod"), f"{where}/waveperiod"),
              "depth": number(value.get("depth"), f"{where}/depth")}
    if number(value.get("phase", "0"), f"{where}/phase"):
        motion["phase"] = number(value["phase"], f"{where}/phase") * math.pi  # DualSPHysics gives it in units of pi
    if int(number(value.get("waveorder", "1"), f"{where}/waveorder")) != 1:
        motion["order"] = int(number(value["waveorder"], f"{where}/waveorder"))
    motion["ramp"] = number(value.get("ramp", "0"), f"{where}/ramp")
    return motion, {"waveheight", "waveperiod", "depth", "phase", "waveorder", "ramp"}, None


def _regular_flap(imp, value, where, paddle):
    """A regular flap (_hinged): its motion, the keys it read and a note."""
    motion, read, _ = _regular_piston(imp, value, where)
    if "order" in motion:
        imp.drop(f"{where}/waveorder", "a second-order flap: taichisph's flap is first order (read as first)")
        del motion["order"]
    return _hinged(imp, motion, "flap", value, where, paddle), read | {"variabledraft"}, \
        "the floor taken at flapaxis0's height"


def _irregular_flap(imp, value, where, paddle):
    """A flap (_hinged) making a sea from a spectrum (_irregular_piston's): its motion, the keys it
    read and a note."""
    motion, read, note = _irregular_piston(imp, value, where)
    return _hinged(imp, motion, "flap_spectrum", value, where, paddle), read | {"variabledraft"}, \
        f"{note}; the floor taken at flapaxis0's height"


def _hinged(imp, motion, kind, value, where, paddle):
    """`motion` made a flap's of type `kind`, hinged on the axis flapaxis0 -> flapaxis1,
    `variabledraft` below the floor (negative: above it; GenCase's sign), the floor taken at
    flapaxis0's height; None (with a line) for a hinge taichisph's flap cannot have."""
    p0, p1 = (number_vector(_child(paddle, k, where), f"{where}/{k}") for k in ("flapaxis0", "flapaxis1"))
    draft = number(value.get("variabledraft", "0"), f"{where}/variabledraft")
    if draft > 0:
        imp.drop(f"{where}/variabledraft", f"{draft}: a hinge below the floor (taichisph's flap hinges at or above it)")
        return None
    axis = [b - a for a, b in zip(p0, p1)]
    if imp.dim == 2 and (axis[0] or axis[2]):
        imp.drop(where, "a 2D flap whose hinge is not along y")
        return None
    hinge = [p0[0], p0[2] - draft] if imp.dim == 2 else [p0[0], p0[1], p0[2] - draft]
    motion.update(type=kind, centre=hinge)
    if draft:
        motion["hinge_depth"] = motion["depth"] + draft
    if imp.dim == 3:
        length = math.sqrt(sum(v * v for v in axis))
        motion["axis"] = [v / length for v in axis]
    return motion


def _solitary_piston(imp, value, where, paddle):
    """A piston making one solitary wave: taichisph's is Goring's (1978) first-order wave, whatever
    DualSPHysics' `theory`; its motion, the keys it read and a note. Several waves (<wave>
    elements) are not read."""
    waves = paddle.findall("wave")
    if len(waves) > 1:
        imp.drop(where, f"{len(waves)} solitary waves: taichisph's solitary paddle makes one")
        return None, set(), None
    height = value.get("waveheight") if not waves else waves[0].get("waveheight", waves[0].findtext("waveheight"))
    motion = {"type": "solitary", "wave_height": number(height, f"{where}/waveheight"),
              "depth": number(value.get("depth"), f"{where}/depth")}
    theory = value.get("theory", "1")
    return motion, {"waveheight", "depth", "theory", "durationcoef"}, \
        f"a solitary wave (theory {theory}) made by Goring's piston (first order); durationcoef not needed"


def _irregular_piston(imp, value, where, paddle=None):
    """A piston making a sea from a spectrum: its motion, the keys it read and a note (taichisph's
    components are equal frequency bins with their own random phases: the same spectrum, not the
    same record)."""
    period = number(value.get("waveperiod"), f"{where}/waveperiod")
    kind = (value.get("spectrum") or "jonswap").lower()
    if kind not in ("jonswap", "pierson-moskowitz"):
        raise ImportError_(f"{where}/spectrum: got {kind!r}, expected jonswap or pierson-moskowitz")
    motion = {"type": "piston_spectrum", "significant_height": number(value.get("waveheight"), f"{where}/waveheight"),
              "peak_period": period, "depth": number(value.get("depth"), f"{where}/depth"),
              "gamma": number(value.get("peakcoef", "3.3"), f"{where}/peakcoef") if kind == "jonswap" else 1.0}
    if value.get("waves") is not None:
        motion["components"] = int(number(value["waves"], f"{where}/waves"))
    if value.get("randomseed") is not None:
        motion["seed"] = int(number(value["randomseed"], f"{where}/randomseed"))
    motion["ramp"] = number(value.get("ramptime", "0"), f"{where}/ramptime") / period  # peak periods
    note = (f"a {kind} sea: taichisph's components (equal frequency bins over its default band, their own "
            "random phases) give the same spectrum, not DualSPHysics' record; ramptime in peak periods")
    return motion, {"waveheight", "waveperiod", "depth", "spectrum", "peakcoef", "waves", "randomseed",
                    "ramptime", "discretization", "serieini"}, note


PADDLES = {"piston": _regular_piston, "piston_spectrum": _irregular_piston, "flap": _regular_flap,
           "flap_spectrum": _irregular_flap, "piston_solitary": _solitary_piston}


def read_paddles(imp):
    """Wave paddles (regular pistons and flaps, a piston's or a flap's sea from a spectrum, a
    piston's solitary wave) as their bodies' motions; then every other objreal's motion chain."""
    moving = {}  # mkbound -> the objreal element: a body with a prescribed motion
    for k, obj in enumerate(imp.root.iterfind("casedef/motion/objreal")):
        moving[obj.get("ref")] = (obj, f"motion/objreal[{k}]")
    paddles = imp.root.find("execution/special/wavepaddles")
    driven = set()
    for k, paddle in enumerate(paddles if paddles is not None else []):
        where = f"wavepaddles/{paddle.tag}[{k}]"
        if paddle.tag.startswith("_"):
            continue
        reader = PADDLES.get(paddle.tag)
        if reader is None:
            imp.drop(where, "not read yet (taichisph import reads piston, piston_spectrum, piston_solitary, flap "
                            "and flap_spectrum)")
            continue
        mkbound = paddle.find("mkbound").get("value") if paddle.find("mkbound") is not None else None
        entry = imp.body(mkbound, where)
        if entry is None:
            continue
        value = {c.tag: c.get("value") for c in paddle if c.get("value") is not None}
        direction = paddle.find("pistondir")
        if direction is not None and imp.vector(direction)[1:] != [0.0] * (imp.dim - 1):
            imp.drop(where, "a piston that does not move along x")
            continue
        motion, read, note = reader(imp, value, where, paddle)
        if motion is None:
            continue
        if number(value.get("start", "0"), f"{where}/start"):
            motion["start"] = number(value["start"], f"{where}/start")
        duration = number(value.get("duration", "0"), f"{where}/duration")
        if duration > 0:
            motion["stop"] = motion.get("start", 0.0) + duration
        for tag in sorted(set(value) - read - {"start", "duration", "mkbound"}):
            imp.drop(f"{where}/{tag}", "not read")
        entry["motion"] = motion
        if note:
            imp.notes[imp.case["geometry"].index(entry)] = note
        driven.add(mkbound)
    for ref, (obj, where) in moving.items():
        kinds = {c.tag for c in obj if c.tag != "begin" and not c.tag.startswith("_")}
        if ref in driven and kinds <= {"mvnull"}:
            continue  # the paddle's declared motion, which the wave paddle drives
        if ref in driven:
            imp.drop(where, f"mkbound {ref} is a wave paddle: its own motion is not read")
            continue
        entry = imp.body(ref, where)
        motions = _motion_chain(imp, obj, where) if entry is not None else None
        if motions:
            entry["motion"] = motions[0] if len(motions) == 1 else motions


def _motion_chain(imp, obj, where):
    """The taichisph motions of an objreal: from `begin mov` at `begin start`, each segment for its
    `duration` then its `next`, until the run's end (a chain that loops is unrolled). A segment
    without its own initial velocity (mvrectace) or phase (the sinusoids) goes on from the one
    before, as in DualSPHysics."""
    begins = obj.findall("begin")
    if len(begins) != 1:
        imp.drop(where, f"{len(begins)} begin elements: taichisph import reads one")
        return None
    begin = begins[0]
    segments = {c.get("id"): c for c in obj if c.tag != "begin" and not c.tag.startswith("_")}
    t = number(begin.get("start", "0"), f"{where}/begin.start")
    end = imp.time["end"]
    if begin.get("finish") is not None:
        end = min(end, number(begin.get("finish"), f"{where}/begin.finish"))
    motions, current, pivot, carried = [], begin.get("mov"), None, {}
    while current is not None and t < end:
        seg = segments.get(current)
        if seg is None:
            imp.drop(where, f"no motion with id {current}")
            return None
        if len(motions) > 10000:
            imp.drop(where, "a chain of more than 10000 segments before the run's end")
            return None
        duration = seg.get("duration")
        length = number(duration, f"{where}/{seg.tag}.duration") if duration is not None else None
        stop = min(t + length, end) if length is not None else None
        motion = _segment(imp, seg, f"{where}/{seg.tag}[id {current}]", carried, length, t)
        if motion is False:
            return None
        if motion:
            turn = (motion.get("centre"), motion.get("axis"))
            rotates = motion["type"] == "rotation" or "angle" in motion or motion.get("of") == "angle"
            if rotates and pivot not in (None, turn):
                imp.drop(where, "rotations about different axes: taichisph turns a body about one axis")
                return None
            pivot = turn if rotates else pivot
            motions.append({**motion, **({"start": round(t, 12)} if t else {}),
                            **({"stop": round(stop, 12)} if stop is not None else {})})
        if stop is None:
            break
        t, current = stop, seg.get("next")
    return motions


def _child(seg, name, where):
    """The child element `name` of a motion segment; its absence stops the import, named."""
    element = seg.find(name)
    if element is None:
        raise ImportError_(f"{where}: needs <{name}>")
    return element


def _axis(imp, seg, where):
    """(centre, axis) of a rotation about axisp1 -> axisp2; in 2D the axis must be y, and the
    sign that turns DualSPHysics' angle into taichisph's (about +y x turns towards -z: clockwise in
    taichisph's x-y plane). False (with a line) for another 2D axis."""
    p1, p2 = (number_vector(_child(seg, k, where), f"{where}/{k}") for k in ("axisp1", "axisp2"))
    axis = [b - a for a, b in zip(p1, p2)]
    length = math.sqrt(sum(v * v for v in axis))
    if length == 0:
        raise ImportError_(f"{where}: axisp1 and axisp2 are the same point")
    if imp.dim == 3:
        return {"centre": p1, "axis": [v / length for v in axis]}, 1.0
    if abs(abs(axis[1]) - length) > 1e-9 * length:
        imp.drop(where, "a 2D rotation about an axis other than y")
        return False, 0.0
    return {"centre": [p1[0], p1[2]]}, (-1.0 if axis[1] > 0 else 1.0)


def _segment(imp, seg, where, carried, duration, start):
    """One motion segment from time `start`: a taichisph motion (without start and stop), None for
    a pause, False (with a line) for one taichisph import does not read. `carried` holds what the
    next segment may go on from: the velocity an accelerated one ends at, a sinusoid's phase."""
    radians = math.pi / 180 if seg.get("anglesunits", "degrees") == "degrees" else 1.0
    follows = carried.copy()
    carried.clear()
    if seg.tag in ("wait", "mvnull"):
        return None
    if seg.tag == "mvrect":
        carried["velocity"] = imp.vector(_child(seg, "vel", where))
        return {"type": "linear", "velocity": carried["velocity"]}
    if seg.tag == "mvrectace":
        velocity = imp.vector(seg.find("velini")) if seg.find("velini") is not None else \
            follows.get("velocity", [0.0] * imp.dim)
        acceleration = imp.vector(_child(seg, "ace", where))
        if duration is not None:
            carried["velocity"] = [v + a * duration for v, a in zip(velocity, acceleration)]
        return {"type": "linear", "velocity": velocity, "acceleration": acceleration}
    if seg.tag == "mvrot":
        pivot, sign = _axis(imp, seg, where)
        if pivot is False:
            return False
        omega, _ = _turning(seg, where, radians, follows, carried, duration or 0.0)
        return {"type": "rotation", "omega": sign * omega, **pivot}
    if seg.tag == "mvrotace":
        pivot, sign = _axis(imp, seg, where)
        if pivot is False:
            return False
        omega, alpha = _turning(seg, where, radians, follows, carried, duration or 0.0)
        return {"type": "rotation", "omega": sign * omega, "acceleration": sign * alpha, **pivot}
    if seg.tag in ("mvrectsinu", "mvrotsinu"):
        return _sinusoid(imp, seg, where, radians, follows, carried, duration)
    if seg.tag in ("mvfile", "mvrectfile", "mvpredef", "mvrotfile"):
        return _motion_file(imp, seg, where, radians, start)
    if seg.tag in ("mvcir", "mvcirace", "mvcirsinu"):
        return _circular(imp, seg, where, radians, follows, carried, duration, start)
    imp.drop(where, "not read yet (taichisph import reads mvrect, mvrectace, mvrot, mvrotace, mvrectsinu, "
                    "mvrotsinu, mvcir, mvcirace, mvcirsinu, mvfile, mvrectfile, mvpredef, mvrotfile, wait and mvnull)")
    return False


def _turning(seg, where, radians, follows, carried, duration):
    """(omega, alpha) [rad/s, rad/s^2] of mvrot or mvcir (vel ang) or of mvrotace or mvcirace (ace
    ang; velini ang, or the speed the segment before ended at), in DualSPHysics' sense about the
    segment's axis; the speed at `duration` is handed on in `carried`."""
    if seg.tag.endswith("ace"):
        velini = seg.find("velini")
        omega = number(velini.get("ang"), f"{where}/velini.ang") * radians if velini is not None \
            else follows.get("omega", 0.0)
        alpha = number(_child(seg, "ace", where).get("ang"), f"{where}/ace.ang") * radians
    else:
        omega, alpha = number(_child(seg, "vel", where).get("ang"), f"{where}/vel.ang") * radians, 0.0
    carried["omega"] = omega + alpha * duration
    return omega, alpha


def _circular(imp, seg, where, radians, follows, carried, duration, start):
    """mvcir (vel ang), mvcirace (ace ang, velini ang or the speed before) and mvcirsinu (freq v,
    ampl v, phase v or the phase before): DualSPHysics moves the body, without turning it, by what
    the point `ref` moves as it turns through theta(tau) about axisp1 -> axisp2 (the right-hand
    sense; in 2D about +y x turns towards -z). taichisph has no such motion: a table of that
    displacement, sampled at least every degree of theta, written beside the case."""
    if _axis(imp, seg, where)[0] is False:  # the same checks of the axis as a rotation's
        return False
    p1, p2, ref = (np.asarray(number_vector(_child(seg, k, where), f"{where}/{k}")) for k in ("axisp1", "axisp2", "ref"))
    span = duration if duration is not None else imp.time["end"] - start
    if seg.tag == "mvcirsinu":
        amplitude = number(_child(seg, "ampl", where).get("v"), f"{where}/ampl.v") * radians
        frequency = number(_child(seg, "freq", where).get("v"), f"{where}/freq.v")
        given = seg.find("phase")
        phase = number(given.get("v"), f"{where}/phase.v") * radians if given is not None else follows.get("phase", 0.0)
        carried["phase"] = phase + 2 * math.pi * frequency * span
        rate = abs(amplitude) * 2 * math.pi * frequency

        def theta(tau):
            return amplitude * (np.sin(phase + 2 * math.pi * frequency * tau) - math.sin(phase))
    else:
        omega, alpha = _turning(seg, where, radians, follows, carried, span)
        rate = abs(omega) + abs(alpha) * span

        def theta(tau):
            return omega * tau + 0.5 * alpha * tau * tau
    steps = min(100000, max(2, math.ceil(span * rate / math.radians(1.0))))
    tau = np.linspace(0.0, span, steps + 1)
    k = (p2 - p1) / np.linalg.norm(p2 - p1)
    v = ref - p1
    angle = theta(tau)[:, None]
    moved = v * np.cos(angle) + np.cross(k, v) * np.sin(angle) + k * (k @ v) * (1 - np.cos(angle))  # Rodrigues
    displacement = (moved - v)[:, [0, 2] if imp.dim == 2 else [0, 1, 2]]
    names = ["time"] + [f"d{a}" for a in ("xz" if imp.dim == 2 else "xyz")]
    return _table_motion(imp, {"type": "table"}, names, np.column_stack([start + tau, displacement]))


def _motion_file(imp, seg, where, radians, start):
    """mvfile / mvrectfile / mvpredef (DualSPHysics reads the three alike: positions in the
    columns `fieldx`, `fieldy`, `fieldz` of `fields`, time in `fieldtime`) or mvrotfile (time and
    angle, about axisp1 -> axisp2) as a taichisph
    table motion: DualSPHysics moves the body by each row's difference from the first, its first
    time at the segment's `start`; the table written beside the case holds that, times shifted
    to the run's clock, angles in radians (taichisph's sense in 2D). The file is read as
    DualSPHysics reads it: `#` lines skipped, cells split at tabs, `;` or `,`."""
    element = _child(seg, "file", where)
    rows = _data_rows(imp, element.get("name"), f"{where}/file")
    if seg.tag == "mvrotfile":
        pivot, sign = _axis(imp, seg, where)
        if pivot is False:
            return False
        times, values = rows[:, 0], sign * rows[:, 1:2] * radians
        motion, names = {"type": "table", "of": "angle", **pivot}, ["time", "angle"]
    else:
        fields = {k: int(number(element.get(k, "-1"), f"{where}/file.{k}")) for k in ("fieldtime", "fieldx", "fieldy", "fieldz")}
        if not 0 <= fields["fieldtime"] < rows.shape[1] or max(fields.values()) >= rows.shape[1]:
            raise ImportError_(f"{where}/file: fields {fields} beyond the {rows.shape[1]} columns of {element.get('name')}")
        axes = ("fieldx", "fieldz") if imp.dim == 2 else ("fieldx", "fieldy", "fieldz")
        times = rows[:, fields["fieldtime"]]
        values = np.column_stack([rows[:, fields[a]] if fields[a] >= 0 else np.zeros(len(rows)) for a in axes])
        motion, names = {"type": "table"}, ["time"] + [f"d{a[-1]}" for a in axes]
    return _table_motion(imp, motion, names, np.column_stack([times - times[0] + start, values - values[0]]))


def _table_motion(imp, motion, names, table):
    """`motion` (a table's) with its `file`: the CSV of `table` under the header `names`, written
    beside the case."""
    motion["file"] = imp.beside(f"{imp.case['name']}_motion_{len(imp.written)}.csv",
                                lambda path: write_table(path, names, table))
    return motion


def _data_rows(imp, file, where):
    """The numbers of a DualSPHysics data file (relative to the XML's folder), a row per line."""
    path = os.path.join(os.path.dirname(os.path.abspath(imp.path)), file or "")
    try:
        with open(path) as f:
            lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    except OSError as err:
        raise ImportError_(f"{where}: cannot read {path} ({err})") from None
    separator = max(("\t", ";", ","), key=lambda sep: sum(line.count(sep) for line in lines))
    try:
        rows = np.array([[float(c) for c in line.strip().split(separator)] for line in lines], dtype=np.float64)
    except ValueError:
        raise ImportError_(f"{where}: {path} holds a line that is not numbers split by {separator!r}") from None
    if rows.ndim != 2 or len(rows) < 2:
        raise ImportError_(f"{where}: {path} needs at least two rows of the same number of columns")
    return rows


def _sinusoid(imp, seg, where, radians, follows, carried, duration):
    """mvrectsinu (per axis freq [1/s], ampl [m], phase) or mvrotsinu (freq, ampl and phase about
    an axis): A sin(2 pi f tau + phase) - A sin(phase), tau from the segment's start, as taichisph's
    sinusoidal. The phase, in anglesunits, goes on from the segment before when it is left out."""
    if seg.tag == "mvrectsinu":
        freq, ampl = (imp.vector(_child(seg, k, where)) for k in ("freq", "ampl"))
        moving = [f for f, a in zip(freq, ampl) if a]
        if not moving or max(moving) != min(moving):
            imp.drop(where, "a sinusoid whose moving axes do not share one frequency")
            return False
        phases = imp.vector(seg.find("phase")) if seg.find("phase") is not None else None
        phase = [p * radians for p, a in zip(phases, ampl) if a] if phases else None
        if phase and max(phase) != min(phase):
            imp.drop(where, "a sinusoid whose axes have different phases")
            return False
        frequency, motion = moving[0], {"type": "sinusoidal", "amplitude": ampl}
    else:
        pivot, sign = _axis(imp, seg, where)
        if pivot is False:
            return False
        frequency = number(_child(seg, "freq", where).get("v"), f"{where}/freq.v")
        motion = {"type": "sinusoidal", "angle": sign * number(_child(seg, "ampl", where).get("v"), f"{where}/ampl.v") * radians,
                  **pivot}
        given = seg.find("phase")
        phase = [number(given.get("v"), f"{where}/phase.v") * radians] if given is not None else None
    start = phase[0] if phase else follows.get("phase", 0.0)
    motion.update(period=1.0 / frequency, phase=round(start, 12))
    if duration is not None:
        carried["phase"] = start + 2 * math.pi * frequency * duration
    return motion
