"""parallel/compact.py: the slots a predicate chooses, in ascending order, as numpy's nonzero
gives them, across block boundaries, with a field read at them."""
import numpy as np
import pytest
import taichi as ti

from taichisph.driver import backend
from taichisph.parallel.compact import COMPACT_BLOCK, Compactor


@ti.data_oriented
class Flags:
    def __init__(self, capacity):
        self.flag = ti.field(ti.i32, capacity)

    @ti.func
    def wanted(self, i, mode: ti.template()):
        return self.flag[i] == mode


@pytest.mark.parametrize("n", [0, 1, COMPACT_BLOCK - 1, COMPACT_BLOCK, 3 * COMPACT_BLOCK + 17])
def test_compaction_gives_the_chosen_slots_in_order(n):
    backend.init("cpu", 2)
    capacity = 3 * COMPACT_BLOCK + 40
    compactor, flags, ids = Compactor(capacity), Flags(capacity), ti.field(ti.i32, capacity)
    rng = np.random.default_rng(n)
    marks = rng.integers(0, 3, capacity).astype(np.int32)  # modes 0, 1, 2
    marks[n:] = 1  # beyond n: never chosen
    values = rng.integers(0, 1 << 30, capacity).astype(np.int32)
    flags.flag.from_numpy(marks)
    ids.from_numpy(values)
    for mode in (1, 2):
        slots, read = compactor.selected(n, flags, mode, ids)
        expected = np.nonzero(marks[:n] == mode)[0]
        np.testing.assert_array_equal(slots, expected)
        np.testing.assert_array_equal(read, values[expected])
