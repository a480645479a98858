"""Refuse, before allocating, sizes that cannot fit in memory (with the estimate).

The memory a process may use is the least of the machine's physical memory, what its address-space
limit leaves (``RLIMIT_AS``, e.g. ``ulimit -v``, minus what the process already maps) and what its
cgroup leaves (a container's or a batch job's ``memory.max`` / ``memory.limit_in_bytes`` minus its
current usage)."""

from __future__ import annotations

import os
from pathlib import Path

try:
    import resource
except ImportError:  # pragma: no cover - not on POSIX
    resource = None  # type: ignore[assignment]

UNLIMITED = 2**60  # cgroup v1 writes "no limit" as a page-rounded 2**63 - 1
CGROUP_ROOT = Path("/sys/fs/cgroup")


def total_memory_bytes() -> int | None:
    """Physical memory of this machine (None where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not on Linux / macOS
        return None


def _read_int(path: Path) -> int | None:
    try:
        text = path.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None
    return int(text) if text.isdigit() and len(text) < 24 else None  # "max" (v2): no limit


def _mapped_bytes() -> int | None:
    """This process's virtual size (``VmSize`` of ``/proc/self/status``), which RLIMIT_AS bounds."""
    try:
        for line in Path("/proc/self/status").read_text(encoding="ascii").splitlines():
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError, UnicodeDecodeError):
        pass
    return None


def address_space_left() -> int | None:
    """What ``RLIMIT_AS`` (soft) leaves this process, or None when it is unlimited or unknown."""
    if resource is None:  # pragma: no cover
        return None
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft == resource.RLIM_INFINITY or soft < 0:
        return None
    return max(0, soft - (_mapped_bytes() or 0))


def _cgroup_dirs(root: Path, proc_cgroup: Path) -> list[tuple[Path, str, str]]:
    """(folder, limit file, usage file) of this process's memory cgroup, v2 and v1, where mounted."""
    out = []
    try:
        lines = proc_cgroup.read_text(encoding="ascii").splitlines()
    except (OSError, UnicodeDecodeError):
        lines = []
    for line in lines:
        parts = line.split(":", 2)
        if len(parts) != 3:
            continue
        rel = parts[2].lstrip("/")
        if parts[0] == "0" and parts[1] == "":  # v2: the unified hierarchy
            out += [(root / rel, "memory.max", "memory.current"), (root, "memory.max", "memory.current")]
        elif "memory" in parts[1].split(","):  # v1: inside a container the mount is the group itself
            out += [(root / "memory" / rel, "memory.limit_in_bytes", "memory.usage_in_bytes"),
                    (root / "memory", "memory.limit_in_bytes", "memory.usage_in_bytes")]
    return out


def cgroup_memory_left(root: Path = CGROUP_ROOT, proc_cgroup: Path = Path("/proc/self/cgroup")) -> int | None:
    """What this process's memory cgroup leaves (limit minus usage), or None without a limit;
    ``proc_cgroup`` lists the process's groups (``/proc/self/cgroup``), ``root`` is where they are mounted."""
    for folder, limit_file, usage_file in _cgroup_dirs(root, proc_cgroup):
        limit = _read_int(folder / limit_file)
        if limit is not None and limit < UNLIMITED:
            return max(0, limit - (_read_int(folder / usage_file) or 0))
    return None


def memory_bounds() -> list[tuple[int, str]]:
    """Every bound known on this process's memory, as (bytes, what it is)."""
    bounds = [(total_memory_bytes(), "this machine has"), (address_space_left(), "the process limit RLIMIT_AS "
              "(ulimit -v) leaves"), (cgroup_memory_left(), "the memory cgroup (container or job limit) leaves")]
    return [(int(b), what) for b, what in bounds if b is not None]


def _gb(n: float) -> str:
    return f"{n / 2**30:,.1f} GB"


def check_fits(estimate_bytes: float, what: str, how: str) -> None:
    """``ValueError`` naming ``what`` when ``estimate_bytes`` exceeds the least of
    :func:`memory_bounds` (naming that bound); ``how`` says how the estimate was made."""
    bounds = memory_bounds()
    if not bounds:
        return
    least, which = min(bounds)
    if estimate_bytes > least:
        raise ValueError(f"{what} needs about {_gb(estimate_bytes)} of memory ({how}); {which} {_gb(least)}")


def env_bytes(num_envs: int, n_robots: int, n_goals: int, q: int, beams: int) -> float:
    """A lower estimate of a batched environment's memory: per robot the q lidar frames, the q
    goal frames of every goal as seen by itself and by every other robot (o_o), and the ~12
    (robots x beams) temporaries of one ray cast; float32."""
    per_robot = q * beams + q * 2 * n_goals * n_robots + 12 * beams
    return 4.0 * num_envs * n_robots * per_robot


def rollout_bytes(steps: int, num_envs: int, n_robots: int, n_goals: int, q: int, beams: int) -> float:
    """A rollout buffer's memory: every observation of ``steps`` steps, float32."""
    per_robot = q * beams + q * 2 * n_goals * n_robots + 3 + 12
    return 4.0 * steps * num_envs * n_robots * per_robot
