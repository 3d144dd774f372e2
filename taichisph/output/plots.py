"""Figures of a run's time series (`taichisph plot`, and `output.plots: true` at a run's end).

A run's folder holds gauges.csv and bodies.csv (output/table.py) and run.json, which names each
gauge's type, unit and columns and the boundary bodies. From them:

- one figure per gauge type (`gauges_height.png`, `gauges_force.png`, ...): every column of
  that type's gauges against time, the unit on the y axis;
- one figure per body (`body_<name>.png`): its centre, velocity, rotation and angular velocity,
  the fluid's force and torque on it, in panels;
- with `compare`, a CSV of measured series (a header, time in its first column): a column named
  like a plotted gauge column (or, for a one-column gauge, like the gauge) is drawn dashed beside it.

matplotlib is an optional dependency (`pip install 'taichisph[plots]'`): without it `make_plots`
raises PlotsUnavailable with that advice. Figures are drawn off-screen (Agg) and each file is
written whole or not at all (atomic_path).
"""
import json
import os

import numpy as np

from ..files import atomic_path

GAUGE_FIGURES = {  # gauge type -> (title, quantity, unit)
    "height": ("surface height", "height", "m"),
    "pressure": ("pressure", "pressure", "Pa"),
    "velocity": ("velocity", "velocity", "m/s"),
    "force": ("force on a body", "force", "N"),
    "front": ("surge front", "front x", "m"),
}
FORMATS = ("png", "svg")


class PlotsUnavailable(RuntimeError):
    """matplotlib is not installed."""


class PlotError(ValueError):
    """What was asked cannot be plotted from this folder (named in the message)."""


def gauge_metadata(gauges):
    """run.json's record of the gauges (measure/gauges.py's, or anything with a name, a type and
    CSV columns): name, type, unit, columns."""
    return [{"name": g.name, "type": g.type, "unit": GAUGE_FIGURES[g.type][2], "columns": list(g.columns)}
            for g in gauges]


def read_table(path):
    """(column names, rows) of a CSV with a header line: time first."""
    with open(path) as f:
        names = [n.strip() for n in f.readline().strip().split(",")]
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if rows.size and rows.shape[1] != len(names):
        raise PlotError(f"{path}: {rows.shape[1]} values a row under {len(names)} header names")
    return names, rows.reshape(-1, len(names))


def _figure(panels):
    try:
        from matplotlib.figure import Figure
    except ImportError as err:
        raise PlotsUnavailable("taichisph plot needs matplotlib: pip install 'taichisph[plots]'") from err
    fig = Figure(figsize=(8, 2.6 * panels + 0.6), layout="constrained")
    return fig, fig.subplots(panels, 1, sharex=True, squeeze=False)[:, 0]


def _save(fig, path, fmt):
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt, dpi=120)
    return path


def _body_panels(name, dim):
    """(y label, columns) per panel of one body's figure, as bodies.csv names them (bodies/report.py)."""
    axes = "xyz"[:dim]
    panels = [("centre [m]", [f"{name}_{a}" for a in axes]), ("velocity [m/s]", [f"{name}_v{a}" for a in axes])]
    if dim == 2:
        panels += [("rotation [rad]", [f"{name}_angle"]), ("angular velocity [rad/s]", [f"{name}_omega"]),
                   ("force [N]", [f"{name}_F{a}" for a in axes]), ("torque [N m]", [f"{name}_T"])]
    else:
        panels += [("angular velocity [rad/s]", [f"{name}_omega_{a}" for a in axes]),
                   ("force [N]", [f"{name}_F{a}" for a in axes]), ("torque [N m]", [f"{name}_T{a}" for a in axes])]
    return panels


def _draw(ax, t, table, columns, measured, label_of=lambda c: c):
    index = {n: k for k, n in enumerate(table[0])}
    for c in columns:
        line, = ax.plot(t, table[1][:, index[c]], lw=1.2, label=label_of(c))
        if c in measured:
            mt, mv = measured[c]
            ax.plot(mt, mv, "--", lw=1.2, color=line.get_color(), label=f"{label_of(c)}, measured")
    ax.grid(alpha=0.3)
    if len(columns) + sum(c in measured for c in columns) > 1:
        ax.legend(fontsize="small", ncol=min(4, len(columns)))


def _measured(compare, gauges):
    """{plotted column: (t, values)} from the compare CSV, and its columns that match none."""
    if compare is None:
        return {}, []
    names, rows = read_table(compare)
    alias = {g["name"]: g["columns"][0] for g in gauges if len(g["columns"]) == 1}
    plotted = {c for g in gauges for c in g["columns"]}
    found, unmatched = {}, []
    for k, name in enumerate(names[1:], start=1):
        column = name if name in plotted else alias.get(name)
        if column is None:
            unmatched.append(name)
        else:
            found[column] = (rows[:, 0], rows[:, k])
    return found, unmatched


def figures(run_dir, gauges=None, bodies=None, compare=None):
    """The figures of the run in `run_dir`, as ([(file stem, matplotlib Figure)], the compare
    file's columns that matched no gauge). `gauges`: the gauge names to plot (None: all);
    `bodies`: the bodies' figures (None: when no gauge names were given)."""
    marker = os.path.join(run_dir, "run.json")
    if not os.path.exists(marker):
        raise PlotError(f"{run_dir}: no run.json; expected the output folder of a taichisph run")
    with open(marker) as f:
        run = json.load(f)
    if "gauges" not in run:
        raise PlotError(f"{marker} does not list the gauges (an earlier taichisph wrote it); run the case again")
    known = {g["name"]: g for g in run["gauges"]}
    unknown = sorted(set(gauges or ()) - set(known))
    if unknown:
        raise PlotError(f"--gauges {' '.join(unknown)}: no such gauge; the run has {', '.join(known) or 'none'}")
    chosen = [g for g in run["gauges"] if gauges is None or g["name"] in gauges]
    bodies = gauges is None if bodies is None else bodies
    measured, unmatched = _measured(compare, chosen)
    made = []
    table_path = os.path.join(run_dir, "gauges.csv")
    if chosen and os.path.exists(table_path):
        table = read_table(table_path)
        t = table[1][:, 0]
        for kind, (title, quantity, unit) in GAUGE_FIGURES.items():
            columns = [c for g in chosen if g["type"] == kind for c in g["columns"]]
            if columns:
                fig, (ax,) = _figure(1)
                _draw(ax, t, table, columns, measured)
                ax.set(title=f"{run['case']}: {title}", xlabel="t [s]", ylabel=f"{quantity} [{unit}]")
                made.append((f"gauges_{kind}", fig))
    body_path = os.path.join(run_dir, "bodies.csv")
    if bodies and os.path.exists(body_path):
        table = read_table(body_path)
        t = table[1][:, 0]
        for name in run.get("bodies", []):
            panels = _body_panels(name, run["dim"])
            fig, axes = _figure(len(panels))
            for ax, (ylabel, columns) in zip(axes, panels):
                _draw(ax, t, table, columns, {}, label_of=lambda c, n=name: c[len(n) + 1:])
                ax.set_ylabel(ylabel)
            axes[0].set_title(f"{run['case']}: body {name}")
            axes[-1].set_xlabel("t [s]")
            made.append((f"body_{name}", fig))
    return made, unmatched


def make_plots(run_dir, gauges=None, bodies=None, out=None, fmt="png", compare=None):
    """Write `figures(run_dir, gauges, bodies, compare)` to `out` (default `run_dir`/plots) as
    `fmt`; returns (the paths written, the compare file's columns that matched no gauge)."""
    if fmt not in FORMATS:
        raise PlotError(f"format {fmt!r}: expected one of {', '.join(FORMATS)}")
    made, unmatched = figures(run_dir, gauges, bodies, compare)
    out = out or os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    return [_save(fig, os.path.join(out, f"{stem}.{fmt}"), fmt) for stem, fig in made], unmatched
