"""Property-based tests of the case loader: random mutations of valid cases (wrong types, missing
keys, NaN, negative and huge values) give a valid case or a CaseError that names a key path, never
another exception, and never start Taichi."""
import copy
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taichisph.driver import backend
from taichisph.config.case import CaseError, case_from_dict
from conftest import case_path

VALID = [yaml.safe_load(open(case_path(name)))
         for name in ("dambreak2d.yaml", "still_water.yaml", "dambreak3d.yaml")]

BAD_VALUES = st.one_of(
    st.none(), st.booleans(), st.text(max_size=8),
    st.integers(min_value=-10**12, max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([float("nan"), -1.0, 0.0, 1e300, -1e300, 1e-300]),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def key_paths(node, prefix=()):
    """Every path to a value in a nested dict/list."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from key_paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from key_paths(v, prefix + (i,))


def mutate(raw, path, value, delete):
    raw = copy.deepcopy(raw)
    if not path:
        return value
    node = raw
    for k in path[:-1]:
        node = node[k]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return raw


@pytest.fixture(autouse=True)
def no_taichi(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the case loader started Taichi")

    monkeypatch.setattr(backend, "init", refuse)


@pytest.mark.slow
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), value=BAD_VALUES, delete=st.booleans())
def test_mutated_cases_load_or_fail_with_a_key_path(data, value, delete):
    raw = data.draw(st.sampled_from(VALID))
    path = data.draw(st.sampled_from(list(key_paths(raw))))
    try:
        case = case_from_dict(mutate(raw, path, value, delete))
    except CaseError as err:
        assert str(err).startswith("case key '")
        assert err.expected
        return
    # it loaded: then every number in it is finite and the sizes are sane
    assert case.dp > 0 and math.isfinite(case.dp)
    assert all(hi > lo for lo, hi in zip(case.domain.min, case.domain.max))
    assert case.time.end > 0


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(dp=st.floats(min_value=1e-9, max_value=1e-4))
def test_huge_particle_counts_are_refused_before_any_work(dp):
    raw = copy.deepcopy(VALID[2])
    raw["dp"] = dp
    with pytest.raises(CaseError, match="'dp'.*fewer than"):
        case_from_dict(raw)
