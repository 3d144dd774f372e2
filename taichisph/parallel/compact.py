"""Stream compaction on the device: the slots a predicate chooses, in ascending order, and only those
come back to the host (a rank's NL sends O(halo) particles; reading its whole layout back would be
O(particles) every step).

Blocked like the neighbour list's prefix sum (sph/cells.py): each block of COMPACT_BLOCK slots
counts its chosen slots in parallel with the others, one thread turns the block counts into offsets, and
each block writes its chosen slots from its offset in slot order. The order is fixed by the
slots, not by thread timing, so the result is the same on every run and every backend. The
predicate is the caller's: `chooser.wanted(i, mode)`, a Taichi function of a data-oriented object,
evaluated in both passes (so it must not change what it reads).
"""
import numpy as np
import taichi as ti

COMPACT_BLOCK = 1024  # slots per block: the serial pass covers capacity / COMPACT_BLOCK counts


@ti.data_oriented
class Compactor:
    def __init__(self, capacity):
        self.slots = ti.field(ti.i32, capacity)
        self.block_start = ti.field(ti.i32, -(-capacity // COMPACT_BLOCK))
        self.total = ti.field(ti.i32, ())

    @ti.kernel
    def _compact(self, n: ti.i32, chooser: ti.template(), mode: ti.template()):
        blocks = (n + COMPACT_BLOCK - 1) // COMPACT_BLOCK
        for k in range(blocks):  # each block's count
            count = 0
            for i in range(k * COMPACT_BLOCK, ti.min((k + 1) * COMPACT_BLOCK, n)):
                count += ti.cast(chooser.wanted(i, mode), ti.i32)
            self.block_start[k] = count
        ti.loop_config(serialize=True)
        for _ in range(1):  # the counts into offsets, by one thread
            total = 0
            for k in range(blocks):
                count = self.block_start[k]
                self.block_start[k] = total
                total += count
            self.total[None] = total
        for k in range(blocks):  # each block's chosen slots, from its offset
            at = self.block_start[k]
            for i in range(k * COMPACT_BLOCK, ti.min((k + 1) * COMPACT_BLOCK, n)):
                if chooser.wanted(i, mode):
                    self.slots[at] = i
                    at += 1

    @ti.kernel
    def _read(self, slots: ti.types.ndarray(), values: ti.types.ndarray(), field: ti.template()):
        for k in range(slots.shape[0]):
            slots[k] = self.slots[k]
            values[k] = field[self.slots[k]]

    @ti.kernel
    def _read_more(self, values: ti.types.ndarray(), field: ti.template()):
        for k in range(values.shape[0]):
            values[k] = field[self.slots[k]]

    def selected(self, n, chooser, mode, field, *more):
        """(slots, field at those slots, each of `more` at them) of the slots among [0, n) that
        `chooser.wanted(i, mode)` picks, ascending; the fields i32 ones read at the chosen slots
        (ids, owners, flags)."""
        self._compact(n, chooser, mode)
        count = int(self.total[None])
        slots, values = np.empty(count, np.int32), np.empty(count, np.int32)
        extra = [np.empty(count, np.int32) for _ in more]
        if count:
            self._read(slots, values, field)
            for array, other in zip(extra, more):
                self._read_more(array, other)
        return (slots, values, *extra)
