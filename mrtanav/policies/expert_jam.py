"""Re-planning for the few jammed robots: a path field around the robots that no longer move.

The goal fields (:mod:`mrtanav.policies.expert_fields`) see only the static map; a parked robot
is left to local avoidance and the tangent detour, which fail when several parked robots form a
wall (a gap narrower than a robot between them, a cluster around a goal, a parked robot in an
aisle). When a robot is jammed (:class:`~mrtanav.policies.expert.Expert`, step 4), the expert
plans once more for it alone: a wavefront field to its (new) target over the free cells of the
map *with every static robot as an obstacle* (:func:`mrtanav.policies.planner.distance_fields`
over :func:`mrtanav.env.reachability.free_cells`), followed for ``hold`` periods or until its
target changes. This is the "re-plan the few robots of a jam" step of prioritized planning
(Erdmann & Lozano-Perez, Algorithmica 2, 1987: the others are fixed obstacles), restricted to
the robots that stand still. Jams are rare, so the fields are kept only for them: ``slots``
(S, H, W), one per jammed (world, robot) pair, computed together in one batched call.
"""

from __future__ import annotations

import torch

from mrtanav.env.reachability import cell_of, free_cells, grid_centres
from mrtanav.policies.expert_fields import descend
from mrtanav.policies.planner import distance_fields
from mrtanav.sim.config import ArenaConfig


class JamFields:
    """Per-jam path fields around static robots (module doc)."""

    def __init__(self, margin: float, robot_clearance: float, goal_zone: float, window: int = 4):
        self.margin, self.robot_clearance, self.window = margin, robot_clearance, window
        self.goal_zone = goal_zone
        self.fields: torch.Tensor | None = None  # (S, H, W)
        self.env = self.robot = self.goal = self.until = torch.zeros(0, dtype=torch.long)
        self.arena: ArenaConfig | None = None

    def clear(self) -> None:
        self.fields = None
        self.env = self.robot = self.goal = self.until = torch.zeros(0, dtype=torch.long)

    def prune(self, clock: int, target: torch.Tensor, fresh: torch.Tensor) -> None:
        """Drop the slots that expired, whose robot has another target (or none), or whose world
        started a new episode (``fresh`` (B,))."""
        if self.fields is None or self.env.numel() == 0:
            return
        if int(self.env.max()) >= target.shape[0]:
            self.clear()
            return
        keep = (self.until > clock) & (target[self.env, self.robot] == self.goal) & ~fresh[self.env]
        if not bool(keep.all()):
            self.fields, self.env, self.robot = self.fields[keep], self.env[keep], self.robot[keep]
            self.goal, self.until = self.goal[keep], self.until[keep]

    def add(self, arena: ArenaConfig, jammed: torch.Tensor, target: torch.Tensor, xy: torch.Tensor,
            static: torch.Tensor, goals: torch.Tensor, circles: torch.Tensor | None, boxes: torch.Tensor | None,
            until: int) -> None:
        """Plan for the robots ``jammed`` (B, N) toward ``target`` (B, N) around every static robot."""
        pick = jammed & (target >= 0)
        if not bool(pick.any()):
            return
        env, robot = pick.nonzero(as_tuple=True)
        goal = target[env, robot]
        if self.arena != arena:
            self.clear()
        self.arena = arena
        if self.env.numel():  # a robot jammed again replaces its slot
            self.prune_mask(~jammed[self.env, self.robot])
        r = torch.full_like(static[env], self.robot_clearance - self.margin, dtype=xy.dtype)
        robots = torch.cat((xy[env], (r * static[env]).unsqueeze(-1)), -1)  # (E, N, 3); r = 0: none
        robots[torch.arange(env.numel()), robot, 2] = 0.0  # not the robot itself
        parts = [robots]
        if circles is not None:
            still = (circles[env][..., 3:5].abs().sum(-1, keepdim=True) == 0)
            parts.append(circles[env][..., :3] * still)
        free = free_cells(arena, self.margin, None if boxes is None else boxes[env], torch.cat(parts, 1),
                          xy.device, env.numel())
        h, w = free.shape[1:]
        # the goal is reached within goal_radius: the cells that near it are passable, so that a goal
        # beside a parked robot is entered from its free side (the wavefront leaves the disc there)
        c = grid_centres(arena, xy.device).view(1, h * w, 2)
        g_xy = goals[env, goal]
        free = free | ((c - g_xy.unsqueeze(1)).norm(dim=-1) < self.goal_zone).view(-1, h, w)
        row, col = cell_of(arena, g_xy, (h, w))
        f = distance_fields(free, torch.stack((row, col), -1)) * ((arena.xmax - arena.xmin) / w)
        stop = torch.full_like(goal, until)
        if self.fields is None or self.fields.shape[1:] != f.shape[1:]:
            self.fields, self.env, self.robot, self.goal, self.until = f, env, robot, goal, stop
        else:
            self.fields = torch.cat((self.fields, f))
            self.env, self.robot = torch.cat((self.env, env)), torch.cat((self.robot, robot))
            self.goal, self.until = torch.cat((self.goal, goal)), torch.cat((self.until, stop))

    def prune_mask(self, keep: torch.Tensor) -> None:
        self.fields, self.env, self.robot = self.fields[keep], self.env[keep], self.robot[keep]
        self.goal, self.until = self.goal[keep], self.until[keep]

    def directions(self, xy: torch.Tensor, direction: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``direction`` (B, N, 2) with the robots that hold a slot steered along their jam field;
        also which robots those are (B, N)."""
        held = torch.zeros(xy.shape[:2], dtype=torch.bool, device=xy.device)
        if self.fields is None or self.env.numel() == 0:
            return direction, held
        p = xy[self.env, self.robot].view(-1, 1, 2)
        ks = torch.zeros(p.shape[0], 1, dtype=torch.long, device=xy.device)
        step, ok = descend(self.arena, self.fields.unsqueeze(1), p, ks, self.window)
        step, ok = step.squeeze(1), ok.squeeze(1) & (step.squeeze(1).norm(dim=-1) > 1e-6)
        unit = step / step.norm(dim=-1, keepdim=True).clamp_min(1e-9)
        out = direction.clone()
        out[self.env[ok], self.robot[ok]] = unit[ok]
        held[self.env[ok], self.robot[ok]] = True
        return out, held
