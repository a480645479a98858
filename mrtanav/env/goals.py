"""Goal schedule and start poses (paper Sec. 5.1; docs/authors-code.md 1.4, 2.1-2.3).

All draws are batched over the environments that need them and use the env's generator.
"""

from __future__ import annotations

import math

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.sim.geometry import box_distance, circle_distance
from mrtanav.utils.config import ConfigError
from mrtanav.utils.state import load_tensors

_TRIES = 256  # candidates per point and environment
_ROUNDS = 100
_PARK_TRIES = 32  # directions (and shrinking offsets) tried per start-parked robot


def _free_box(cfg: ScenarioConfig, clearance: float) -> tuple[float, float, float, float]:
    a = cfg.geometry.arena
    return a.xmin + clearance, a.xmax - clearance, a.ymin + clearance, a.ymax - clearance


def _static_clear(cfg: ScenarioConfig, xy: torch.Tensor, clearance: float) -> torch.Tensor:
    """True where points (..., 2) keep ``clearance`` from the configured boxes and circles."""
    ok = torch.ones(xy.shape[:-1], dtype=torch.bool, device=xy.device)
    if cfg.geometry.boxes:
        ok &= (box_distance(xy, xy.new_tensor(cfg.geometry.boxes)) >= clearance).all(-1)
    if cfg.geometry.circles:
        ok &= (circle_distance(xy, xy.new_tensor(cfg.geometry.circles)) >= clearance).all(-1)
    return ok


def sample_points(cfg: ScenarioConfig, n_envs: int, n_points: int, clearance: float,
                  min_sep: float, generator: torch.Generator, device: torch.device,
                  avoid: torch.Tensor | None = None, avoid_dist: float = 0.0,
                  avoid_circles: torch.Tensor | None = None, edge_bias: float = 0.0,
                  avoid_boxes: torch.Tensor | None = None, avoid_clearance: float | None = None) -> torch.Tensor:
    """Place ``n_points`` points per environment, ``min_sep`` apart, ``clearance`` from the walls
    and static shapes, ``avoid_dist`` from points ``avoid`` (E, A, 2) and ``clearance`` from the
    surfaces of circles ``avoid_circles`` (E, C, 3) and boxes ``avoid_boxes`` (E, M, 4) (or
    ``avoid_clearance`` from those, when given: the random obstacles' own clearance).

    Random sequential placement, batched over environments: point p draws ``_TRIES`` candidates
    per environment and keeps the first valid one; an environment where no candidate fits starts
    over (up to ``_ROUNDS`` times). With ``edge_bias`` > 0 that fraction of the candidates has
    both coordinates warped toward the box edges (u -> 0.5 + 0.5 sign(2u - 1) |2u - 1|^0.3), so
    goals by the walls and in the corners are drawn far more often than uniformly.
    """
    x0, x1, y0, y1 = _free_box(cfg, clearance)
    gap = clearance if avoid_clearance is None else avoid_clearance
    if x0 >= x1 or y0 >= y1:
        raise ConfigError(f"clearance {clearance} leaves no free space in the arena")
    lo = torch.tensor([x0, y0], device=device)
    span = torch.tensor([x1 - x0, y1 - y0], device=device)
    out = torch.zeros(n_envs, n_points, 2, device=device)
    todo = torch.arange(n_envs, device=device)
    for _ in range(_ROUNDS):
        e = todo.numel()
        if e == 0:
            return out
        placed = torch.zeros(e, 0, 2, device=device)
        ok_env = torch.ones(e, dtype=torch.bool, device=device)
        for _p in range(n_points):  # loop over the few points of a layout, batched over envs
            u = torch.rand(e, _TRIES, 2, generator=generator, device=device)
            if edge_bias > 0:
                c = 2 * u - 1
                warped = 0.5 + 0.5 * torch.sign(c) * c.abs().pow(0.3)
                pick = torch.rand(e, _TRIES, 1, generator=generator, device=device) < edge_bias
                u = torch.where(pick, warped, u)
            cand = lo + span * u
            ok = _static_clear(cfg, cand, clearance)
            if placed.shape[1] > 0:
                ok &= ((cand.unsqueeze(2) - placed.unsqueeze(1)).norm(dim=-1) >= min_sep).all(-1)
            if avoid is not None and avoid.shape[1] > 0:
                ok &= ((cand.unsqueeze(2) - avoid[todo].unsqueeze(1)).norm(dim=-1) >= avoid_dist).all(-1)
            if avoid_circles is not None and avoid_circles.shape[1] > 0:
                ok &= (circle_distance(cand, avoid_circles[todo].unsqueeze(1)) >= gap).all(-1)
            if avoid_boxes is not None and avoid_boxes.shape[1] > 0:
                ok &= (box_distance(cand, avoid_boxes[todo].unsqueeze(1)) >= gap).all(-1)
            ok_env &= ok.any(-1)
            first = ok.float().argmax(-1)
            placed = torch.cat((placed, cand[torch.arange(e, device=device), first].unsqueeze(1)), 1)
        out[todo[ok_env]] = placed[ok_env]
        todo = todo[~ok_env]
    raise ConfigError(f"could not place {n_points} points with separation {min_sep} and clearance "
                      f"{clearance} in {_ROUNDS} attempts; relax the scenario's spacing")


class GoalSchedule:
    """Draws goals (and, for random scenarios, starts and obstacles) per environment.

    Rule (Sec. 5.1, docs/authors-code.md 2.3): before an episode, new goals are drawn if the previous
    episode ended with every robot on a unique goal, or if ``E_g`` episodes have been played with
    the current goals. ``combo`` (B,) records the table row in use (-1 for other modes).
    """

    def __init__(self, cfg: ScenarioConfig, n_envs: int, device: torch.device):
        self.cfg, self.B, self.device = cfg, n_envs, device
        g = cfg.goals
        self.combo = torch.full((n_envs,), -1, dtype=torch.long, device=device)
        self.episodes_with_goals = torch.zeros(n_envs, dtype=torch.long, device=device)
        self.goals = torch.zeros(n_envs, cfg.G, 2, device=device)  # (B, G, 2)
        if g.mode == "table":
            # table[c, k] = position of goal k in combo c
            cand = [torch.tensor(c, dtype=torch.float32, device=device) for c in g.candidates]
            combos = torch.tensor(g.combos, dtype=torch.long, device=device)
            self.table = torch.stack([cand[k][combos[:, k]] for k in range(cfg.G)], 1)
        n_obs = cfg.obstacles.count
        self.obstacles = torch.zeros(n_envs, n_obs, 3, device=device)
        self.boxes = torch.zeros(n_envs, cfg.obstacles.boxes, 4, device=device)  # random boxes (cx, cy, hx, hy)
        s = cfg.starts
        self.fixed_starts = (torch.tensor(s.poses, dtype=torch.float32, device=device)
                             if s.mode == "fixed" else None)
        # starts.parked: the goal each robot starts parked on (-1: it starts to drive), per the last draw
        self.start_parked = torch.full((n_envs, cfg.n_robots), -1, dtype=torch.long, device=device)
        # where the moving obstacles start each episode (random starts keep clear of them)
        mv = cfg.geometry.movers
        self.mover_start = torch.tensor([[*(m.position if m.mode == "bounce" else m.waypoints[0]), m.radius]
                                         for m in mv], dtype=torch.float32, device=device).reshape(1, -1, 3)

    def draw_goals(self, mask: torch.Tensor, generator: torch.Generator,
                   starts: torch.Tensor | None) -> None:
        """Draw new goals (and random obstacles) for environments ``mask`` (B,)."""
        idx = mask.nonzero().squeeze(-1)
        if idx.numel() == 0:
            return
        cfg, g, n = self.cfg, self.cfg.goals, self.cfg.G
        o = cfg.obstacles
        if o.count > 0:
            centres = sample_points(cfg, idx.numel(), o.count, o.radius_max + 0.05, 2 * o.radius_max + o.separation,
                                    generator, self.device)
            radii = o.radius_min + (o.radius_max - o.radius_min) * torch.rand(
                idx.numel(), o.count, 1, generator=generator, device=self.device)
            self.obstacles[idx] = torch.cat((centres, radii), -1)
        if o.boxes > 0:  # centres apart from each other and from the cylinders; half sides uniform
            reach = math.sqrt(2) * o.box_half_max
            centres = sample_points(cfg, idx.numel(), o.boxes, reach + 0.05, 2 * reach + o.separation, generator,
                                    self.device, avoid_circles=self.obstacles[idx] if o.count else None)
            half = o.box_half_min + (o.box_half_max - o.box_half_min) * torch.rand(
                idx.numel(), o.boxes, 2, generator=generator, device=self.device)
            self.boxes[idx] = torch.cat((centres, half), -1)
        if g.mode == "table":
            c = torch.randint(0, self.table.shape[0], (idx.numel(),), generator=generator, device=self.device)
            self.combo[idx] = c
            self.goals[idx] = self.table[c]
        elif g.mode == "fixed":
            self.goals[idx] = torch.tensor(g.positions, dtype=torch.float32, device=self.device)
        else:
            avoid = None if starts is None or cfg.starts.mode == "random" else starts[idx, :, :2]
            self.goals[idx] = sample_points(
                cfg, idx.numel(), n, g.wall_clearance, g.min_separation, generator, self.device,
                avoid=avoid, avoid_dist=g.min_start_distance,
                avoid_circles=self.obstacles[idx] if cfg.obstacles.count else None, edge_bias=g.edge_bias,
                avoid_boxes=self.boxes[idx] if cfg.obstacles.boxes else None, avoid_clearance=o.clearance)
        self.episodes_with_goals[idx] = 0

    def draw_starts(self, mask: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """Start poses (B, N, 3) for environments ``mask`` (rows of other envs are zeros)."""
        out = torch.zeros(self.B, self.cfg.n_robots, 3, device=self.device)
        idx = mask.nonzero().squeeze(-1)
        if idx.numel() == 0:
            return out
        if self.fixed_starts is not None:
            out[idx] = self.fixed_starts
            return out
        s, g, n, k = self.cfg.starts, self.cfg.goals, self.cfg.n_robots, self.cfg.starts.parked
        circles = self.obstacles[idx] if self.cfg.obstacles.count else None
        if self.mover_start.shape[1] > 0:
            movers = self.mover_start.expand(idx.numel(), -1, 3)
            circles = movers if circles is None else torch.cat((circles, movers), 1)
        avoid, avoid_dist = self.goals[idx], g.min_start_distance
        if k:
            goal_of, parked_xy = self._parked_places(idx, generator)
            avoid, avoid_dist = torch.cat((avoid, parked_xy), 1), max(avoid_dist, s.min_separation)
        xy = sample_points(self.cfg, idx.numel(), n - k, s.wall_clearance, s.min_separation,
                           generator, self.device, avoid=avoid, avoid_dist=avoid_dist,
                           avoid_circles=circles,
                           avoid_boxes=self.boxes[idx] if self.cfg.obstacles.boxes else None,
                           avoid_clearance=self.cfg.obstacles.clearance)
        yaw = (torch.rand(idx.numel(), n, 1, generator=generator, device=self.device) * 2 - 1) * torch.pi
        if k:  # robots are exchangeable: a random k of them take the parked places
            slot = torch.rand(idx.numel(), n, generator=generator, device=self.device).argsort(-1).argsort(-1)
            xy = torch.cat((parked_xy, xy), 1).gather(1, slot.unsqueeze(-1).expand(-1, -1, 2))
            parked = torch.cat((goal_of, goal_of.new_full((idx.numel(), n - k), -1)), 1)
            self.start_parked[idx] = parked.gather(1, slot)
        out[idx] = torch.cat((xy, yaw), -1)
        return out

    def _parked_places(self, idx: torch.Tensor, generator: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """``starts.parked`` goals per environment ``idx`` (E, k) and where their robots stand (E, k, 2):
        ``parked_offset`` from the goal's centre in a random direction, keeping ``wall_factor R``
        (Eq. 8) from the walls and the scenario's fixed boxes and circles and more than ``robot_factor
        R`` (Eq. 9) from the robots parked before it; where no direction fits, nearer the centre (tries
        shrink the offset to 0). Random obstacles and movers are not checked: the goal keeps
        ``obstacles.clearance`` from them, and a parked robot is never scored for a collision."""
        cfg, e, k = self.cfg, idx.numel(), self.cfg.starts.parked
        t = cfg.task
        goal_of = torch.rand(e, cfg.G, generator=generator, device=self.device).argsort(-1)[:, :k]
        centre = self.goals[idx].gather(1, goal_of.unsqueeze(-1).expand(-1, -1, 2))
        frac = torch.linspace(1.0, 0.0, _PARK_TRIES, device=self.device).view(1, -1, 1)
        x0, x1, y0, y1 = _free_box(cfg, t.wall_factor * t.R)
        rows = torch.arange(e, device=self.device)
        places = torch.zeros(e, 0, 2, device=self.device)
        for j in range(k):  # the few parked robots of a layout, batched over environments
            a = torch.rand(e, _PARK_TRIES, generator=generator, device=self.device) * 2 * math.pi
            cand = centre[:, j:j + 1] + cfg.starts.parked_offset * frac * torch.stack((a.cos(), a.sin()), -1)
            ok = (_static_clear(cfg, cand, t.wall_factor * t.R) & (cand[..., 0] >= x0) & (cand[..., 0] <= x1)
                  & (cand[..., 1] >= y0) & (cand[..., 1] <= y1))
            if j:
                ok &= ((cand.unsqueeze(2) - places.unsqueeze(1)).norm(dim=-1) > t.robot_factor * t.R).all(-1)
            ok[:, -1] = True  # the centre itself, when nothing else fits
            places = torch.cat((places, cand[rows, ok.float().argmax(-1)].unsqueeze(1)), 1)
        return goal_of, places

    STATE = ("combo", "episodes_with_goals", "goals", "obstacles")

    def _state_names(self) -> tuple[str, ...]:
        return self.STATE + (("boxes",) if self.cfg.obstacles.boxes else ())

    def state_dict(self) -> dict[str, torch.Tensor]:
        """The schedule's dynamic state (copies): current goals, table rows, repeat counts, obstacles."""
        return {k: getattr(self, k).clone() for k in self._state_names()}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        load_tensors(self, "schedule", self._state_names(), state)

    def end_episodes(self, mask: torch.Tensor, all_unique: torch.Tensor) -> torch.Tensor:
        """Count finished episodes ``mask`` (B,); return which envs need new goals (Sec. 5.1 rule)."""
        self.episodes_with_goals = self.episodes_with_goals + mask.long()
        return mask & (all_unique | (self.episodes_with_goals >= self.cfg.goals.E_g))
