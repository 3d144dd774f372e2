"""Taichi runtime set-up from a case: arch (cpu | cuda | auto), CPU threads, precision.

`auto` means CUDA when a CUDA device answers, else the CPU backend, said in one log line; a GPU API
other than CUDA is never picked (Taichi's `ti.gpu` can land on a software Vulkan driver, far
slower than the CPU).
Each call re-initialises the runtime, so one process can build many simulations (tests) without
running into Taichi's limit on field trees; a previous Simulation's fields are invalid after it.
"""
from __future__ import annotations

import logging
import os

log = logging.getLogger("taichisph")

os.environ.setdefault("TI_SKIP_VERSION_CHECK", "ON")


def cuda_available():
    """True when the CUDA driver answers with a device (checked without starting Taichi)."""
    import ctypes

    for name in ("libcuda.so.1", "libcuda.so", "nvcuda.dll"):
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        count = ctypes.c_int(0)
        if lib.cuInit(0) == 0 and lib.cuDeviceGetCount(ctypes.byref(count)) == 0:
            return count.value > 0
    return False


def init(arch="auto", threads=0, precision="f32"):
    """(Re)start Taichi; returns (arch name, real type ti.f32 or ti.f64, CPU threads)."""
    import taichi as ti

    if arch == "auto":
        arch = "cuda" if cuda_available() else "cpu"
        log.info("arch auto: using %s", arch)
    if arch == "cuda" and not cuda_available():
        raise RuntimeError("solver.arch is 'cuda' but no CUDA device answers on this machine; "
                           "use arch: cpu or auto")
    real = ti.f64 if precision == "f64" else ti.f32
    threads = threads or os.cpu_count() or 1
    if getattr(ti.lang.impl.get_runtime(), "prog", None) is not None:
        ti.reset()
    options = dict(default_fp=real, default_ip=ti.i32, log_level=ti.WARN, offline_cache=True)
    if arch == "cuda":
        ti.init(arch=ti.cuda, **options)
    else:
        ti.init(arch=ti.cpu, cpu_max_num_threads=threads, **options)
    return arch, real, threads
