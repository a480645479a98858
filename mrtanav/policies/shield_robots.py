"""Where the other robots are, from robot i's own observation: its goal frames and theirs.

In the ``mrta`` task robot i observes every goal in its own polar frame (``o_e``) and every other
robot j's goal frames (``o_o``): the same goals in j's frame. Goal k is at ``g_k`` in i's frame
and at ``u_jk`` in j's, so ``g_k = x_j + R(theta_j) u_jk`` for every k: with two goals or more,
j's position ``x_j`` and heading ``theta_j`` in i's frame are a 2-D Procrustes fit (exact without
pose noise, one closed form, no search). Robot j counts as **parked** when it stands within the
goal radius of a goal and none of its goal distances changed by more than ``still`` since the
previous frame (parked robots never move again in the ``mrta`` task); the shield keeps a moving
robot's reach over the horizon on top.
"""

from __future__ import annotations

import torch

from mrtanav.policies.base import Observation


def _cartesian(frames: torch.Tensor, dist_norm: float, heading_norm: float) -> tuple[torch.Tensor, torch.Tensor]:
    """(..., 2, G) normalised goal frames (distance row, heading row) -> goal x and y (..., G)."""
    d, h = frames[..., 0, :] * dist_norm, frames[..., 1, :] * heading_norm
    return d * torch.cos(h), d * torch.sin(h)


def procrustes(gx: torch.Tensor, gy: torch.Tensor, ux: torch.Tensor, uy: torch.Tensor
               ) -> tuple[torch.Tensor, torch.Tensor]:
    """Position (x, y) (...) of the frame in which the points (gx, gy) (..., G) read (ux, uy) (..., G)
    (components kept apart: no tiny trailing dimension in the hot path)."""
    gmx, gmy, umx, umy = gx.mean(-1, keepdim=True), gy.mean(-1, keepdim=True), ux.mean(-1, keepdim=True), \
        uy.mean(-1, keepdim=True)
    gcx, gcy, ucx, ucy = gx - gmx, gy - gmy, ux - umx, uy - umy
    th = torch.atan2((ucx * gcy - ucy * gcx).sum(-1), (ucx * gcx + ucy * gcy).sum(-1))
    c, s = torch.cos(th), torch.sin(th)
    umx, umy = umx.squeeze(-1), umy.squeeze(-1)
    return gmx.squeeze(-1) - (c * umx - s * umy), gmy.squeeze(-1) - (s * umx + c * umy)


def locate(obs: Observation, dist_norm: float, heading_norm: float, goal_radius: float, still: float
           ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor] | None:
    """Centres x and y (M, N-1) of the other robots in each robot's frame and whether each is parked
    (M, N-1); None when the observation cannot locate them (no ``o_o``, fewer than two goals, one
    robot). ``still``: m of apparent motion between the last two frames that still counts as standing
    (pose noise)."""
    if "o_o" not in obs or obs["o_o"].shape[-1] < 2 or obs["o_o"].shape[-4] < 1 or obs["o_o"].numel() == 0:
        return None
    o_e, o_o = obs["o_e"], obs["o_o"]
    q = o_o.shape[-3]
    e = o_e[..., -1, :, :].reshape((-1,) + o_e.shape[-2:])  # (M, 2, G), newest frame
    o = o_o[..., max(0, q - 2):, :, :].reshape((-1,) + o_o.shape[-4:-3] + (min(q, 2),) + o_o.shape[-2:])
    gx, gy = _cartesian(e.unsqueeze(1), dist_norm, heading_norm)  # (M, 1, G)
    ux, uy = _cartesian(o[:, :, -1], dist_norm, heading_norm)  # (M, N-1, G)
    x, y = procrustes(gx, gy, ux, uy)
    dist = o[:, :, :, 0] * dist_norm  # (M, N-1, frames, G)
    moved = (dist[:, :, -1] - dist[:, :, 0]).abs().amax(-1)  # a goal distance changes by at most the motion
    return x, y, (dist[:, :, -1].amin(-1) < goal_radius) & (moved <= still)
