"""Differential-drive (unicycle) kinematics, integrated exactly over a time step."""

from __future__ import annotations

import math

import torch


def wrap_angle(a: torch.Tensor) -> torch.Tensor:
    """Wrap angles to [-pi, pi)."""
    return torch.remainder(a + math.pi, 2.0 * math.pi) - math.pi


def unicycle_step(pose: torch.Tensor, v: torch.Tensor, w: torch.Tensor, dt: float) -> torch.Tensor:
    """Exact unicycle arc: constant (v, w) for ``dt`` seconds from ``pose`` (..., 3) = (x, y, yaw).

    The chord of the arc has length ``v dt sin(a)/a`` with ``a = w dt / 2`` and points along
    ``yaw + a``; ``torch.sinc`` keeps it exact and finite as ``w -> 0`` (straight line).
    """
    half = 0.5 * w * dt
    chord = v * dt * torch.sinc(half / math.pi)
    heading = pose[..., 2] + half
    x = pose[..., 0] + chord * torch.cos(heading)
    y = pose[..., 1] + chord * torch.sin(heading)
    yaw = wrap_angle(pose[..., 2] + w * dt)
    return torch.stack((x, y, yaw), dim=-1)


def rate_limit(current: torch.Tensor, target: torch.Tensor, max_rate: float | None,
               dt: float) -> torch.Tensor:
    """First-order acceleration limit: move ``current`` toward ``target`` by at most ``max_rate*dt``."""
    if max_rate is None:
        return target
    step = max_rate * dt
    return current + (target - current).clamp(-step, step)
