"""Time series read from CSV files at check time (a motion's table, an inlet's speed): a header
line, then rows of numbers, time first; a missing or malformed file stops the run before any work,
naming the key. `write_table` writes one in that layout."""
import os

import numpy as np

from ..files import atomic_path
from .schema import CaseError


def existing_file(file, path, case_dir):
    """The full path of the CSV `file` named at key `path` (relative to `case_dir`), which must exist."""
    name = file if isinstance(file, str) else None
    full = os.path.join(case_dir, name) if name and not os.path.isabs(name) else name
    if full is None or not os.path.isfile(full):
        raise CaseError(path, file, "an existing CSV file (relative to the case file)")
    return full


def read_series(file, path, case_dir, columns, what):
    """(times, values (n, columns)) of the CSV `file` (relative to `case_dir`), at key `path`;
    `what` names the value columns in the error ('the angle')."""
    full = existing_file(file, path, case_dir)
    rows = []
    with open(full) as f:
        for line in f:
            cells = [c.strip() for c in line.split(",")]
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                if rows:
                    raise CaseError(path, file, f"numbers on every line after the header (line {line.strip()!r})")
    data = np.array(rows, dtype=np.float64)
    if data.ndim != 2 or data.shape[0] < 2 or data.shape[1] != 1 + columns or not np.all(np.isfinite(data)):
        raise CaseError(path, file, f"at least 2 rows of {1 + columns} finite numbers (time and {what})")
    if np.any(np.diff(data[:, 0]) <= 0):
        raise CaseError(path, file, "times that increase from row to row")
    return data[:, 0], data[:, 1:]


def write_table(path, names, rows):
    """The CSV `read_series` reads: a header of `names`, then a row per line of `rows`, every
    number as repr writes it (read back to the last digit), written whole or not at all."""
    with atomic_path(os.fspath(path)) as tmp, open(tmp, "w") as f:
        f.write(",".join(names) + "\n")
        for row in np.asarray(rows, dtype=np.float64):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
