"""Refuse, before allocating, sizes that cannot fit in this machine's memory (with the estimate)."""

from __future__ import annotations

import os


def total_memory_bytes() -> int | None:
    """Physical memory of this machine (None where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not on Linux / macOS
        return None


def _gb(n: float) -> str:
    return f"{n / 2**30:,.1f} GB"


def check_fits(estimate_bytes: float, what: str, how: str) -> None:
    """``ValueError`` naming ``what`` when ``estimate_bytes`` exceeds the machine's memory;
    ``how`` says how the estimate was made."""
    total = total_memory_bytes()
    if total is not None and estimate_bytes > total:
        raise ValueError(f"{what} needs about {_gb(estimate_bytes)} of memory ({how}); this machine has "
                         f"{_gb(total)}")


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
