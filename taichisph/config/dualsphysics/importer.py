"""The Importer: one XML file read section by section (settings.py, geometry.py, bodies.py,
special.py) into a taichisph case, and that case as YAML text."""
import math
import os
import re
import xml.etree.ElementTree as ET

from . import bodies, geometry, settings, special
from .geometry import FACES_2D, FACES_3D
from .values import ImportError_, flow, number


class Importer:
    """One XML file read into a taichisph case: `case` (the keys, in the YAML's order), `notes`
    ({dotted key or entry index: comment}) and `dropped` (a line per element not carried over)."""

    def __init__(self, path, out_dir=None):
        """`out_dir`: where the case will be written (a mesh's file is named relative to it; default
        the XML's folder)."""
        self.path = path
        self.out_dir = os.path.abspath(out_dir or os.path.dirname(os.path.abspath(path)))
        self.meshes = []  # (element path, geometry entry, note) of the meshes, after the boxes
        self.mesh_extent = []  # (lo, hi) of each mesh's vertices, for the domain
        self.written = []  # (path, write(path)) of the files the case names, to write beside it
        try:
            self.root = ET.parse(path).getroot()
        except ET.ParseError as err:
            raise ImportError_(f"{path}: not XML ({err})") from err
        if self.root.tag != "case" or self.root.find("casedef") is None:
            raise ImportError_(f"{path}: expected a DualSPHysics case definition (<case><casedef>...)")
        self.notes, self.dropped = {}, []
        self.case = {"name": re.sub(r"_Def$", "", os.path.splitext(os.path.basename(path))[0])}
        settings.read_definition(self)
        settings.read_constants(self)
        settings.read_parameters(self)
        geometry.read_geometry(self)
        bodies.read_floatings(self)
        bodies.read_paddles(self)
        special.read_damping(self)
        special.read_gauges(self)
        special.unread_sections(self)
        self.case["output"] = {"dir": f"out/{self.case['name']}"}

    def write_files(self):
        """The files the case names beside it (a drawcylinder's or drawsphere's surface, a motion's
        table), in `out_dir`, each whole or not at all."""
        for path, write in self.written:
            write(path)

    def beside(self, name, write):
        """`name` in `out_dir` (the case's own folder), to be written by write(path) (write_files)."""
        self.written.append((os.path.join(self.out_dir, name), write))
        return name

    def drop(self, element_path, why):
        self.dropped.append(f"{element_path}: {why}")

    def vector(self, element, where=None):
        """An element's x, y, z attributes (0 where left out) as a taichisph vector (x, z in 2D); a
        missing element stops the import, named by `where`."""
        if element is None:
            raise ImportError_(f"{where}: missing")
        values = [number(element.get(a, 0.0), f"{element.tag}.{a}") for a in "xyz"]
        return [values[0], values[2]] if self.dim == 2 else values

    def face_names(self):
        return FACES_2D if self.dim == 2 else FACES_3D

    def index(self, value, axis):
        """The GenCase lattice plane nearest `value`: pointmin + i dp, i rounded half up."""
        return math.floor((value - self.pointmin[axis]) / self.dp + 0.5 + 1e-9)

    def at(self, index, axis):
        """Where lattice plane `index` (a half-integer: a cell face) lies."""
        return round(self.pointmin[axis] + index * self.dp, 12)

    def body(self, mkbound, where):
        """The geometry entry of mkbound (None, with a line, if there is none)."""
        entry = next((e for e in self.case["geometry"] if e["name"] == f"mkbound{mkbound}"), None)
        if entry is None:
            self.drop(where, f"mkbound {mkbound} is not among the bodies carried over")
        return entry

    def yaml(self):
        """The case as YAML text: one line per section and per geometry entry and gauge, with the
        notes as comments and the dropped elements listed in the header."""
        lines = [f"# Imported by taichisph import from {os.path.basename(self.path)} (DualSPHysics GenCase XML).",
                 "# Each box spans the cells of the points GenCase draws for it (dp/2 beyond them), so the",
                 "# particles are GenCase's, at its places; a body is named by its mk."]
        if self.dropped:
            lines.append("# Not carried over:")
            lines += [f"#   {d}" for d in self.dropped]
        order = ["name", "dim", "dp", "domain", "physics", "solver", "time"]
        for key in order:
            if key in self.case and self.case[key] != {}:
                note = " ".join(v for k, v in self.notes.items() if isinstance(k, str) and k.split(".")[0] == key)
                lines.append(f"{key}: {flow(self.case[key])}" + (f"  # {note}" if note else ""))
        lines.append("geometry:")
        for k, entry in enumerate(self.case["geometry"]):
            lines.append(f"  - {flow(entry)}" + (f"  # {self.notes[k]}" if k in self.notes else ""))
        if "damping" in self.case:
            lines.append("damping:" + (f"  # {self.notes['damping']}" if "damping" in self.notes else ""))
            lines += [f"  - {flow(z)}" for z in self.case["damping"]]
        if "gauges" in self.case:
            lines.append("gauges:")
            lines += [f"  - {flow(g)}" for g in self.case["gauges"]]
        lines.append(f"output: {flow(self.case['output'])}")
        return "\n".join(lines) + "\n"
