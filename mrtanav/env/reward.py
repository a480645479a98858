"""Reward r = r_d + r_col + r_o + r_t, Eq. (5)-(13), with the authors' fixes (docs/fidelity.md)."""

from __future__ import annotations

import torch

from mrtanav.env.config import RewardConfig


def progress_reward(d_min: torch.Tensor, d_min_prev: torch.Tensor, reached: torch.Tensor,
                    dt: float, cfg: RewardConfig) -> torch.Tensor:
    """Progress reward r_d, Eq. (6)-(7).

    ``r_terminal`` when a goal is reached, otherwise ``-w_g * q^t`` with q^t the rate of change of
    the normalised nearest-goal distance (d / D per second), clipped to +-``r_d_clip``. The paper
    prints ``+w_g q^t``, which would reward moving away; the authors' code uses the sign here.
    """
    q = (d_min - d_min_prev) / (cfg.D * dt)
    r = -cfg.w_g * q
    if cfg.r_d_clip is not None:
        r = r.clamp(-cfg.r_d_clip, cfg.r_d_clip)
    return torch.where(reached, torch.full_like(r, cfg.r_terminal), r)


def collision_reward(collided: torch.Tensor, cfg: RewardConfig) -> torch.Tensor:
    """Collision reward r_col, Eq. (8)-(10): ``-r_terminal`` on a collision, else 0."""
    return torch.where(collided, -cfg.r_terminal, 0.0).to(torch.float32)


def other_robot_reward(poses: torch.Tensor, goals: torch.Tensor, dist: torch.Tensor,
                       cfg: RewardConfig) -> torch.Tensor:
    """Occupied-goal reward r_o, Eq. (11)-(12).

    d_oth = distance from the ego robot's nearest goal to the closest other robot (parked ones
    included); r_o = w_oth1 log10(d_oth) + w_oth2, with d_oth normalised by D (authors' code) and
    floored at ``d_oth_min`` so the log stays finite. Zero when N = 1 (no other robots).
    ``r_o_max`` (default none, as the paper) caps it; 0 keeps only the penalty part (our
    deviation for training, see docs/fidelity.md: the uncapped term pays a robot for waiting).
    """
    b, n = poses.shape[:2]
    if n < 2:
        return torch.zeros(b, n, device=poses.device, dtype=poses.dtype)
    nearest = dist.argmin(-1)  # (B, N)
    g = torch.gather(goals, 1, nearest.unsqueeze(-1).expand(b, n, 2))  # (B, N, 2) goal of robot i
    d = (g.unsqueeze(2) - poses[:, None, :, :2]).norm(dim=-1)  # (B, i, j)
    eye = torch.eye(n, dtype=torch.bool, device=poses.device)
    d_oth = d.masked_fill(eye, float("inf")).amin(-1).clamp_min(cfg.d_oth_min)
    if cfg.r_o_normalized:
        d_oth = d_oth / cfg.D
    r_o = cfg.w_oth1 * torch.log10(d_oth) + cfg.w_oth2
    return r_o if cfg.r_o_max is None else r_o.clamp_max(cfg.r_o_max)


def time_reward(t: torch.Tensor, T_max: float, cfg: RewardConfig) -> torch.Tensor:
    """Time reward r_t, Eq. (13): ``w_t t / T_max``, or ``-r_terminal`` once t >= T_max.

    ``t`` (B,) is the episode time in seconds after the step.
    """
    r = cfg.w_t * t / T_max
    return torch.where(t >= T_max - 1e-6, torch.full_like(r, -cfg.r_terminal), r)
