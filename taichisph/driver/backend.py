"""Taichi runtime set-up from a case: arch (cpu | cuda | auto), CPU threads, precision.

`auto` means CUDA when a CUDA device answers, else the CPU backend, said in one log line; a GPU API
other than CUDA is never picked (Taichi's `ti.gpu` can land on a software Vulkan driver, far
slower than the CPU).
Each call re-initialises the runtime, so one process can build many simulations (tests) without
running into Taichi's limit on field trees; a previous Simulation's fields are invalid after it.
In a multi-process run on a machine with several GPUs, each rank takes the GPU of its rank among
the ranks on that machine (`gpu_for_rank`), unless CUDA_VISIBLE_DEVICES already says.
"""
from __future__ import annotations

import logging
import os

log = logging.getLogger("taichisph")

os.environ.setdefault("TI_SKIP_VERSION_CHECK", "ON")


def cuda_device_count():
    """How many CUDA devices the driver reports (0 without a driver), asked without starting Taichi."""
    import ctypes

    for name in ("libcuda.so.1", "libcuda.so", "nvcuda.dll"):
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        count = ctypes.c_int(0)
        if lib.cuInit(0) == 0 and lib.cuDeviceGetCount(ctypes.byref(count)) == 0:
            return count.value
    return 0


def cuda_available():
    """True when the CUDA driver answers with a device."""
    return cuda_device_count() > 0


def gpu_for_rank(node_rank, devices, environ):
    """The CUDA_VISIBLE_DEVICES value for the rank `node_rank` among its machine's ranks: the
    devices in turn (rank k takes device k mod `devices`); None to leave the choice alone (one
    device or none, or CUDA_VISIBLE_DEVICES already set in `environ`, by the user or the launcher)."""
    if "CUDA_VISIBLE_DEVICES" in environ or devices <= 1:
        return None
    return str(node_rank % devices)


def choose_gpu(node_rank):
    """Before CUDA starts in this process: point it at this rank's GPU (gpu_for_rank). The devices
    are counted in a child process, since CUDA reads CUDA_VISIBLE_DEVICES once, when it starts."""
    import subprocess
    import sys

    if "CUDA_VISIBLE_DEVICES" in os.environ:
        return
    count = ("import importlib.util as u, sys; s = u.spec_from_file_location('backend', sys.argv[1]); "
             "m = u.module_from_spec(s); s.loader.exec_module(m); print(m.cuda_device_count())")  # no Taichi import
    probe = subprocess.run([sys.executable, "-c", count, __file__], capture_output=True, text=True)
    devices = int(probe.stdout.strip() or 0) if probe.returncode == 0 else 0
    choice = gpu_for_rank(node_rank, devices, os.environ)
    if choice is not None:
        os.environ["CUDA_VISIBLE_DEVICES"] = choice
        log.info("rank %d on this machine: CUDA device %s of %d", node_rank, choice, devices)


def init(arch="auto", threads=0, precision="f32", node_rank=None):
    """(Re)start Taichi; returns (arch name, real type ti.f32 or ti.f64, CPU threads). `node_rank`:
    this process's rank among the MPI ranks on its machine (None in a single process), so that
    each rank takes its own GPU."""
    import taichi as ti

    if node_rank is not None and arch != "cpu":
        choose_gpu(node_rank)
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
