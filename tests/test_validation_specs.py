"""The validation specs (taichisph/validation/specs/) are well formed, and their runner judges
rows as the tolerances say: a measure outside its bound, or with no error to judge, fails."""
import os

import pytest

from taichisph.validation.spec import TIERS, Run, Spec, run_spec
from taichisph.validation.specs import SPECS, STUDIES
from conftest import CASES


@pytest.mark.parametrize("spec", list(SPECS.values()) + list(STUDIES.values()), ids=lambda s: s.name)
def test_every_spec_names_its_case_and_its_report_tiers(spec):
    assert os.path.isfile(os.path.join(CASES, spec.case))
    assert {"quick", "full"} <= set(spec.tiers) <= set(TIERS)
    assert spec.title and spec.definition
    for tier, runs in spec.tiers.items():
        folders = [run.folder for run in runs]
        assert runs and len(set(folders)) == len(folders), tier  # each run its own folder
    if spec.tolerance:
        assert "test" in spec.tiers  # a judged spec is judged by the tests


TINY = """dim: 2
dp: 0.1
domain: {min: [0, 0], max: [1, 1]}
physics: {gravity: [0, 0], speed_of_sound: 10}
time: {end: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [0.5, 0.5]}}}
"""


def tiny_spec(rows, tolerance):
    """A spec of one short run whose measure adds `rows`: (measure, error, key)."""
    def measure(report, run, case, sim):
        sim.run()
        for name, error, key in rows:
            report.row(name, 1.0, 1.0, error, key=key)

    return Spec(name="tiny", title="a tiny spec", definition="errors given", case="tiny.yaml", measure=measure,
                tiers={"test": [Run("a")], "quick": [Run("a")], "full": [Run("a")]}, tolerance=tolerance)


def test_the_runner_fails_a_row_outside_its_bound_or_without_an_error(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY)
    spec = tiny_spec([("inside", 0.01, "k"), ("outside", 0.03, "k"), ("missing", None, "k"), ("free", 9.0, None),
                      ("unbounded", 9.0, "other")], {"k": 0.02})
    report = run_spec(spec, "test", str(tmp_path / "out"), str(tmp_path), overrides={"solver.arch": "cpu"})
    assert [r.measure for r in report.failures] == ["outside", "missing"]
    assert [r.measure for r in report.judged] == ["inside", "outside", "missing"]
    assert report.records[0].time >= 0.01 and report.records[0].start is None
    assert os.path.isdir(tmp_path / "out" / "a")
    with pytest.raises(KeyError, match="no tier 'huge'"):
        run_spec(spec, "huge", str(tmp_path / "out"), str(tmp_path))
