"""parallel/compact.py: the flagged slots in ascending order, as numpy's nonzero gives them,
across block boundaries, with a field read at them."""
import numpy as np
import pytest
import taichi as ti

from taichisph import backend
from taichisph.parallel.compact import COMPACT_BLOCK, Compactor


@pytest.mark.parametrize("n", [0, 1, COMPACT_BLOCK - 1, COMPACT_BLOCK, 3 * COMPACT_BLOCK + 17])
def test_compaction_gives_the_flagged_slots_in_order(n):
    backend.init("cpu", 2)
    capacity = 3 * COMPACT_BLOCK + 40
    compactor, ids = Compactor(capacity), ti.field(ti.i32, capacity)
    rng = np.random.default_rng(n)
    flags = (rng.random(capacity) < 0.3).astype(np.int32)
    flags[n:] = 1  # beyond n: never chosen
    values = rng.integers(0, 1 << 30, capacity).astype(np.int32)
    compactor.flag.from_numpy(flags)
    ids.from_numpy(values)
    slots, read = compactor.selected(n, ids)
    expected = np.nonzero(flags[:n])[0]
    np.testing.assert_array_equal(slots, expected)
    np.testing.assert_array_equal(read, values[expected])
