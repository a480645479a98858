"""Is every start and goal of a layout reachable? A batched flood fill on an occupancy grid.

A random clutter layout can wall a goal in, or cut the arena in two. :func:`reachable` rasterises
each environment's free space for the robot's centre on a grid of ``RES`` metres: a cell is free
when its centre keeps ``margin`` from the fence, every box and every circle (``margin``: the
robot's body radius, a little less to forgive the grid). It then labels the 8-connected regions
of free cells (``scipy.ndimage.label``, one call for every environment: the structure connects no
two environments) and reports, per environment, whether every start and every goal cell lies in
robot 0's start's region. This is the fixpoint of growing that region by 3 x 3 dilations masked
by the free cells (what this module did first, one ``max_pool2d`` pass per cell of path length:
about 90 passes a layout on ``clutter-4``, a third of a classical baseline's evaluation time);
``tests/env/test_reachability.py`` checks the two agree. Moving obstacles are not part of the
check (they move away).
"""

from __future__ import annotations

import math

import numpy as np
import torch
from scipy import ndimage

from mrtanav.sim.config import ArenaConfig
from mrtanav.sim.geometry import box_distance, circle_distance

RES = 0.05  # m per grid cell
SLACK = 0.9  # the free-space margin is this fraction of the body radius (grid cells are coarse)
# 8-connected within an environment's grid, nothing across environments (axis 0)
_STRUCTURE = np.zeros((3, 3, 3), dtype=bool)
_STRUCTURE[1] = True


def grid_centres(arena: ArenaConfig, device: torch.device) -> torch.Tensor:
    """(H, W, 2) cell centres covering the arena's free inner square."""
    nx = max(1, math.ceil((arena.xmax - arena.xmin) / RES))
    ny = max(1, math.ceil((arena.ymax - arena.ymin) / RES))
    xs = arena.xmin + (torch.arange(nx, device=device) + 0.5) * (arena.xmax - arena.xmin) / nx
    ys = arena.ymin + (torch.arange(ny, device=device) + 0.5) * (arena.ymax - arena.ymin) / ny
    gy, gx = torch.meshgrid(ys, xs, indexing="ij")
    return torch.stack((gx, gy), -1)


def free_cells(arena: ArenaConfig, margin: float, boxes: torch.Tensor | None, circles: torch.Tensor | None,
               device: torch.device, n_envs: int) -> torch.Tensor:
    """(E, H, W) bool: cells whose centre keeps ``margin`` from the fence and every obstacle;
    ``boxes`` (E or 1, Mb, 4), ``circles`` (E or 1, Mc, 3) (radius 0: no circle)."""
    c = grid_centres(arena, device)  # (H, W, 2)
    h, w = c.shape[:2]
    d = torch.minimum(torch.minimum(c[..., 0] - arena.xmin, arena.xmax - c[..., 0]),
                      torch.minimum(c[..., 1] - arena.ymin, arena.ymax - c[..., 1])).expand(n_envs, h, w)
    pts = c.reshape(1, h * w, 2)
    if boxes is not None and boxes.shape[1] > 0:
        db = box_distance(pts, boxes.unsqueeze(1)).amin(-1).reshape(-1, h, w)
        d = torch.minimum(d, db)
    if circles is not None and circles.shape[1] > 0:
        dc = circle_distance(pts, circles.unsqueeze(1))  # (E, HW, Mc)
        dc = dc.masked_fill((circles[..., 2] <= 0).unsqueeze(1), float("inf")).amin(-1).reshape(-1, h, w)
        d = torch.minimum(d, dc)
    return d >= margin


def cell_of(arena: ArenaConfig, xy: torch.Tensor, shape: tuple[int, int]) -> tuple[torch.Tensor, torch.Tensor]:
    """(row, col) of the grid cell of ``shape`` (H, W) over the arena that holds each point ``xy``
    (..., 2); points outside go to the nearest border cell."""
    h, w = shape
    col = ((xy[..., 0] - arena.xmin) / (arena.xmax - arena.xmin) * w).long().clamp(0, w - 1)
    row = ((xy[..., 1] - arena.ymin) / (arena.ymax - arena.ymin) * h).long().clamp(0, h - 1)
    return row, col


def reachable(arena: ArenaConfig, body_radius: float, starts: torch.Tensor, goals: torch.Tensor,
              boxes: torch.Tensor | None = None, circles: torch.Tensor | None = None) -> torch.Tensor:
    """(E,) bool: every start (E, N, 2) and goal (E, G, 2) lies in the free region reached from
    start 0, given obstacles ``boxes`` (E or 1, Mb, 4) and ``circles`` (E or 1, Mc, 3)."""
    e = starts.shape[0]
    free = free_cells(arena, SLACK * body_radius, boxes, circles, starts.device, e)
    h, w = free.shape[1:]
    pts = torch.cat((starts[..., :2], goals), 1)  # (E, P, 2)
    row, col = cell_of(arena, pts, (h, w))
    labels, _ = ndimage.label(free.cpu().numpy(), structure=_STRUCTURE)  # (E, H, W); 0: not free
    lab = torch.from_numpy(labels).to(starts.device)
    env = torch.arange(e, device=starts.device).unsqueeze(1).expand_as(row)
    at = lab[env, row, col]  # (E, P) region of each start and goal cell
    return ((at == at[:, :1]) & (at[:, :1] > 0)).all(-1)
