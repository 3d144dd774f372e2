"""Wall time per stage of the step (NL, PI, SU) and of the outputs, for run.log and the benchmarks."""
import time as wallclock
from contextlib import contextmanager

STAGES = ("NL", "PI", "SU", "output")
STAGE_SAMPLE_EVERY = 10  # on CUDA, steps between the steps whose stages are timed (StageTimers)


class StageTimers:
    """Wall time per stage. A stage timed inside another (PI inside SU) is taken out of the outer one.

    Timing a stage honestly means waiting for the device at its end (`sync`). On CUDA, where
    kernels are queued and run asynchronously, that wait is a host round trip, so the stages of a
    step are timed only every `sample_every`-th step (synchronised at its start as well, so that
    it does not inherit the queue of the steps before it) and the totals are scaled to all steps:
    the other steps run without a round trip (none per step except outputs and gauges).
    On the CPU backend a kernel returns when done, the wait costs nothing and every step is
    timed. Outputs are always timed (they read the device anyway)."""

    def __init__(self, sync, sample_every=1):
        self.sync, self.sample_every = sync, sample_every
        self.reset()

    def reset(self):
        self.seconds = dict.fromkeys(STAGES, 0.0)  # measured, over the timed steps
        self.steps, self.timed_steps = 0, 0
        self._timing = True
        self._inner = []  # time spent in nested stages, one entry per open stage

    def begin_step(self):
        self._timing = self.steps % self.sample_every == 0
        self.steps += 1
        if self._timing:
            self.timed_steps += 1
            if self.sample_every > 1:
                self.sync()

    @contextmanager
    def __call__(self, stage):
        if stage != "output" and not self._timing:
            yield
            return
        start = wallclock.perf_counter()
        self._inner.append(0.0)
        try:
            yield
        finally:
            self.sync()
            elapsed = wallclock.perf_counter() - start
            self.seconds[stage] += elapsed - self._inner.pop()
            if self._inner:
                self._inner[-1] += elapsed

    def totals(self):
        """Seconds per stage over all steps: the timed steps' times scaled to every step."""
        scale = self.steps / self.timed_steps if self.timed_steps else 0.0
        return {k: v if k == "output" else v * scale for k, v in self.seconds.items()}

    def report(self, n_particles):
        seconds = self.totals()
        total = sum(seconds.values()) or 1e-12
        parts = ", ".join(f"{k} {v:.2f} s ({100 * v / total:.1f} %)" for k, v in seconds.items())
        rate = self.steps * n_particles / max(total - seconds["output"], 1e-12)
        sampled = f" (stages timed on one step in {self.sample_every})" if self.sample_every > 1 else ""
        return f"time per stage{sampled}: {parts}; {rate:,.0f} particle-steps/s"
