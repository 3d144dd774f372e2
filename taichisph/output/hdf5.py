"""HDF5 output: one file to open, `<name>.h5`, with every output time under /frames/NNNNNN
({pos, vel, rho, press, mass, kind, id, body}, the time as the group's attribute) and the case
(YAML text) and taichisph version as file attributes.

Each output time is its own file, `<name>_h5/frame_NNNNNN.h5`, reached from the main file through
an HDF5 external link (h5py follows it: f["frames"]["000003"]["pos"][...]). Both are written to a
temporary name and renamed, so a run killed at any moment leaves complete files only, and an
output costs the same at hour 70 as at minute 1. Keep the folder beside the main file.
"""
import os

import h5py
import yaml

from . import atomic_path, remove_partials

FIELDS = ("pos", "vel", "rho", "press", "mass", "kind", "id", "body")


class HDF5Writer:
    def __init__(self, out_dir, name, case_raw, version):
        self.path = os.path.join(out_dir, f"{name}.h5")
        self.parts = os.path.join(out_dir, f"{name}_h5")
        self.case_text = yaml.safe_dump(case_raw, sort_keys=False)
        self.version = version
        self.frames = []  # names of the frames written so far

    def start(self):
        self.resume(0, [])

    def resume(self, n_outputs, times):
        """Keep the first n_outputs frames (a resumed run), drop the rest, rewrite the index."""
        os.makedirs(self.parts, exist_ok=True)
        remove_partials(self.parts)
        self.frames = [f"{i:06d}" for i in range(n_outputs)
                       if os.path.exists(self._part(f"{i:06d}"))]
        for file in os.listdir(self.parts):
            if file.endswith(".h5") and file[6:12] not in self.frames:
                os.remove(os.path.join(self.parts, file))
        self._write_index()

    def _part(self, frame):
        return os.path.join(self.parts, f"frame_{frame}.h5")

    def write(self, snap, time, index):
        frame = f"{index:06d}"
        with atomic_path(self._part(frame)) as tmp:
            with h5py.File(tmp, "w") as f:
                f.attrs["time"] = time
                for key in FIELDS:
                    f.create_dataset(key, data=snap[key], compression="gzip", compression_opts=1)
        self.frames.append(frame)
        self._write_index()

    def _write_index(self):
        with atomic_path(self.path) as tmp:
            with h5py.File(tmp, "w") as f:
                f.attrs["case"] = self.case_text
                f.attrs["taichisph_version"] = self.version
                group = f.create_group("frames")
                for frame in self.frames:
                    rel = os.path.join(os.path.basename(self.parts), f"frame_{frame}.h5")
                    group[frame] = h5py.ExternalLink(rel, "/")
