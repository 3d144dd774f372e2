"""Checkpoints: the full state of a run in one .npz file, written atomically, the newest two kept.

A checkpoint holds every carried particle field (slot order, live particles only, fluid first),
the counts, the run's clock and bookkeeping (time, steps, the integrator's step count, excluded
count, output and gauge schedules), the case fingerprint and a format version. Reading one checks
all of it: a truncated or corrupted file (zip CRC), a missing key, another format version or
another case is refused with the reason, and the previous checkpoint is tried.

Over R ranks each rank writes its own particles to `checkpoint_STEP.part_RRRR.npz` and rank 0
then writes `checkpoint_STEP.npz` with the bookkeeping and the number of parts, so no rank holds
more than its own particles. A checkpoint of any rank count resumes on any other: each rank reads
the parts one at a time and keeps the particles of its box, in the order one file of all the
particles would give (the fluid of every part, then the boundary of every part).
"""
import glob
import hashlib
import logging
import os
import re
import zipfile

import numpy as np
import yaml

from ..files import atomic_path, remove_partials

log = logging.getLogger("taichisph")
FORMAT = 1
KEEP = 2
PATTERN = "checkpoint_{:010d}.npz"
PART = "checkpoint_{:010d}.part_{:04d}.npz"
MAIN = re.compile(r"checkpoint_\d{10}\.npz$")


class CheckpointError(RuntimeError):
    """No usable checkpoint (with the reasons each candidate was refused)."""


def case_fingerprint(case):
    """A hash of what makes two runs the same simulation: the physics, the geometry with its motions,
    the damping zones, the resolution and the scheme (integrator, time step, shifting, precision);
    not the end time, outputs, thread count or how the pairs are found, which a resumed run may
    change."""
    raw = case.raw
    keys = ("name", "dim", "dp", "domain", "physics", "geometry", "damping")
    scheme = ("integrator", "verlet_euler_every", "cfl", "dt", "precision", "shifting")
    solver = {k: v for k, v in (raw.get("solver") or {}).items() if k in scheme}
    text = yaml.safe_dump({**{k: raw.get(k) for k in keys}, "solver": solver}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def checkpoint_dir(out_dir):
    return os.path.join(out_dir, "checkpoints")


def write(out_dir, fingerprint, particles, bookkeeping, steps, ranks):
    """Write one checkpoint (atomically), then drop all but the newest KEEP; returns its path.
    `particles`: this rank's saved particle arrays with their counts; `bookkeeping`: the run's
    clock and schedules (the same on every rank); `ranks`: this process's rank, the rank count
    and an allgather (the run's domain). Every rank calls it."""
    folder = checkpoint_dir(out_dir)
    path = os.path.join(folder, PATTERN.format(steps))
    os.makedirs(folder, exist_ok=True)
    if ranks.size == 1:
        _save(path, format=np.int64(FORMAT), fingerprint=np.str_(fingerprint), **particles, **bookkeeping)
    else:
        _save(os.path.join(folder, PART.format(steps, ranks.rank)), format=np.int64(FORMAT),
              fingerprint=np.str_(fingerprint), steps=np.int64(steps), **particles)
        counts = ranks.allgather((int(particles["n_live"]), int(particles["n_fluid"])))  # parts complete
        if ranks.rank == 0:
            _save(path, format=np.int64(FORMAT), fingerprint=np.str_(fingerprint), parts=np.int64(ranks.size),
                  n_live=np.int64(sum(c[0] for c in counts)), n_fluid=np.int64(sum(c[1] for c in counts)),
                  **bookkeeping)
    if ranks.rank == 0:
        kept = candidates(out_dir)[:KEEP]
        for old in set(glob.glob(os.path.join(folder, "checkpoint_*.npz"))) - set(kept) - set(_parts_of(kept)):
            os.remove(old)
    ranks.allgather(None)  # no rank resumes or writes again before the old files are gone
    return path


def _save(path, **arrays):
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)
            f.flush()
            os.fsync(f.fileno())


def _parts_of(paths):
    """The part files a list of main checkpoint files may have."""
    return [p for path in paths for p in glob.glob(path[:-len(".npz")] + ".part_*.npz")]


def clear(out_dir):
    """Remove the checkpoints of an earlier run (a fresh start must not resume into them)."""
    for path in glob.glob(os.path.join(checkpoint_dir(out_dir), "checkpoint_*.npz")):
        os.remove(path)


def candidates(out_dir):
    """Checkpoint files, newest first (partial files of an interrupted write are not candidates)."""
    files = glob.glob(os.path.join(checkpoint_dir(out_dir), "checkpoint_*.npz"))
    return sorted((f for f in files if MAIN.search(f)), reverse=True)


def read(path, fingerprint, steps=None):
    """The arrays of one file, or CheckpointError saying why it is refused (a part must also be
    of `steps`)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as err:
        raise CheckpointError(f"{path}: unreadable ({type(err).__name__}: {err})") from None
    if int(arrays.get("format", -1)) != FORMAT:
        raise CheckpointError(f"{path}: format {arrays.get('format')} is not {FORMAT}")
    if str(arrays.get("fingerprint")) != fingerprint:
        raise CheckpointError(f"{path}: written by another case (fingerprint {arrays.get('fingerprint')}, "
                              f"this case {fingerprint})")
    if steps is not None and int(arrays.get("steps", -1)) != steps:
        raise CheckpointError(f"{path}: of step {arrays.get('steps')}, not {steps}")
    return arrays


def read_share(path, fingerprint, particle_keys, chosen=None, adopt=None):
    """A checkpoint's bookkeeping with the particles `chosen` (a function from positions to a
    mask; all without), fluid first; CheckpointError where the file or one of its parts is
    refused. `particle_keys`: the per-particle arrays; `adopt`: called with the main file's
    arrays before any particle is chosen (the run's domain takes the faces it saved)."""
    main = read(path, fingerprint)
    if adopt is not None:
        adopt(main)
    if "parts" not in main and chosen is None:
        return _require(path, main, particle_keys)
    if "parts" in main:
        steps = int(main["steps"])
        pieces = (read(path[:-len(".npz")] + f".part_{r:04d}.npz", fingerprint, steps)
                  for r in range(int(main["parts"])))
    else:
        pieces = iter([main])
    fluid, boundary = [], []
    for piece in pieces:  # one at a time: a rank never holds more than one part and its share
        _require(path, piece, particle_keys)
        n_fluid = int(piece["n_fluid"])
        mine = np.ones(len(piece["pos"]), bool) if chosen is None else chosen(piece["pos"])
        fluid.append({k: piece[k][:n_fluid][mine[:n_fluid]] for k in particle_keys})
        boundary.append({k: piece[k][n_fluid:][mine[n_fluid:]] for k in particle_keys})
    share = {k: v for k, v in main.items() if k not in particle_keys and k != "parts"}
    share.update({k: np.concatenate([p[k] for p in fluid + boundary]) for k in particle_keys})
    share["n_fluid"] = np.int64(sum(len(p["pos"]) for p in fluid))
    share["n_live"] = share["n_fluid"] + np.int64(sum(len(p["pos"]) for p in boundary))
    return share


def _require(path, arrays, keys):
    missing = set(keys) - set(arrays)
    if missing:
        raise CheckpointError(f"{path}: no {', '.join(sorted(missing))}")
    return arrays


def newest_valid(out_dir, fingerprint, particle_keys, chosen=None, adopt=None):
    """(path, arrays) of the newest checkpoint that reads back whole, parts included, logging
    each one refused; the arrays as `read_share` gives them."""
    remove_partials(checkpoint_dir(out_dir))
    reasons = []
    for path in candidates(out_dir):
        try:
            return path, read_share(path, fingerprint, particle_keys, chosen, adopt)
        except CheckpointError as err:
            log.warning("checkpoint refused: %s", err)
            reasons.append(str(err))
    where = checkpoint_dir(out_dir)
    raise CheckpointError(f"no valid checkpoint in {where}" + (": " + "; ".join(reasons) if reasons else ""))
