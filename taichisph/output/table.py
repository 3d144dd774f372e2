"""Gauge time series as CSV: a header `time,<columns...>`, then one row per gauge time."""
from __future__ import annotations

import os


class GaugeTable:
    def __init__(self, out_dir, columns):
        self.path = os.path.join(out_dir, "gauges.csv")
        self.columns = columns

    def start(self):
        with open(self.path, "w") as f:
            f.write(",".join(["time"] + self.columns) + "\n")

    def write(self, time, values):
        with open(self.path, "a") as f:
            f.write(",".join([f"{time:.9g}"] + [f"{v:.9g}" for v in values]) + "\n")
