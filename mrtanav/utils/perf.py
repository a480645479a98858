"""Process-level performance settings for CPU runs (opt-in; called by the CLI and benchmarks)."""

from __future__ import annotations

import ctypes
import ctypes.util
import os

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
_MMAP_MAX = 32 * 1024 * 1024  # glibc's upper bound for M_MMAP_THRESHOLD on 64-bit


def tune_malloc() -> bool:
    """Keep large freed tensors in glibc's heap instead of returning them to the kernel.

    Every env step frees and re-allocates multi-MB tensors (the lidar frame stack); by default
    glibc serves those with mmap/munmap, and the page faults on fresh pages cost more than the
    simulation (measured: 22 ms -> 13 ms per step at 1024 envs on 2 cores). Raising the mmap and
    trim thresholds reuses the memory. Returns False where glibc is not available.
    """
    name = ctypes.util.find_library("c")
    if os.name != "posix" or name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        ok = libc.mallopt(_M_MMAP_THRESHOLD, _MMAP_MAX) == 1
        ok &= libc.mallopt(_M_TRIM_THRESHOLD, 1 << 30) == 1
        return bool(ok)
    except (OSError, AttributeError):
        return False


def cpu_name() -> str:
    """The CPU model ("AMD EPYC", "Intel(R) Xeon(R) ...") and its logical core count, for
    benchmark records; falls back to the architecture name."""
    import platform

    model = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            model = next((line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")), "")
    except OSError:
        pass
    return f"{model or platform.processor() or platform.machine()}, {os.cpu_count()} logical cores"
