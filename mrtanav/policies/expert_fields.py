"""Geodesic distances to every goal for the expert: one wavefront field per goal, batched.

:class:`~mrtanav.policies.planner.WavefrontPlanner` keeps one field per (robot, assigned goal),
fine for a goal fixed at the start; the expert re-assigns goals during the episode, so it keeps
one field per *goal* instead (B, G, H, W) and reads every robot's distance to every goal from
them (the assignment's costs) and the descent direction toward its current target. The fields
come from the same machinery (:func:`mrtanav.policies.planner.distance_fields` over
:func:`mrtanav.env.reachability.free_cells`, 5 cm cells keeping ``margin`` from every surface)
and are recomputed only for the environments whose goals or static obstacles changed (a new
episode). In a world without static obstacles the geodesic distance is the straight-line one
and no grid is built.

A robot's distance to a goal is read as min over the cells c of a (2w+1)^2 window around it of
field(c) + |c - x| (one step of Dijkstra from the robot's exact position; it also gives a finite
value when the robot's own cell is closer to a surface than ``margin``); the direction is toward
the minimising cell of a wider window, a smoother, any-angle version of the planner's 8-neighbour
step.
"""

from __future__ import annotations

import torch

from mrtanav.env.reachability import RES, cell_of, free_cells
from mrtanav.policies.planner import distance_fields
from mrtanav.sim.config import ArenaConfig

UNREACHABLE = 1e4  # m: the distance reported where no field value is finite


_OFFSETS: dict[tuple[int, torch.device], torch.Tensor] = {}


def window_values(arena: ArenaConfig, fields: torch.Tensor, xy: torch.Tensor, ks: torch.Tensor, radius: int
                  ) -> tuple[torch.Tensor, torch.Tensor]:
    """field_k(c) + |c - xy| (B, N, K, P) for the fields ``ks`` (B, N, K) of ``fields`` (B, F, H, W)
    over the P cells c of the (2 radius + 1)^2 window around each point ``xy`` (B, N, 2), and the
    cell centres (B, N, P, 2)."""
    b, _, h, w = fields.shape
    key = (radius, xy.device)
    if key not in _OFFSETS:
        r = torch.arange(-radius, radius + 1, device=xy.device)
        _OFFSETS[key] = torch.cartesian_prod(r, r)  # (P, 2) (drow, dcol)
    off = _OFFSETS[key]
    row, col = cell_of(arena, xy, (h, w))
    rr = (row.unsqueeze(-1) + off[:, 0]).clamp(0, h - 1)  # (B, N, P)
    cc = (col.unsqueeze(-1) + off[:, 1]).clamp(0, w - 1)
    centre = torch.stack((arena.xmin + (cc + 0.5) * (arena.xmax - arena.xmin) / w,
                          arena.ymin + (rr + 0.5) * (arena.ymax - arena.ymin) / h), -1)
    step = (centre - xy.unsqueeze(2)).norm(dim=-1)  # (B, N, P)
    lin = (ks.unsqueeze(-1) * (h * w) + (rr * w + cc).unsqueeze(2))  # (B, N, K, P)
    vals = fields.reshape(b, -1).gather(1, lin.flatten(1)).view(lin.shape)
    return vals + step.unsqueeze(2), centre


def descend(arena: ArenaConfig, fields: torch.Tensor, xy: torch.Tensor, ks: torch.Tensor, radius: int
            ) -> tuple[torch.Tensor, torch.Tensor]:
    """Steps (B, N, 2) from ``xy`` toward the window cell minimising field_k(c) + |c - xy| for the
    field ``ks`` (B, N) of each point, and whether that minimum is finite (B, N)."""
    b, n = xy.shape[:2]
    vals, centre = window_values(arena, fields, xy, ks.unsqueeze(-1), radius)
    vals = vals.squeeze(2)
    best = vals.argmin(-1)  # (B, N)
    ok = torch.isfinite(vals.gather(-1, best.unsqueeze(-1))).squeeze(-1)
    step = centre.gather(2, best.view(b, n, 1, 1).expand(b, n, 1, 2)).squeeze(2) - xy
    return step, ok


class GoalFields:
    """Per-goal geodesic distance fields of B worlds (module doc)."""

    def __init__(self, margin: float, cost_window: int = 2, direction_window: int = 4):
        self.margin, self.cost_window, self.direction_window = margin, cost_window, direction_window
        self.arena: ArenaConfig | None = None
        self.fields: torch.Tensor | None = None  # (B, G, H, W) metres; inf where unreachable
        self._key: tuple[torch.Tensor, ...] | None = None

    @staticmethod
    def has_obstacles(circles: torch.Tensor | None, boxes: torch.Tensor | None) -> bool:
        """Static circles (zero velocity, r > 0) or boxes present in any world."""
        static = circles is not None and bool(((circles[..., 2] > 0) & (circles[..., 3:5].abs().sum(-1) == 0)).any())
        return static or (boxes is not None and bool((boxes[..., 2] > 0).any()))

    def update(self, goals: torch.Tensor, bounds: torch.Tensor, circles: torch.Tensor | None,
               boxes: torch.Tensor | None) -> None:
        """(Re)compute the fields of the worlds whose goals or static obstacles changed."""
        b, g = goals.shape[:2]
        if not self.has_obstacles(circles, boxes):  # straight-line distances: no grid
            self.fields, self._key = None, None
            return
        static = None
        if circles is not None:
            still = circles[..., 3:5].abs().sum(-1, keepdim=True) == 0
            static = circles[..., :3] * still
        key = (goals, static if static is not None else goals[:, :0], boxes if boxes is not None else goals[:, :0])
        x0, x1, y0, y1 = (float(v) for v in bounds[0])
        arena = ArenaConfig(xmin=x0, xmax=x1, ymin=y0, ymax=y1)
        stale = torch.ones(b, dtype=torch.bool, device=goals.device)
        if (self._key is not None and self.fields is not None and self.arena == arena
                and all(k.shape == o.shape for k, o in zip(key, self._key))):
            stale = torch.zeros_like(stale)
            for k, o in zip(key, self._key):
                stale |= (k != o).flatten(1).any(1)
        else:
            self.fields = None
        self.arena = arena
        if not stale.any():
            return
        idx = stale.nonzero().squeeze(-1)
        free = free_cells(arena, self.margin, None if boxes is None else boxes[idx],
                          None if static is None else static[idx], goals.device, idx.numel())  # (E, H, W)
        h, w = free.shape[1:]
        row, col = cell_of(arena, goals[idx], (h, w))  # (E, G)
        f = distance_fields(free.repeat_interleave(g, 0), torch.stack((row, col), -1).reshape(-1, 2)) * RES
        if self.fields is None:
            self.fields = torch.full((b, g, h, w), float("inf"), device=goals.device)
        self.fields[idx] = f.view(idx.numel(), g, h, w)
        self._key = tuple(k.clone() for k in key)

    def _window(self, xy: torch.Tensor, ks: torch.Tensor, radius: int) -> tuple[torch.Tensor, torch.Tensor]:
        return window_values(self.arena, self.fields, xy, ks, radius)

    def distances(self, xy: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
        """Geodesic distances (B, N, G) from robot positions ``xy`` (B, N, 2) to every goal."""
        straight = (xy.unsqueeze(2) - goals.unsqueeze(1)).norm(dim=-1)
        if self.fields is None:
            return straight
        b, n = xy.shape[:2]
        ks = torch.arange(goals.shape[1], device=xy.device).expand(b, n, -1)
        d = self._window(xy, ks, self.cost_window)[0].amin(-1)
        return torch.where(torch.isfinite(d), torch.maximum(d, straight), torch.full_like(d, UNREACHABLE))

    def target_distances(self, pts: torch.Tensor, goals: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        """Geodesic distances (B, N, S) from S points per robot ``pts`` (B, N, S, 2) to its goal
        ``target`` (B, N); ``UNREACHABLE`` off the free cells (straight-line without a grid)."""
        tgt = goals.gather(1, target.clamp_min(0).unsqueeze(-1).expand(-1, -1, 2))
        straight = (pts - tgt.unsqueeze(2)).norm(dim=-1)
        if self.fields is None:
            return straight
        b, n, s = pts.shape[:3]
        flat = pts.reshape(b, n * s, 2)
        ks = target.clamp_min(0).repeat_interleave(s, 1).unsqueeze(-1)  # (B, N S, 1)
        d = self._window(flat, ks, 1)[0].amin(-1).view(b, n, s)
        return torch.where(torch.isfinite(d), torch.maximum(d, straight), torch.full_like(d, UNREACHABLE))

    def directions(self, xy: torch.Tensor, goals: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        """Unit directions (B, N, 2) from ``xy`` along the shortest path to goal ``target`` (B, N)
        (straight at it without obstacles, within a few cells of it, or off every field)."""
        tgt = goals.gather(1, target.clamp_min(0).unsqueeze(-1).expand(-1, -1, 2))  # (B, N, 2)
        straight = tgt - xy
        if self.fields is None:
            return straight / straight.norm(dim=-1, keepdim=True).clamp_min(1e-9)
        step, ok = descend(self.arena, self.fields, xy, target.clamp_min(0), self.direction_window)
        use = ok & (straight.norm(dim=-1) > 3 * RES) & (step.norm(dim=-1) > 1e-6)
        d = torch.where(use.unsqueeze(-1), step, straight)
        return d / d.norm(dim=-1, keepdim=True).clamp_min(1e-9)
