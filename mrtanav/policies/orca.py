"""ORCA collision avoidance for differential-drive robots (the classical baselines' controller).

Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin & Manocha, ISRR 2009): every robot
builds, for each neighbour, a half-plane of permitted velocities (taking half of the avoidance when
the neighbour moves too, all of it when the neighbour is parked), and drives with the permitted
velocity closest to its preferred one. The arena walls add half-planes that keep the robot at
least its radius away within ``time_horizon_obst``.

Differential drive, by the effective-centre construction of Snape, van den Berg, Guy & Manocha
(IROS 2010): the point E a distance ``D`` ahead of the wheel axle moves with
u = v h + D w h_perp (h the heading), so E is fully controllable. ORCA runs on E with radius
R + D + ``margin``. Instead of solving ORCA's linear program over the velocity disc and then
approximating the diff-drive command, the velocity is chosen among a grid of (v, w) commands that
the robot can execute (v in [0, v_max], w in [-w_max, w_max]): the first with no violated
half-plane, closest to the preferred velocity; when none is permitted, the one with the smallest
largest violation (as ORCA's fallback program does). This is "ORCA on an effective centre with a
sampled trackable velocity set", not NH-ORCA (Alonso-Mora et al.).

It uses **privileged information**: the true positions, headings and velocities of the other
robots, the arena bounds and every obstacle (the ``s_*`` keys of the navigation environment),
where the learned methods see only their lidar. With more than ``max_neighbors`` other robots,
only the nearest ones (by effective-centre distance) add half-planes, as RVO2 does with its
``maxNeighbors``.

Obstacles (``docs/worlds.md``):

* static cylinders and boxes give **obstacle lines**, like the walls: the half-plane that keeps
  the effective centre ``r_eff`` away from the obstacle's nearest point within
  ``time_horizon_obst``, s + tau (v . n) >= r_eff, with s the distance to that point and n the unit
  normal from it. RVO2 builds the velocity obstacle of each polygon edge with its legs; this
  linearises it at the nearest point, recomputed every control period (a deviation, once more in
  ``docs/fidelity.md``);
* moving cylinders are non-cooperative agents: the ORCA half-plane of a disc with the mover's
  true velocity, with the robot taking all of the avoidance (the mover does not react);
* with static obstacles, the preferred velocity follows the shortest grid path to the goal
  (:class:`~mrtanav.policies.planner.WavefrontPlanner`) instead of the straight line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import PolicyOutput
from mrtanav.policies.planner import WavefrontPlanner
from mrtanav.sim.config import ArenaConfig
from mrtanav.sim.geometry import box_distance
from mrtanav.utils.config import spec


@dataclass(frozen=True)
class ORCAConfig:
    """Effective centre, horizons and the candidate (v, w) grid."""

    D: float = spec(0.05, range=(1e-3, 1.0), doc="m: effective centre ahead of the axle")
    radius: float = spec(0.2, range=(0.0, 2.0), doc="m: robot radius R")
    margin: float = spec(0.04, range=(0.0, 1.0), doc="m: added to R + D")
    time_horizon: float = spec(2.0, range=(0.01, 100.0), doc="s: tau for other robots")
    time_horizon_obst: float = spec(0.6, range=(0.01, 100.0), doc="s: tau for the walls")
    slow_radius: float = spec(0.3, range=(0.0, 10.0), doc="m: preferred speed ramps down within this of the goal")
    n_v: int = spec(11, range=(2, 201), doc="linear speeds in the candidate grid")
    n_w: int = spec(25, range=(3, 401), doc="angular speeds in the candidate grid (odd: includes 0)")
    k_w: float = spec(2.0, range=(0.0, 100.0), doc="1/s: preferred w = k_w * heading error to the goal")
    w_weight: float = spec(0.01, range=(0.0, 100.0), doc="(m/rad)^2: weight of (w - preferred w)^2 in the choice")
    keep_right: float = spec(0.35, range=(0.0, 1.5), doc="rad: v_pref turned right while not permitted")
    max_neighbors: int = spec(10, range=(1, 1024), doc="nearest other robots that constrain a robot (RVO2's "
                                                       "maxNeighbors; all of them while N - 1 <= this)")
    planner: bool = spec(True, doc="with static obstacles: the preferred velocity follows the shortest grid path "
                                   "to the goal (mrtanav.policies.planner), not the straight line")
    planner_margin: float = spec(0.35, range=(0.0, 1.0),
                                 doc="m: the planner's clearance from every surface (above the effective radius "
                                     "R + D + margin, so that its path is one ORCA permits)")


def det(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def orca_half_planes(p_rel: torch.Tensor, v_rel: torch.Tensor, r: float, tau: float, dt: float
                     ) -> tuple[torch.Tensor, torch.Tensor]:
    """ORCA's smallest change ``u`` of the relative velocity that leaves the velocity obstacle,
    and the direction of the half-plane boundary (van den Berg et al. 2011, Sec. 5.2).

    ``p_rel`` = p_j - p_i and ``v_rel`` = v_i - v_j (..., 2); combined radius ``r``. Permitted
    velocities v satisfy det(direction, (v_i + resp u) - v) <= 0 (the boundary passes through
    v_i + resp u; the left side of ``direction`` is permitted). When the discs already overlap,
    the cut-off uses the step ``dt`` instead of ``tau``.
    """
    dist_sq = (p_rel * p_rel).sum(-1)
    overlap = dist_sq <= r * r
    w = v_rel - p_rel / tau
    w_len = w.norm(dim=-1).clamp_min(1e-9)
    dot1 = (w * p_rel).sum(-1)
    cutoff = (dot1 < 0) & (dot1 * dot1 > r * r * w_len * w_len)
    unit_w = w / w_len.unsqueeze(-1)
    u_cut = (r / tau - w_len).unsqueeze(-1) * unit_w
    dir_cut = torch.stack((unit_w[..., 1], -unit_w[..., 0]), -1)
    leg = (dist_sq - r * r).clamp_min(0).sqrt()
    px, py = p_rel[..., 0], p_rel[..., 1]
    ds = dist_sq.clamp_min(1e-12)
    left = det(p_rel, w) > 0
    dir_left = torch.stack((px * leg - py * r, px * r + py * leg), -1) / ds.unsqueeze(-1)
    dir_right = -torch.stack((px * leg + py * r, -px * r + py * leg), -1) / ds.unsqueeze(-1)
    dir_leg = torch.where(left.unsqueeze(-1), dir_left, dir_right)
    u_leg = (v_rel * dir_leg).sum(-1, keepdim=True) * dir_leg - v_rel
    # discs overlap: leave within one step
    w_c = v_rel - p_rel / dt
    w_c_len = w_c.norm(dim=-1).clamp_min(1e-9)
    unit_c = w_c / w_c_len.unsqueeze(-1)
    u_col = (r / dt - w_c_len).unsqueeze(-1) * unit_c
    dir_col = torch.stack((unit_c[..., 1], -unit_c[..., 0]), -1)
    u = torch.where(overlap.unsqueeze(-1), u_col, torch.where(cutoff.unsqueeze(-1), u_cut, u_leg))
    direction = torch.where(overlap.unsqueeze(-1), dir_col, torch.where(cutoff.unsqueeze(-1), dir_cut, dir_leg))
    return u, direction


class ORCAController:
    """Batched ORCA on effective centres: (B, N) robots -> normalised (v, w) commands."""

    def __init__(self, cfg: ORCAConfig, v_max: float, w_max: float, v_scale: float, w_scale: float, dt: float):
        self.cfg, self.v_max, self.w_max, self.dt = cfg, v_max, w_max, dt
        self.v_scale, self.w_scale = v_scale, w_scale
        self.r_eff = cfg.radius + cfg.D + cfg.margin
        self._grid: dict[torch.device, torch.Tensor] = {}
        self._planner: WavefrontPlanner | None = None

    def grid(self, device: torch.device) -> torch.Tensor:
        """Candidate commands (C, 2) in physical units (v [m/s], w [rad/s])."""
        if device not in self._grid:
            v = torch.linspace(0.0, min(self.v_max, self.v_scale), self.cfg.n_v, device=device)
            w_top = min(self.w_max, self.w_scale)
            w = torch.linspace(-w_top, w_top, self.cfg.n_w, device=device)
            self._grid[device] = torch.cartesian_prod(v, w)
        return self._grid[device]

    def __call__(self, pose: torch.Tensor, vel: torch.Tensor, goal: torch.Tensor, parked: torch.Tensor,
                 bounds: torch.Tensor, circles: torch.Tensor | None = None, boxes: torch.Tensor | None = None
                 ) -> torch.Tensor:
        """Normalised (v, w) (B, N, 2) from poses (B, N, 3), (v, w) (B, N, 2), goals (B, N, 2),
        parked (B, N) bool, arena bounds (B, 4) = (xmin, xmax, ymin, ymax), and optionally
        obstacles: ``circles`` (B, M, 5) = (x, y, r, vx, vy) (r = 0: none; a non-zero velocity
        makes it a mover) and ``boxes`` (B, Mb, 4) = (cx, cy, half_x, half_y)."""
        cfg, D = self.cfg, self.cfg.D
        n = pose.shape[1]
        yaw = pose[..., 2]
        h = torch.stack((yaw.cos(), yaw.sin()), -1)
        h_perp = torch.stack((-yaw.sin(), yaw.cos()), -1)
        e = pose[..., :2] + D * h
        ve = vel[..., :1] * h + D * vel[..., 1:] * h_perp  # current velocity of E
        ve = torch.where(parked.unsqueeze(-1), torch.zeros_like(ve), ve)
        v_pref, to_goal = self._preferred(e, goal, bounds, circles, boxes)
        direction, point, eye = self._neighbour_half_planes(e, ve, parked)
        # candidates (C) as velocities of E for every robot: (B, N, C, 2)
        cmd = self.grid(pose.device)
        cand = cmd[:, :1] * h.unsqueeze(2) + D * cmd[:, 1:] * h_perp.unsqueeze(2)
        viol = det(direction.unsqueeze(3), point.unsqueeze(3) - cand.unsqueeze(2))  # (B, i, j, C)
        viol = viol.masked_fill(eye, float("-inf"))
        worst = viol.max(2).values if n > 1 else torch.full(cand.shape[:3], float("-inf"), device=pose.device)
        worst = torch.maximum(worst, self._wall_violation(e, cand, bounds))
        if circles is not None or boxes is not None:
            worst = torch.maximum(worst, self.obstacle_violation(e, ve, cand, circles, boxes))
        permitted = worst <= 1e-6
        v_pref = self._keep_right(v_pref, direction, point, eye, parked)
        gap = (cand - v_pref.unsqueeze(2)).pow(2).sum(-1)
        # tie-break towards turning to the goal (else a goal straight behind is a fixed point)
        err = torch.atan2(det(h, to_goal), (h * to_goal).sum(-1))
        w_pref = (cfg.k_w * err).clamp(-self.w_max, self.w_max)
        gap = gap + cfg.w_weight * (cmd[:, 1].view(1, 1, -1) - w_pref.unsqueeze(-1)).pow(2)
        score = torch.where(permitted, gap, 1e6 + worst)
        best = score.argmin(-1)  # (B, N)
        chosen = cmd[best]
        out = torch.stack((chosen[..., 0] / self.v_scale, chosen[..., 1] / self.w_scale), -1).clamp(-1.0, 1.0)
        return torch.where(parked.unsqueeze(-1), torch.zeros_like(out), out)

    def _preferred(self, e: torch.Tensor, goal: torch.Tensor, bounds: torch.Tensor, circles: torch.Tensor | None,
                   boxes: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor]:
        """The preferred velocity of E (B, N, 2), and the direction the heading tie-break turns to:
        straight at the goal, or along the planned path around static obstacles, slowing down in
        the last ``slow_radius``."""
        cfg = self.cfg
        to_goal = goal - e
        dist = to_goal.norm(dim=-1, keepdim=True).clamp_min(1e-9)
        ramp = (dist / cfg.slow_radius).clamp(max=1.0) if cfg.slow_radius > 0 else torch.ones_like(dist)
        v_pref = to_goal / dist * self.v_max * ramp
        static = None if circles is None else circles[..., :3] * (circles[..., 3:5].abs().sum(-1, keepdim=True) == 0)
        if cfg.planner and ((static is not None and (static[..., 2] > 0).any()) or
                            (boxes is not None and (boxes[..., 2] > 0).any())):
            if self._planner is None:
                x0, x1, y0, y1 = (float(v) for v in bounds[0])
                self._planner = WavefrontPlanner(ArenaConfig(xmin=x0, xmax=x1, ymin=y0, ymax=y1), cfg.planner_margin)
            v_pref = self._planner.directions(e, goal, static, boxes) * self.v_max * ramp
            to_goal = v_pref  # the heading tie-break turns toward the planned path
        return v_pref, to_goal

    def _neighbour_half_planes(self, e: torch.Tensor, ve: torch.Tensor, parked: torch.Tensor
                               ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """ORCA half-planes (direction, point), each (B, i, j, 2), from every other robot j, or from
        the ``max_neighbors`` nearest ones, and the mask (1, i, j, 1) of i's own entry."""
        cfg = self.cfg
        b, n = e.shape[:2]
        if n - 1 > cfg.max_neighbors:
            d = (e.unsqueeze(1) - e.unsqueeze(2)).norm(dim=-1)
            d = d + torch.diag(torch.full((n,), float("inf"), device=e.device))
            nb = d.topk(cfg.max_neighbors, dim=-1, largest=False).indices  # (B, i, k)
            rows = torch.arange(b, device=e.device).view(b, 1, 1)
            e_j, ve_j, parked_j = e[rows, nb], ve[rows, nb], parked[rows, nb]  # (B, i, k, ...)
            eye = torch.zeros(1, n, cfg.max_neighbors, 1, dtype=torch.bool, device=e.device)
        else:
            e_j, ve_j, parked_j = e.unsqueeze(1), ve.unsqueeze(1), parked.unsqueeze(1)
            eye = torch.eye(n, dtype=torch.bool, device=e.device).view(1, n, n, 1)
        p_rel = e_j - e.unsqueeze(2)  # e_j - e_i at [i, j]
        v_rel = ve.unsqueeze(2) - ve_j
        u, direction = orca_half_planes(p_rel, v_rel, 2 * self.r_eff, cfg.time_horizon, self.dt)
        resp = torch.where(parked_j, 1.0, 0.5).unsqueeze(-1)  # all of it when j is parked
        point = ve.unsqueeze(2) + resp * u
        return direction, point, eye

    def _keep_right(self, v_pref: torch.Tensor, direction: torch.Tensor, point: torch.Tensor, eye: torch.Tensor,
                    parked: torch.Tensor) -> torch.Tensor:
        """Keep right: while the preferred velocity itself is not permitted, prefer it turned right
        (breaks the symmetric deadlock of two robots meeting head-on, where both would stop)."""
        n = v_pref.shape[1]
        pref_viol = det(direction, point - v_pref.unsqueeze(2)).masked_fill(eye.squeeze(-1), float("-inf"))
        blocked = (pref_viol.max(-1).values > 1e-6) if n > 1 else torch.zeros_like(parked)
        c, s_ = math.cos(self.cfg.keep_right), math.sin(self.cfg.keep_right)
        right = torch.stack((c * v_pref[..., 0] + s_ * v_pref[..., 1], -s_ * v_pref[..., 0] + c * v_pref[..., 1]), -1)
        return torch.where(blocked.unsqueeze(-1), right, v_pref)

    def _wall_violation(self, e: torch.Tensor, cand: torch.Tensor, bounds: torch.Tensor) -> torch.Tensor:
        """Largest violation (B, N, C) of the wall half-planes: within ``time_horizon_obst`` the
        effective centre must stay ``r_eff`` inside each wall: s + tau (v . n) >= r_eff."""
        tau, r = self.cfg.time_horizon_obst, self.r_eff
        x, y = e[..., 0:1], e[..., 1:2]
        bx0, bx1, by0, by1 = (bounds[:, None, k:k + 1] for k in range(4))
        vx, vy = cand[..., 0], cand[..., 1]
        parts = ((r - (x - bx0)) / tau - vx, (r - (bx1 - x)) / tau + vx,
                 (r - (y - by0)) / tau - vy, (r - (by1 - y)) / tau + vy)
        return torch.stack(parts, -1).max(-1).values


    def obstacle_violation(self, e: torch.Tensor, ve: torch.Tensor, cand: torch.Tensor,
                           circles: torch.Tensor | None, boxes: torch.Tensor | None) -> torch.Tensor:
        """Largest violation (B, N, C) of the obstacles' half-planes for candidate velocities
        ``cand`` (B, N, C, 2) of the effective centres ``e`` (B, N, 2) moving at ``ve``."""
        tau, r = self.cfg.time_horizon_obst, self.r_eff
        worst = torch.full(cand.shape[:3], float("-inf"), device=cand.device, dtype=cand.dtype)
        lines_d, lines_n = [], []
        if circles is not None and circles.shape[1] > 0:
            c = circles.unsqueeze(1)  # (B, 1, M, 5)
            moving = (c[..., 3:5].abs().sum(-1) > 0) & (c[..., 2] > 0)
            static = (c[..., 3:5].abs().sum(-1) == 0) & (c[..., 2] > 0)
            diff = e.unsqueeze(2) - c[..., :2]  # (B, N, M, 2)
            dist = diff.norm(dim=-1).clamp_min(1e-9)
            lines_d.append(torch.where(static, dist - c[..., 2], torch.full_like(dist, float("inf"))))
            lines_n.append(diff / dist.unsqueeze(-1))
            if moving.any():  # movers: ORCA half-planes, all of the avoidance on the robot
                u, direction = orca_half_planes(-diff, ve.unsqueeze(2) - c[..., 3:5], r + c[..., 2],
                                                self.cfg.time_horizon, self.dt)
                point = ve.unsqueeze(2) + u
                viol = det(direction.unsqueeze(3), point.unsqueeze(3) - cand.unsqueeze(2))  # (B, N, M, C)
                worst = torch.maximum(worst, viol.masked_fill(~moving.unsqueeze(-1), float("-inf")).max(2).values)
        if boxes is not None and boxes.shape[1] > 0:
            b = boxes.unsqueeze(1)  # (B, 1, Mb, 4)
            lo, hi = b[..., :2] - b[..., 2:], b[..., :2] + b[..., 2:]
            p = e.unsqueeze(2)
            nearest = torch.minimum(torch.maximum(p, lo), hi)
            diff = p - nearest
            dist = diff.norm(dim=-1)
            inside = dist <= 1e-9
            out = p - b[..., :2]  # inside a box: push out from its centre
            n = torch.where(inside.unsqueeze(-1), out / out.norm(dim=-1, keepdim=True).clamp_min(1e-9),
                            diff / dist.clamp_min(1e-9).unsqueeze(-1))
            real = b[..., 2] > 0  # signed distance: negative inside a box
            lines_d.append(torch.where(real, box_distance(e, b), torch.full_like(dist, float("inf"))))
            lines_n.append(n)
        for d, n in zip(lines_d, lines_n):  # obstacle lines: s + tau (v . n) >= r
            viol = (r - d.unsqueeze(-1)) / tau - (cand.unsqueeze(2) * n.unsqueeze(3)).sum(-1)  # (B, N, M, C)
            worst = torch.maximum(worst, viol.max(2).values)
        return worst


class AssignmentORCAPolicy:
    """Classical decoupled pipeline: centralised goal assignment + decentralised ORCA.

    The assignment (``index``, ``hungarian``, ``minmax`` or ``greedy``) is done by the navigation
    environment when each episode starts; this controller then drives every robot to its goal
    with :class:`ORCAController` on the privileged ``s_*`` state.
    """

    n_goals_input = 1

    def __init__(self, assignment: str, controller: ORCAController):
        self.controller = controller
        self.task = TaskSpec("navigation", {"assignment": assignment})
        self.name = f"{assignment}-orca"

    @torch.no_grad()
    def act(self, obs: dict[str, torch.Tensor], deterministic: bool = True) -> PolicyOutput:
        bounds = obs["s_bounds"][:, 0]
        circles = obs["s_circles"][:, 0] if "s_circles" in obs else None
        boxes = obs["s_boxes"][:, 0] if "s_boxes" in obs else None
        actions = self.controller(obs["s_pose"], obs["s_vel"], obs["s_goal"], obs["s_parked"] > 0.5, bounds,
                                  circles, boxes)
        return PolicyOutput(actions=actions)
