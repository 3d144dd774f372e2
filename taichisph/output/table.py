"""Time series as CSV (gauges.csv, bodies.csv): a header `time,<columns...>`, then one row per
gauge time.

Each row goes to the file in one write() of one short line, so a killed run leaves whole rows
only; a resumed run first drops the rows after its checkpoint (rewriting the file atomically).
"""
import os

from ..files import atomic_path


class GaugeTable:
    def __init__(self, out_dir, columns, name="gauges.csv"):
        self.path = os.path.join(out_dir, name)
        self.columns = columns

    def header(self):
        return ",".join(["time"] + self.columns) + "\n"

    def start(self):
        with atomic_path(self.path) as tmp:
            with open(tmp, "w") as f:
                f.write(self.header())

    def resume(self, time):
        """Keep the rows up to `time` (the checkpoint's), drop later and torn ones."""
        rows = []
        if os.path.exists(self.path):
            with open(self.path) as f:
                lines = f.readlines()[1:]
            rows = [ln for ln in lines if ln.endswith("\n") and float(ln.split(",", 1)[0]) <= time * (1 + 1e-12)]
        with atomic_path(self.path) as tmp:
            with open(tmp, "w") as f:
                f.write(self.header() + "".join(rows))

    def write(self, time, values):
        line = ",".join([f"{time:.17g}"] + [f"{v:.9g}" for v in values]) + "\n"
        with open(self.path, "a") as f:
            f.write(line)
