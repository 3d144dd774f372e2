"""A validation case as a declarative spec: the case file, the runs each tier makes (as overrides of
the case), the function that drives a run and measures it, and the tolerance each measure is
held to. One runner (`run_spec`) serves the report (tools/validate.py: tiers "quick" and "full")
and the tests (tier "test", the coarse runs a test suite can afford), so a comparison is written
once.

A measure's row carries a `key`; `Spec.tolerance[key]` bounds its error (the row's relative error
unless its definition says otherwise). A row without a tolerance is reported, not judged."""
import os
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import yaml

from ..config.case import case_from_dict
from ..driver.simulation import Simulation
from ..output import checkpoint

TIERS = ("test", "quick", "full")  # the tests', the coarse report's and the published resolutions' runs
QUIET = {"solver.arch": "auto", "output.progress_every": 0, "output.vtk": False, "output.hdf5": False,
         "output.frames": False}


@dataclass(frozen=True)
class Run:
    """One run of a spec: `folder` names its output folder (and, for the measure, the variant);
    `overrides` are dotted case keys; `params` are the measure's own settings for this run (a
    wall's offset, a release height); `edit(raw) -> raw` changes the case before the overrides
    (removes a geometry entry, say)."""
    folder: str
    overrides: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    edit: Callable = None


@dataclass(frozen=True)
class Spec:
    """`case`: the case file, relative to the cases folder; `tiers`: tier -> the runs it makes;
    `measure(report, run, case, sim)`: runs `sim` (to its end, or in steps) and adds rows and
    curves to `report`; `begin(report, tier)` and `end(report)`: optional, before the first run
    and after the last (panels and reference curves the runs share); `tolerance`: row key -> the
    largest error that passes; `keeps`: a file of the report's -> the file of the last run's output
    it copies (the raw gauges, for a reader's own plots)."""
    name: str
    title: str
    definition: str
    case: str
    tiers: dict
    measure: Callable
    tolerance: dict = field(default_factory=dict)
    begin: Callable = None
    end: Callable = None
    keeps: dict = field(default_factory=dict)


@dataclass
class Row:
    measure: str
    simulated: float = None
    reference: float = None
    error: float = None
    key: str = None
    tolerance: float = None

    @property
    def failed(self):
        return self.tolerance is not None and (self.error is None or not self.error <= self.tolerance)


@dataclass
class Record:
    """A finished run: its `Run` and case, its particle count at the start, the particles it
    excluded, its end time and (when asked) its particles at the start and at the end. It keeps
    no simulation: the next run's replaces the Taichi runtime the last one's fields lived in."""
    run: Run
    case: object
    n_initial: int
    excluded: int
    time: float
    start: dict = None
    end: dict = None


class Report:
    """One spec's rows and plot panels, and the runs that made them."""

    def __init__(self, spec, tier):
        self.spec, self.tier = spec, tier
        self.rows, self.panels, self.records = [], [], []  # panels: (title, xlabel, ylabel, ylim, curves)
        self.memo = {}  # what one run's measure leaves for a later one's (an incident wave, say)

    def row(self, measure, simulated=None, reference=None, error=None, key=None):
        tolerance = self.spec.tolerance.get(key) if key is not None else None
        self.rows.append(Row(measure, simulated, reference, error, key, tolerance))

    def panel(self, xlabel, ylabel, title=None, ylim=None):
        """Open a panel (the next curves go to it); returns its index, for curve(panel=)."""
        self.panels.append((title, xlabel, ylabel, ylim, []))
        return len(self.panels) - 1

    def curve(self, label, x, y, style="-", panel=-1):
        self.panels[panel][4].append((label, x, y, style))

    @property
    def judged(self):
        return [r for r in self.rows if r.tolerance is not None]

    @property
    def failures(self):
        return [r for r in self.rows if r.failed]

    @property
    def resolutions(self):
        return list(dict.fromkeys(f"dp = {r.case.dp:g} m, {r.n_initial:,} particles"
                                  for r in self.records))


def gauge_table(case):
    """A finished run's gauges.csv as a numpy record array (its columns by gauge name)."""
    return np.genfromtxt(os.path.join(case.output.dir, "gauges.csv"), delimiter=",", names=True)


def body_table(case):
    """A finished run's bodies.csv as a numpy record array."""
    return np.genfromtxt(os.path.join(case.output.dir, "bodies.csv"), delimiter=",", names=True)


def run_spec(spec, tier, out, cases, overrides=None, resume=False, keep_particles=False):
    """Make the runs of `spec`'s `tier`, each in its own folder under `out`, with the case files
    under `cases` and `overrides` (dotted keys) over every run's own; returns the `Report`.
    `resume`: a run with a checkpoint in its folder goes on from it. `keep_particles`: each record
    keeps its particles at the start and the end (for the tests' conservation checks)."""
    if tier not in spec.tiers:
        raise KeyError(f"validation {spec.name!r} has no tier {tier!r} (it has {', '.join(spec.tiers)})")
    report = Report(spec, tier)
    if spec.begin:
        spec.begin(report, tier)
    path = os.path.join(cases, spec.case)
    for run in spec.tiers[tier]:
        with open(path) as f:
            raw = yaml.safe_load(f)
        raw.setdefault("name", os.path.splitext(os.path.basename(path))[0])
        if run.edit:
            raw = run.edit(raw)
        folder = os.path.normpath(os.path.join(out, run.folder))
        case = case_from_dict(raw, {**QUIET, "output.dir": folder, **run.overrides, **(overrides or {})},
                              source=path)
        sim = Simulation(case, overwrite=True, resume=resume and bool(checkpoint.candidates(folder)))
        start = sim.particles() if keep_particles else None
        spec.measure(report, run, case, sim)
        report.records.append(Record(run, case, sim.solver.n_initial, sim.excluded, sim.time, start,
                                     sim.particles() if keep_particles else None))
    if spec.end:
        spec.end(report)
    return report
