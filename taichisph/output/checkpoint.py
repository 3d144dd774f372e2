"""Checkpoints: the full state of a run in one .npz file, written atomically, the newest two kept.

A checkpoint holds every carried particle field (slot order, live particles only), the counts, the
run's clock and bookkeeping (time, steps, the integrator's step count, excluded count, output and
gauge schedules), the case fingerprint and a format version. Reading one checks all of it: a
truncated or corrupted file (zip CRC), a missing key, another format version or another case is
refused with the reason, and the previous checkpoint is tried.
"""
import glob
import hashlib
import logging
import os
import zipfile

import numpy as np
import yaml

from . import atomic_path, remove_partials

log = logging.getLogger("taichisph")
FORMAT = 1
KEEP = 2
PATTERN = "checkpoint_{:010d}.npz"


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


def write(out_dir, fingerprint, arrays, steps):
    """Write one checkpoint (atomically), then drop all but the newest KEEP; returns its path."""
    folder = checkpoint_dir(out_dir)
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, PATTERN.format(steps))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, format=np.int64(FORMAT), fingerprint=np.str_(fingerprint), **arrays)
            f.flush()
            os.fsync(f.fileno())
    for old in candidates(out_dir)[KEEP:]:
        os.remove(old)
    return path


def clear(out_dir):
    """Remove the checkpoints of an earlier run (a fresh start must not resume into them)."""
    for path in glob.glob(os.path.join(checkpoint_dir(out_dir), "checkpoint_*.npz")):
        os.remove(path)


def candidates(out_dir):
    """Checkpoint files, newest first (partial files of an interrupted write are not candidates)."""
    files = glob.glob(os.path.join(checkpoint_dir(out_dir), "checkpoint_*.npz"))
    return sorted((f for f in files if ".partial" not in f), reverse=True)


def read(path, fingerprint):
    """The arrays of one checkpoint, or CheckpointError saying why it is refused."""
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
    return arrays


def newest_valid(out_dir, fingerprint):
    """(path, arrays) of the newest checkpoint that reads back whole, logging each one refused."""
    remove_partials(checkpoint_dir(out_dir))
    reasons = []
    for path in candidates(out_dir):
        try:
            return path, read(path, fingerprint)
        except CheckpointError as err:
            log.warning("checkpoint refused: %s", err)
            reasons.append(str(err))
    where = checkpoint_dir(out_dir)
    raise CheckpointError(f"no valid checkpoint in {where}" + (": " + "; ".join(reasons) if reasons else ""))
