"""A grid path planner for the classical baselines' preferred velocity, in worlds with obstacles.

ORCA steers toward a preferred velocity; straight at the goal, it waits forever behind a box that
stands between robot and goal. As a ROS navigation stack pairs a global planner with its local
controller, :class:`WavefrontPlanner` gives each robot the direction of the shortest grid path to
its goal. For every (environment, robot) it computes a distance field over the free cells of the
layout (``mrtanav.env.reachability``, 5 cm cells, a margin of ``margin`` m from every surface): a
wavefront from the goal cell, relaxed over the 8 neighbours of each cell (cost 1 or sqrt 2 cells)
until nothing changes, batched over all fields. The preferred direction at a robot is toward the
lowest of its 8 neighbouring cells. Fields are recomputed only for the robots whose goal or
obstacles changed since the last call (a new episode).
"""

from __future__ import annotations

import functools
import math

import torch

from mrtanav.env.reachability import RES, cell_of, free_cells
from mrtanav.sim.config import ArenaConfig

_SHIFTS = [(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if (dy, dx) != (0, 0)]


def _shift(t: torch.Tensor, dy: int, dx: int, fill: float) -> torch.Tensor:
    """t (E, H, W) moved so that out[y, x] = t[y + dy, x + dx] (``fill`` outside)."""
    out = torch.full_like(t, fill)
    h, w = t.shape[1:]
    ys, yd = (slice(dy, h), slice(0, h - dy)) if dy >= 0 else (slice(0, h + dy), slice(-dy, h))
    xs, xd = (slice(dx, w), slice(0, w - dx)) if dx >= 0 else (slice(0, w + dx), slice(-dx, w))
    out[:, yd, xd] = t[:, ys, xs]
    return out


def relax_reference(free: torch.Tensor, goal_rc: torch.Tensor) -> torch.Tensor:
    """:func:`distance_fields` as first written: the 8 shifted copies of every field per sweep,
    until no field changes (the oracle of ``tests/policies/test_planner_fields.py``)."""
    e = free.shape[0]
    inf = float("inf")
    dist = torch.full(free.shape, inf, device=free.device)
    rows = torch.arange(e, device=free.device)
    dist[rows, goal_rc[:, 0], goal_rc[:, 1]] = 0.0
    passable = free.clone()
    passable[rows, goal_rc[:, 0], goal_rc[:, 1]] = True
    for _ in range(free.shape[1] * free.shape[2]):
        best = dist
        for dy, dx in _SHIFTS:
            best = torch.minimum(best, _shift(dist, dy, dx, inf) + (math.sqrt(2) if dy and dx else 1.0))
        best = torch.where(passable, best, torch.full_like(best, inf))
        if torch.equal(best, dist):
            break
        dist = best
    return dist


def distance_fields(free: torch.Tensor, goal_rc: torch.Tensor) -> torch.Tensor:
    """(E, H, W) path lengths in cells to each field's goal cell ``goal_rc`` (E, 2) over ``free``
    (E, H, W) cells (8-connected; inf where unreachable; the goal cell counts as free).

    The same sweeps as :func:`relax_reference`, bit for bit, with less work: each field is kept
    negated and flattened with a border of blocked cells (row stride W + 2), so the 8 neighbours
    of every cell are 8 offset slices of one array (no copies), and a sweep is
    -d <- max(-d, max_orth(-d) - 1, max_diag(-d) - sqrt 2) on the passable cells (max of the
    negation, the same rounding as the min of the sums). A field leaves the sweeps once a sweep
    leaves it unchanged (then it is at its fixpoint, which is unique), so the cost is the sum of
    the fields' own path lengths, not the longest one times the number of fields."""
    e, h, w = free.shape
    inf = float("inf")
    stride = w + 2
    rows = torch.arange(e, device=free.device)
    goal = (goal_rc[:, 0] + 1) * stride + goal_rc[:, 1] + 1  # flat index of each goal cell
    passable = torch.nn.functional.pad(free, (1, 1, 1, 1), value=False).reshape(e, -1)
    passable[rows, goal] = True
    neg = torch.full(passable.shape, -inf, device=free.device)
    neg[rows, goal] = 0.0
    lo, hi = stride + 1, passable.shape[1] - stride - 1  # the span that holds every inner cell
    orth_off, diag_off = (-1, 1, -stride, stride), (-stride - 1, -stride + 1, stride - 1, stride + 1)
    blocked = torch.full((1,), -inf, device=free.device)
    live, cur, pas = rows, neg.clone(), passable[:, lo:hi]
    for _ in range(h * w):
        orth = functools.reduce(torch.maximum, (cur[:, lo + o:hi + o] for o in orth_off))
        diag = functools.reduce(torch.maximum, (cur[:, lo + o:hi + o] for o in diag_off))
        best = torch.where(pas, torch.maximum(cur[:, lo:hi], torch.maximum(orth - 1.0, diag - math.sqrt(2))), blocked)
        same = (best == cur[:, lo:hi]).all(1)
        cur[:, lo:hi] = best
        if bool(same.any()):
            neg[live[same]] = cur[same]
            keep = ~same
            live, cur, pas = live[keep], cur[keep], pas[keep]
            if live.numel() == 0:
                break
    return -neg.view(e, h + 2, w + 2)[:, 1:-1, 1:-1]


class WavefrontPlanner:
    """Preferred directions (B, N, 2) toward each robot's goal along the shortest grid path."""

    def __init__(self, arena: ArenaConfig, margin: float):
        self.arena, self.margin = arena, margin
        self._key: tuple[torch.Tensor, torch.Tensor | None, torch.Tensor | None] | None = None
        self._fields: torch.Tensor | None = None  # (B, N, H, W)

    def _update(self, goal: torch.Tensor, circles: torch.Tensor | None, boxes: torch.Tensor | None) -> None:
        b, n = goal.shape[:2]
        stale = torch.ones(b, dtype=torch.bool, device=goal.device)
        if self._key is not None and self._fields is not None and self._fields.shape[:2] == (b, n):
            g0, c0, b0 = self._key
            stale = (g0 != goal).flatten(1).any(1)
            for new, old in ((circles, c0), (boxes, b0)):
                if new is not None and old is not None and new.shape == old.shape:
                    stale |= (new != old).flatten(1).any(1)
        if not stale.any():
            return
        idx = stale.nonzero().squeeze(-1)
        c = None if circles is None else circles[idx][..., :3]
        bx = None if boxes is None else boxes[idx]
        free = free_cells(self.arena, self.margin, bx, c, goal.device, idx.numel())  # (E, H, W)
        h, w = free.shape[1:]
        row, col = cell_of(self.arena, goal[idx], (h, w))  # (E, N)
        fields = distance_fields(free.repeat_interleave(n, 0), torch.stack((row, col), -1).reshape(-1, 2))
        if self._fields is None or self._fields.shape[:2] != (b, n):
            self._fields = torch.full((b, n, h, w), float("inf"), device=goal.device)
        self._fields[idx] = fields.view(idx.numel(), n, h, w)
        self._key = (goal.clone(), None if circles is None else circles.clone(),
                     None if boxes is None else boxes.clone())

    def directions(self, xy: torch.Tensor, goal: torch.Tensor, circles: torch.Tensor | None,
                   boxes: torch.Tensor | None) -> torch.Tensor:
        """Unit directions (B, N, 2) from positions ``xy`` (B, N, 2) toward the lowest neighbouring
        cell of each robot's field; straight at the goal where the field has no finite neighbour."""
        self._update(goal, circles, boxes)
        f = self._fields
        b, n, h, w = f.shape
        row, col = cell_of(self.arena, xy, (h, w))
        best = torch.full((b, n), float("inf"), device=xy.device)
        step = torch.zeros(b, n, 2, device=xy.device)
        bi = torch.arange(b, device=xy.device).view(b, 1)
        ni = torch.arange(n, device=xy.device).view(1, n)
        for dy, dx in _SHIFTS:  # the 8 neighbours of the robot's cell
            r, c = (row + dy).clamp(0, h - 1), (col + dx).clamp(0, w - 1)
            v = f[bi, ni, r, c]
            better = v < best
            best = torch.where(better, v, best)
            a = self.arena
            centre = torch.stack((a.xmin + (c + 0.5) * (a.xmax - a.xmin) / w,
                                  a.ymin + (r + 0.5) * (a.ymax - a.ymin) / h), -1)
            step = torch.where(better.unsqueeze(-1), centre - xy, step)
        straight = goal - xy
        use = torch.isfinite(best) & (straight.norm(dim=-1) > 3 * RES)
        d = torch.where(use.unsqueeze(-1), step, straight)
        return d / d.norm(dim=-1, keepdim=True).clamp_min(1e-9)
