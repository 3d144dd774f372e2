"""Particle files for ParaView: one .vtu (VTK unstructured grid of vertices) per output time, via
meshio, and a .pvd index that ParaView opens as a time series."""
from __future__ import annotations

import os
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from . import atomic_path


def as_3d(points):
    """VTK points are 3D: a 2D case gets z = 0."""
    if points.shape[1] == 3:
        return points
    return np.column_stack([points, np.zeros(len(points))])


class VTKWriter:
    def __init__(self, out_dir, name):
        self.dir = os.path.join(out_dir, "vtk")
        self.pvd = os.path.join(out_dir, f"{name}.pvd")
        self.name = name
        self.entries = []

    def start(self):
        os.makedirs(self.dir, exist_ok=True)
        for f in os.listdir(self.dir):
            if f.endswith(".vtu"):
                os.remove(os.path.join(self.dir, f))
        self.entries = []

    def write(self, snap, time, index):
        file = os.path.join(self.dir, f"{self.name}_{index:06d}.vtu")
        n = len(snap["id"])
        mesh = meshio.Mesh(
            as_3d(snap["pos"].astype(np.float32)),
            [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
            point_data={
                "velocity": as_3d(snap["vel"].astype(np.float32)),
                "speed": np.linalg.norm(snap["vel"], axis=1).astype(np.float32),
                "density": snap["rho"].astype(np.float32),
                "pressure": snap["press"].astype(np.float32),
                "mass": snap["mass"].astype(np.float32),
                "kind": snap["kind"].astype(np.int32),
                "id": snap["id"].astype(np.int32),
                "body": snap["body"].astype(np.int32),
            },
        )
        with atomic_path(file) as tmp:
            meshio.write(tmp, mesh, file_format="vtu", binary=True)
        self.entries.append((time, os.path.relpath(file, os.path.dirname(self.pvd))))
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
