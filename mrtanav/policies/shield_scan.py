"""Scan handling of the action shield: lost readings, points, and robot housings by segmentation.

The segmentation is the fallback for observations that cannot locate the other robots from their
goal frames (the ``navigation`` task, fewer than two goals; :mod:`mrtanav.policies.shield_robots`):
the scan is split where neighbouring points jump apart (``gap + gap_per_m x range``), and a segment
whose bounding box diagonal is below ``robot_extent`` is taken for another robot's LDS housing.
"""

from __future__ import annotations

import torch

from mrtanav.policies.shield_tables import ShieldConfig


def fill_dropouts(scan: torch.Tensor, range_max: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Scan (M, R) with single lost readings between two returns set to the nearer neighbour, and
    which beams returned (M, R)."""
    valid = scan < range_max - 1e-4
    left, right = torch.roll(scan, 1, -1), torch.roll(scan, -1, -1)
    lost = ~valid & torch.roll(valid, 1, -1) & torch.roll(valid, -1, -1)
    return torch.where(lost, torch.minimum(left, right), scan), valid | lost


def small_segments(pts: torch.Tensor, brk: torch.Tensor, extent: float) -> torch.Tensor:
    """(M, R): the beam lies on a segment (runs between breaks ``brk`` after a beam, wrapping
    around) whose bounding-box diagonal is below ``extent``."""
    m, r = brk.shape
    seg = torch.cumsum(torch.roll(brk, 1, -1).long(), -1)  # a new segment after every break
    seg = seg - seg[:, :1]  # beam 0 in segment 0
    wraps = ~brk[:, -1:]  # the last beam joins the first: its segment is segment 0
    seg = torch.where(wraps & (seg == seg[:, -1:]), torch.zeros_like(seg), seg)
    idx = (seg + torch.arange(m, device=seg.device).unsqueeze(-1) * r).reshape(-1)
    lo = pts.new_full((m * r, 2), float("inf"))
    hi = pts.new_full((m * r, 2), float("-inf"))
    flat = pts.reshape(-1, 2)
    for d in range(2):  # x and y
        lo[:, d].scatter_reduce_(0, idx, flat[:, d], "amin")
        hi[:, d].scatter_reduce_(0, idx, flat[:, d], "amax")
    diag = (hi - lo).norm(dim=-1)[idx].view(m, r)
    return diag < extent


def housing_returns(pts: torch.Tensor, scan: torch.Tensor, valid: torch.Tensor, cfg: ShieldConfig
                    ) -> torch.Tensor:
    """(M, R): returns on a segment small enough to be another robot's housing (module doc)."""
    step = (pts - torch.roll(pts, -1, 1)).norm(dim=-1)  # to the next beam's point
    brk = (step > cfg.gap + cfg.gap_per_m * scan) | ~valid | ~torch.roll(valid, -1, -1)
    return small_segments(pts, brk, cfg.robot_extent) & valid
