"""HDF5 output: one file to open, `<name>.h5`, with every output time under /frames/NNNNNN
({pos, vel, rho, press, mass, kind, id, body}, the time as the group's attribute) and the case
(YAML text) and taichisph version as file attributes.

Each output time is its own file, `<name>_h5/frame_NNNNNN.h5`, reached from the main file through
an HDF5 external link (h5py follows it: f["frames"]["000003"]["pos"][...]). Both are written to a
temporary name and renamed, so a run killed at any moment leaves complete files only, and an
output costs the same at hour 70 as at minute 1. Keep the folder beside the main file.

Over R ranks each rank writes its own particles, ordered by id, to `frame_NNNNNN.rRRRR.h5`, and
rank 0 writes `frame_NNNNNN.h5` once every part is complete: its datasets are HDF5 virtual
datasets that join the parts in rank order, so a reader sees one array per field as before; the
particles are then ordered by rank, and by id within a rank (`np.argsort(frame["id"])` gives the
order of one rank's run). No rank holds more than its own particles.
"""
import os

import h5py
import yaml

from ..files import atomic_path, remove_partials

FIELDS = ("pos", "vel", "rho", "press", "mass", "kind", "id", "body")
OPTIONAL = ("zone",)  # written when the run has them: the open boundaries' zone of each particle


def fields_of(snap):
    """The datasets a frame of `snap` holds: FIELDS, and the OPTIONAL ones it carries."""
    return FIELDS + tuple(key for key in OPTIONAL if key in snap)


def write_joined(path, time, parts, counts, like):
    """A frame file whose datasets join `parts` (file names relative to it, `counts` particles
    each) end to end; `like`: arrays of the fields' dtypes and trailing shapes."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["time"] = time
            for key in fields_of(like):
                trailing = like[key].shape[1:]
                if not sum(counts):
                    f.create_dataset(key, shape=(0,) + trailing, dtype=like[key].dtype)
                    continue
                layout = h5py.VirtualLayout(shape=(sum(counts),) + trailing, dtype=like[key].dtype)
                start = 0
                for part, count in zip(parts, counts):
                    if count:
                        layout[start:start + count] = h5py.VirtualSource(part, key, shape=(count,) + trailing)
                    start += count
                f.create_virtual_dataset(key, layout)


class HDF5Writer:
    def __init__(self, out_dir, name, case_raw, version, ranks):
        """`ranks`: this process's rank, the rank count and an allgather (the run's domain)."""
        self.path = os.path.join(out_dir, f"{name}.h5")
        self.parts = os.path.join(out_dir, f"{name}_h5")
        self.case_text = yaml.safe_dump(case_raw, sort_keys=False)
        self.version = version
        self.ranks = ranks
        self.frames = []  # names of the frames written so far

    def start(self):
        self.resume(0, [])

    def resume(self, n_outputs, times):
        """Keep the first n_outputs frames (a resumed run), drop the rest, rewrite the index."""
        if self.ranks.rank == 0:
            os.makedirs(self.parts, exist_ok=True)
            remove_partials(self.parts)
            self.frames = [f"{i:06d}" for i in range(n_outputs)
                           if os.path.exists(self._part(f"{i:06d}"))]
            for file in os.listdir(self.parts):
                if file.endswith(".h5") and file[6:12] not in self.frames:
                    os.remove(os.path.join(self.parts, file))
            self._write_index()
        self.ranks.allgather(None)  # no rank writes before the folder is ready

    def _part(self, frame, rank=None):
        """The frame's file, or with a `rank` that rank's part of it."""
        return os.path.join(self.parts, f"frame_{frame}.h5" if rank is None else f"frame_{frame}.r{rank:04d}.h5")

    def write(self, snap, time, index):
        """Write this rank's particles of output `index` (every rank calls it)."""
        frame = f"{index:06d}"
        single = self.ranks.size == 1
        with atomic_path(self._part(frame, None if single else self.ranks.rank)) as tmp:
            with h5py.File(tmp, "w") as f:
                f.attrs["time"] = time
                for key in fields_of(snap):
                    f.create_dataset(key, data=snap[key], compression="gzip", compression_opts=1)
        if not single:
            counts = self.ranks.allgather(len(snap["id"]))  # and every part is complete
            if self.ranks.rank == 0:
                parts = [os.path.basename(self._part(frame, r)) for r in range(self.ranks.size)]
                write_joined(self._part(frame), time, parts, counts, snap)
        if self.ranks.rank == 0:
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
