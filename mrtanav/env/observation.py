"""Observation O = [o_e, o_o, o_l, o_aux] (paper Sec. 4.1.1; docs/authors-code.md 4)."""

from __future__ import annotations

import torch

from mrtanav.env.config import ObservationConfig
from mrtanav.sim.kinematics import wrap_angle


def goal_polar(poses: torch.Tensor, goals: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Distance (B, N, G) and heading (B, N, G) of every goal in every robot's polar frame.

    Heading = atan2(dy, dx) - yaw wrapped to [-pi, pi): positive when the goal is to the left.
    """
    rel = goals.unsqueeze(1) - poses[..., None, :2]  # (B, N, G, 2)
    dist = rel.norm(dim=-1)
    heading = wrap_angle(torch.atan2(rel[..., 1], rel[..., 0]) - poses[..., 2:3])
    return dist, heading


def goal_frame(dist: torch.Tensor, heading: torch.Tensor, cfg: ObservationConfig) -> torch.Tensor:
    """One normalised frame (B, N, 2, G): row 0 = d / dist_norm, row 1 = heading / heading_norm."""
    return torch.stack((dist / cfg.dist_norm, heading / cfg.heading_norm), dim=2)


def other_robots_view(goal_stack: torch.Tensor, other_idx: torch.Tensor) -> torch.Tensor:
    """o_o (B, N, N-1, q, 2, G): each other robot's own goal frames, others in index order."""
    return goal_stack[:, other_idx]


def build_observation(goal_stack: torch.Tensor, lidar_stack: torch.Tensor, t_norm: torch.Tensor,
                      prev_action: torch.Tensor, other_idx: torch.Tensor) -> dict[str, torch.Tensor]:
    """The observation dict, keys named after the paper.

    ``o_e`` (B, N, q, 2, G), ``o_o`` (B, N, N-1, q, 2, G), ``o_l`` (B, N, q, beams) and
    ``o_aux`` (B, N, 3) = [t / T_max, previous linear action, previous angular action].
    """
    b, n = prev_action.shape[:2]
    aux = torch.cat((t_norm.view(b, 1, 1).expand(b, n, 1), prev_action), dim=-1)
    return {"o_e": goal_stack, "o_o": other_robots_view(goal_stack, other_idx),
            "o_l": lidar_stack, "o_aux": aux}
