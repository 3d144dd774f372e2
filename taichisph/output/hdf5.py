"""One HDF5 file with every output time: /frames/NNNNNN/{pos, vel, rho, press, mass, kind, id, body}
with the time as an attribute, and the case (YAML text) and taichisph version as file attributes.

Read back with h5py: f["frames"]["000003"]["pos"][...], f["frames"]["000003"].attrs["time"].
"""
from __future__ import annotations

import os

import h5py
import yaml

FIELDS = ("pos", "vel", "rho", "press", "mass", "kind", "id", "body")


class HDF5Writer:
    def __init__(self, out_dir, name, case_raw, version):
        self.path = os.path.join(out_dir, f"{name}.h5")
        self.case_text = yaml.safe_dump(case_raw, sort_keys=False)
        self.version = version

    def start(self):
        with h5py.File(self.path, "w") as f:
            f.attrs["case"] = self.case_text
            f.attrs["taichisph_version"] = self.version
            f.create_group("frames")

    def write(self, snap, time, index):
        with h5py.File(self.path, "a") as f:
            group = f["frames"].create_group(f"{index:06d}")
            group.attrs["time"] = time
            for key in FIELDS:
                group.create_dataset(key, data=snap[key], compression="gzip", compression_opts=1)
