"""Particle files for ParaView: one .vtu (VTK unstructured grid of vertices) per output time, via
meshio, and a .pvd index that ParaView opens as a time series."""
from __future__ import annotations

import os
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from . import atomic_path, remove_partials


def as_3d(points):
    """VTK points are 3D: a 2D case gets z = 0."""
    if points.shape[1] == 3:
        return points
    return np.column_stack([points, np.zeros(len(points))])


def write_points(path, points, point_data):
    """One .vtu of points with their data (written whole or not at all)."""
    n = len(points)
    mesh = meshio.Mesh(as_3d(np.asarray(points, np.float32)), [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
                       point_data=point_data)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu", binary=True)


class VTKWriter:
    def __init__(self, out_dir, name):
        self.dir = os.path.join(out_dir, "vtk")
        self.pvd = os.path.join(out_dir, f"{name}.pvd")
        self.name = name
        self.entries = []

    def start(self):
        self.resume(0, [])

    def resume(self, n_outputs, times):
        """Keep the first n_outputs files (at `times`), drop later ones, rewrite the index."""
        os.makedirs(self.dir, exist_ok=True)
        remove_partials(self.dir)
        keep = {self._file(i) for i in range(n_outputs)}
        for f in os.listdir(self.dir):
            if f.endswith(".vtu") and os.path.join(self.dir, f) not in keep:
                os.remove(os.path.join(self.dir, f))
        self.entries = [(t, self._relative(self._file(i))) for i, t in enumerate(times[:n_outputs])]
        self._write_index()

    def _file(self, index):
        return os.path.join(self.dir, f"{self.name}_{index:06d}.vtu")

    def _relative(self, file):
        return os.path.relpath(file, os.path.dirname(self.pvd))

    def write(self, snap, time, index):
        file = self._file(index)
        write_points(file, snap["pos"], {
            "velocity": as_3d(snap["vel"].astype(np.float32)),
            "speed": np.linalg.norm(snap["vel"], axis=1).astype(np.float32),
            "density": snap["rho"].astype(np.float32),
            "pressure": snap["press"].astype(np.float32),
            "mass": snap["mass"].astype(np.float32),
            "kind": snap["kind"].astype(np.int32),
            "id": snap["id"].astype(np.int32),
            "body": snap["body"].astype(np.int32),
        })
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
