"""The geometry from GenCase's mainlist (see the package's docstring): drawbox on GenCase's lattice
as taichisph boxes and tanks, drawfilestl / drawfileply as meshes, drawcylinder / drawsphere as
closed surfaces written beside the case, and the domain."""
import math
import os

from ...geometry.mesh import MeshFileError, read_triangles, transform, write_stl
from ...geometry.primitives import cylinder_surface, icosphere
from .fill import fill_box
from .lattice import LatticeBox
from .values import ImportError_, domain_value, number

FACES_3D = {"left": "xmin", "right": "xmax", "front": "ymin", "back": "ymax", "bottom": "zmin", "top": "zmax"}
FACES_2D = {"left": "xmin", "right": "xmax", "bottom": "ymin", "top": "ymax"}


def read_geometry(imp):
    """The mainlist's shapes as geometry entries (boxes on GenCase's lattice, then meshes), and the domain."""
    mainlist = imp.root.find("casedef/geometry/commands/mainlist")
    if mainlist is None:
        raise ImportError_(f"{imp.path}: no casedef/geometry/commands/mainlist")
    mk = ("fluid", 0)
    shapes = []
    for k, command in enumerate(mainlist):
        tag, where = command.tag, f"mainlist/{command.tag}[{k}]"
        if tag.startswith("_"):
            continue
        if tag == "setmkfluid":
            mk = ("fluid", int(number(command.get("mk"), f"{where}.mk")))
        elif tag == "setmkbound":
            mk = ("bound", int(number(command.get("mk"), f"{where}.mk")))
        elif tag == "setmkvoid":
            mk = ("void", None)
        elif tag == "setdrawmode":
            if command.get("mode", "full") != "full":
                imp.drop(where, f"mode {command.get('mode')}: taichisph draws every shape full")
        elif tag == "runlist":
            imp.drop(where, f"list {command.get('name')}: not read (a list that draws the geometry for GenCase's "
                             "normals is not needed: taichisph finds the walls' normals from its shapes)")
        elif tag in ("setshapemode", "shapeout"):
            imp.drop(where, "shape output for viewing (taichisph check --preview writes the particles instead)")
        elif tag == "drawbox":
            shapes.append(_box(imp, command, mk, where))
        elif tag == "fillbox":
            water = fill_box(imp, command, mk, where, shapes)
            if water is not None:
                shapes.append(water)
        elif tag in ("drawfilestl", "drawfileply"):
            _mesh(imp, command, mk, where)
        elif tag in ("drawcylinder", "drawsphere"):
            _round_solid(imp, command, mk, where)
        else:
            imp.drop(where, "not read yet (taichisph import reads drawbox, fillbox, drawcylinder, drawsphere, "
                            "drawfilestl and drawfileply)")
    voids = [s for s in shapes if s.kind == "void"]
    for s in voids:
        imp.drop(s.where, "a void box (it takes out what was drawn inside it): left out; taichisph takes the "
                           "fluid out of every body's box itself")
    shapes = [s for s in shapes if s.kind != "void"]
    if not any(s.kind == "fluid" for s in shapes):
        left = "".join(f"; {line}" for line in imp.dropped if line.startswith("mainlist/fillbox"))
        raise ImportError_(f"{imp.path}: no fluid drawn (a drawbox or fillbox after setmkfluid){left}")
    for s in shapes:
        s.classify(shapes)
    geometry, made = [], []
    for s in shapes:
        earlier = next((m for m in made if m.faces and s.faces and m.drawn == s.drawn), None)
        if s.kind == "bound" and earlier:
            imp.drop(s.where, f"faces {', '.join(sorted(s.faces))} redrawn as mkbound {s.mk}: taichisph's bodies "
                               f"do not share particles; they stay with {earlier.name}")
            continue
        s.name, notes = f"mk{s.kind}{s.mk}", []
        if any(m.name == s.name for m in made):
            notes.append(f"another shape of {s.name}: a body of its own here")
            s.name = f"{s.name}_{len(geometry)}"
        notes += s.trim(shapes)
        entry, more = _entry(imp, s)
        if notes + more:
            imp.notes[len(geometry)] = "; ".join(notes + more)
        made.append(s)
        geometry.append(entry)
    imp.case["domain"] = _domain(imp, shapes)
    for where, entry, note in imp.meshes:
        if any(e["name"] == entry["name"] for e in geometry):
            note += f"; another shape of {entry['name']}: a body of its own here"
            entry["name"] = f"{entry['name']}_{len(geometry)}"
        imp.notes[len(geometry)] = note
        geometry.append(entry)
    imp.case["geometry"] = geometry


def _mesh(imp, command, mk, where):
    """A surface from a file: a mesh entry (its file relative to the case written, `out_dir`),
    placed by one `drawmove` or one uniform `drawscale` (the order GenCase composes several in
    is not read)."""
    if mk[0] != "bound" or imp.dim != 3:
        imp.drop(where, "a mesh as fluid or in 2D: taichisph import reads 3D boundary meshes")
        return
    file = os.path.join(os.path.dirname(os.path.abspath(imp.path)), command.get("file", ""))
    mesh = {"file": os.path.relpath(file, imp.out_dir)}
    moves = [c for c in command if not c.tag.startswith("_")]
    if len(moves) > 1:
        imp.drop(where, f"placed by {', '.join(c.tag for c in moves)}: taichisph import reads one drawmove or one "
                         "drawscale")
        return
    for c in moves:
        if c.tag == "drawmove":
            mesh["transform"] = {"translate": [number(c.get(a, "0"), f"{where}/drawmove.{a}") for a in "xyz"]}
        elif c.tag == "drawscale" and len({c.get(a) for a in "xyz"}) == 1:
            mesh["transform"] = {"scale": number(c.get("x"), f"{where}/drawscale.x")}
        else:
            imp.drop(f"{where}/{c.tag}", "not read (one drawmove, or one drawscale the same on every axis, is)")
            return
    try:
        vertices, _ = read_triangles(file)
    except (OSError, MeshFileError, ValueError) as err:
        raise ImportError_(f"{where}: cannot read {file} ({err})") from None
    t = mesh.get("transform", {})
    vertices = transform(vertices, t.get("scale", 1.0), translate=t.get("translate", (0.0, 0.0, 0.0)))
    imp.mesh_extent.append((vertices.min(axis=0), vertices.max(axis=0)))
    solid = command.get("autofill", "false").lower() == "true"
    thin = imp.case["physics"].get("boundary", "dbc") == "dbc"
    shell = {"solid": True} if solid else {"layers": 1} if thin else {}
    name = f"mkbound{mk[1]}"
    imp.meshes.append((where, {"boundary": {"mesh": mesh, **shell}, "name": name},
                        "GenCase's particles on a mesh are its own; taichisph samples the surface on its lattice"))


def _round_solid(imp, command, mk, where):
    """A drawcylinder (radius, its axis from one <point> to the next) or a drawsphere (radius, its
    centre a <point>) of a boundary mk in 3D, as a closed surface written beside the case
    (`imp.beside`) and a solid mesh entry: GenCase's full draw fills it with particles, and
    taichisph fills the surface on its own lattice. Its facets lie within dp/20 of the true
    surface (a cylinder's side a prism of at least 32 faces, a sphere's an icosphere)."""
    if mk[0] != "bound" or imp.dim != 3:
        imp.drop(where, "a cylinder or sphere as fluid or in 2D: taichisph import reads 3D boundary ones")
        return
    radius = number(command.get("radius"), f"{where}.radius")
    points = [imp.vector(p) for p in command.findall("point")]
    for sub in command:
        if sub.tag not in ("point", "layers") and not sub.tag.startswith("_"):
            imp.drop(f"{where}/{sub.tag}", f"not read (a {command.tag}'s radius and points are)")
    if command.find("layers") is not None:
        imp.drop(f"{where}/layers", "the shape is filled: its layers are all of it")
    if command.get("mask") is not None:
        imp.drop(f"{where}.mask", f"mask {command.get('mask')}: not read, the cylinder is closed at both ends")
    tolerance = imp.dp / 20
    if command.tag == "drawcylinder":
        if len(points) != 2 or radius <= 0:
            raise ImportError_(f"{where}: a cylinder needs radius > 0 and two points (its axis's ends)")
        segments = max(32, math.ceil(math.pi / math.acos(max(1 - tolerance / radius, -1.0))))
        vertices, triangles = cylinder_surface(points[0], points[1], radius, segments)
    else:
        if len(points) != 1 or radius <= 0:
            raise ImportError_(f"{where}: a sphere needs radius > 0 and one point (its centre)")
        level = 1
        while radius * (1 - math.cos(1.11 / 2 ** level)) > tolerance:  # the icosahedron's edge, 1.05 radii
            level += 1
        vertices, triangles = icosphere(level, radius, points[0])
    name = f"mkbound{mk[1]}"
    header = f"taichisph import: {where} of {os.path.basename(imp.path)}"
    file = imp.beside(f"{imp.case['name']}_{name}_{len(imp.written)}.stl",
                      lambda path: write_stl(path, vertices, triangles, header))
    imp.mesh_extent.append((vertices.min(axis=0), vertices.max(axis=0)))
    imp.meshes.append((where, {"boundary": {"mesh": {"file": file}, "solid": True}, "name": name},
                       f"GenCase's {command.tag[4:]}, as a closed surface of {len(triangles)} triangles in {file}"))


def _box(imp, command, mk, where):
    """A drawbox as a LatticeBox: its planes on GenCase's lattice, solid or its drawn faces, and
    the layers of a <layers vdp="0,1,..."/>."""
    point, size = command.find("point"), command.find("size")
    if point is None or size is None:
        raise ImportError_(f"{imp.path}: {where} needs point and size")
    lo, extent = imp.vector(point), imp.vector(size)
    fill = (command.findtext("boxfill") or "solid").replace(" ", "").lower().split("|")
    names = imp.face_names()
    layers = None
    for sub in command:
        if sub.tag == "layers":
            offsets = [int(number(v, f"{where}/layers.vdp")) for v in sub.get("vdp", "0").split(",")]
            if offsets == list(range(len(offsets))):
                layers = len(offsets)
            else:
                imp.drop(f"{where}/layers", f"vdp {sub.get('vdp')}: taichisph's walls are layers 0, 1, ... outwards")
        elif sub.tag not in ("point", "size", "boxfill") and not sub.tag.startswith("_"):
            imp.drop(f"{where}/{sub.tag}", "not read (a drawbox's point, size, boxfill and layers are)")
    faces = None
    if "solid" not in fill and "all" not in fill:
        faces = {names[f] for f in fill if f in names}
        for f in fill:
            if f not in names and not (imp.dim == 2 and f in ("front", "back")):
                imp.drop(f"{where}/boxfill", f"face {f!r} not known")
    i0 = [imp.index(v, a) for a, v in enumerate(lo)]
    i1 = [imp.index(v + e, a) for a, (v, e) in enumerate(zip(lo, extent))]
    return LatticeBox(mk[0], mk[1], i0, i1, faces, where, layers)


def _entry(imp, s):
    """(geometry entry, notes) of a lattice box: a fluid box, a filled boundary box, a tank around
    the fluid, or a hollow obstacle; each taichisph box spans the cells of its particles."""
    cells = {"min": [imp.at(i - 0.5, a) for a, i in enumerate(s.i0)],
             "max": [imp.at(i + 0.5, a) for a, i in enumerate(s.i1)]}
    if s.kind == "fluid":
        return {"fluid": {"box": cells}, "name": s.name}, (["a fluid box drawn by its faces: filled here"]
                                                            if s.faces is not None else [])
    if s.faces is None:
        return {"boundary": {"box": cells}, "name": s.name}, []
    thin = imp.case["physics"].get("boundary", "dbc") == "dbc"  # mDBC needs walls that cover 2h
    layers = {"layers": s.layers} if s.layers else {"layers": 1} if thin else {}
    notes = [] if layers else ["DualSPHysics draws these walls one particle thick; under mDBC taichisph's "
                               "default layers cover 2h"]
    if s.container:
        # the interior: inside the wall planes, and up to the open faces' planes (the side walls reach them)
        inner = {"min": [imp.at(i + (0.5 if f"{'xyz'[a]}min" in s.faces else -0.5), a) for a, i in enumerate(s.i0)],
                 "max": [imp.at(i - (0.5 if f"{'xyz'[a]}max" in s.faces else -0.5), a) for a, i in enumerate(s.i1)]}
        vertical = "xyz"[imp.dim - 1]
        readable = {f"{vertical}max": "top", f"{vertical}min": "bottom"}
        open_faces = [readable.get(f"{a}{side}", f"{a}{side}") for a in "xyz"[:imp.dim] for side in ("min", "max")
                      if f"{a}{side}" not in s.faces]
        tank = {"tank": inner}
        if open_faces:
            tank["open"] = open_faces[0] if len(open_faces) == 1 else open_faces
        return {"boundary": {**tank, **layers}, "name": s.name}, notes
    missing = len(imp.face_names()) - len(s.faces)
    if missing:
        notes.append(f"an obstacle drawn without {missing} of its faces: taichisph's {'hollow' if thin else 'filled'} "
                     "box has all of them")
    return {"boundary": {"box": cells, **layers}, "name": s.name}, notes


def _domain(imp, shapes):
    """DualSPHysics' simulation domain (the particles' extent, or what simulationdomain makes of
    it), widened by dp/2: the cells of the outermost particles."""
    lo = [float(min([imp.at(min(s.i0[a] for s in shapes), a)] + [m[0][a] for m in imp.mesh_extent]))
          for a in range(imp.dim)]
    hi = [float(max([imp.at(max(s.i1[a] for s in shapes), a)] + [m[1][a] for m in imp.mesh_extent]))
          for a in range(imp.dim)]
    size = [b - a for a, b in zip(lo, hi)]
    element = imp.root.find("execution/parameters/simulationdomain")
    for corner, values in (("posmin", lo), ("posmax", hi)):
        e = element.find(corner) if element is not None else None
        for a, axis in enumerate("xz" if imp.dim == 2 else "xyz"):
            if e is not None:
                values[a] = domain_value(e.get(axis, "default"), values[a], size[a],
                                          f"simulationdomain/{corner}.{axis}")
    return {"min": [round(v - imp.dp / 2, 12) for v in lo], "max": [round(v + imp.dp / 2, 12) for v in hi]}
