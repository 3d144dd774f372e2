"""Particle files for ParaView: one .vtu (VTK unstructured grid of vertices) per output time, via
meshio, and a .pvd index that ParaView opens as a time series.

Over R ranks each rank writes its own particles as a piece, `vtk/<name>_NNNNNN_pRRRR.vtu`, and rank
0 writes `vtk/<name>_NNNNNN.pvtu`, the parallel file that names the pieces (VTK's PUnstructuredGrid),
once every piece is complete; the .pvd lists the .pvtu files. No rank holds more than its own
particles, and ParaView opens the series as one dataset.
"""
from __future__ import annotations

import os
import re
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from ..files import atomic_path, remove_partials

VTK_TYPES = {np.dtype(np.float32): "Float32", np.dtype(np.int32): "Int32"}


def as_3d(points):
    """VTK points are 3D: a 2D case gets z = 0."""
    if points.shape[1] == 3:
        return points
    return np.column_stack([points, np.zeros(len(points), dtype=points.dtype)])


def write_points(path, points, point_data):
    """One .vtu of points with their data (written whole or not at all)."""
    n = len(points)
    mesh = meshio.Mesh(as_3d(np.asarray(points, np.float32)), [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
                       point_data=point_data)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu", binary=True)


def point_data(snap):
    """What each particle carries into ParaView, in VTK's types (float32, int32)."""
    data = {
        "velocity": as_3d(snap["vel"].astype(np.float32)),
        "speed": np.linalg.norm(snap["vel"], axis=1).astype(np.float32),
        "density": snap["rho"].astype(np.float32),
        "pressure": snap["press"].astype(np.float32),
        "mass": snap["mass"].astype(np.float32),
        "kind": snap["kind"].astype(np.int32),
        "id": snap["id"].astype(np.int32),
        "body": snap["body"].astype(np.int32),
    }
    if "zone" in snap:  # open boundaries: 0 water, k + 1 a buffer particle of zone k
        data["zone"] = snap["zone"].astype(np.int32)
    return data


def write_parallel_index(path, data, pieces):
    """A .pvtu naming the `pieces` (file names relative to it) whose point data is shaped as `data`."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="PUnstructuredGrid" version="0.1" byte_order="LittleEndian">',
             '  <PUnstructuredGrid GhostLevel="0">', "    <PPointData>"]
    for name, values in data.items():
        components = values.shape[1] if values.ndim > 1 else 1
        lines.append(f'      <PDataArray type="{VTK_TYPES[values.dtype]}" Name="{name}" '
                     f'NumberOfComponents="{components}"/>')
    lines += ["    </PPointData>", "    <PPoints>",
              '      <PDataArray type="Float32" NumberOfComponents="3"/>', "    </PPoints>"]
    lines += [f"    <Piece Source={quoteattr(piece)}/>" for piece in pieces]
    lines += ["  </PUnstructuredGrid>", "</VTKFile>", ""]
    with atomic_path(path) as tmp:
        with open(tmp, "w") as f:
            f.write("\n".join(lines))


class VTKWriter:
    def __init__(self, out_dir, name, ranks):
        """`ranks`: this process's rank, the rank count and an allgather (the run's domain)."""
        self.dir = os.path.join(out_dir, "vtk")
        self.pvd = os.path.join(out_dir, f"{name}.pvd")
        self.name = name
        self.ranks = ranks
        self.entries = []

    def start(self):
        self.resume(0, [])

    def resume(self, n_outputs, times):
        """Keep the first n_outputs outputs (at `times`), drop later ones, rewrite the index."""
        if self.ranks.rank == 0:
            os.makedirs(self.dir, exist_ok=True)
            remove_partials(self.dir)
            numbered = re.compile(re.escape(self.name) + r"_(\d{6})(_p\d{4})?\.p?vtu$")
            for f in os.listdir(self.dir):
                match = numbered.match(f)
                if match and int(match.group(1)) >= n_outputs:
                    os.remove(os.path.join(self.dir, f))
            self.entries = [(t, self._relative(self._written(i))) for i, t in enumerate(times[:n_outputs])]
            self._write_index()
        self.ranks.allgather(None)  # no rank writes before the folder is ready

    def _written(self, index):
        """The file output `index` was written to: a .pvtu by several ranks, else the .vtu (a run
        resumed on another rank count keeps the earlier outputs as they were written)."""
        parallel = os.path.join(self.dir, f"{self.name}_{index:06d}.pvtu")
        return parallel if os.path.exists(parallel) else os.path.join(self.dir, f"{self.name}_{index:06d}.vtu")

    def _file(self, index):
        """The file the .pvd names for output `index`: the .vtu, or over several ranks the .pvtu."""
        suffix = "vtu" if self.ranks.size == 1 else "pvtu"
        return os.path.join(self.dir, f"{self.name}_{index:06d}.{suffix}")

    def _piece(self, index, rank):
        return f"{self.name}_{index:06d}_p{rank:04d}.vtu"

    def _relative(self, file):
        return os.path.relpath(file, os.path.dirname(self.pvd))

    def write(self, snap, time, index):
        """Write this rank's particles of output `index` (every rank calls it)."""
        data = point_data(snap)
        file = self._file(index)
        if self.ranks.size == 1:
            write_points(file, snap["pos"], data)
        else:
            write_points(os.path.join(self.dir, self._piece(index, self.ranks.rank)), snap["pos"], data)
            self.ranks.allgather(None)  # every piece is complete before the .pvtu names it
            if self.ranks.rank == 0:
                write_parallel_index(file, data, [self._piece(index, r) for r in range(self.ranks.size)])
        if self.ranks.rank == 0:
            self.entries.append((time, self._relative(file)))
            self._write_index()

    def _write_index(self):
        lines = ['<?xml version="1.0"?>',
                 '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">', "  <Collection>"]
        lines += [f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>'
                  for t, f in self.entries]
        lines += ["  </Collection>", "</VTKFile>", ""]
        with atomic_path(self.pvd) as tmp:
            with open(tmp, "w") as f:
                f.write("\n".join(lines))
