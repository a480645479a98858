"""The expert's local motion: ORCA with priorities over the task's own discrete (v, w) classes.

It reuses the ORCA machinery of :mod:`mrtanav.policies.orca` (the half-planes of
:func:`~mrtanav.policies.orca.orca_half_planes`, an :class:`~mrtanav.policies.orca.ORCAController`'s
wall and obstacle constraints on the effective centre, Snape et al. IROS 2010) with three changes:

* **candidates are the action classes**: the K x K commands of Eq. 3-4 (v, w) = ((2a + 1)/K - 1)
  (v_scale, w_scale), so the chosen candidate *is* the discrete action, reversing included; with
  the robot's acceleration limits only the classes reachable within one control period from the
  velocity the robot will have when the command runs are candidates;
* **radii from the collision rule**: a robot keeps ``2 R + margin`` (the Category B/C threshold
  plus a margin) from the others' *centres*: against a static robot (parked or crashed) the
  half-plane is built on its true centre, with radius 2 R + ``margin_static`` + D and the whole
  avoidance on the moving robot; between moving robots on both effective centres, 2 R +
  ``margin`` + 2 D;
* **priority-based responsibility**: of two moving robots, the one of higher priority takes
  ``1 - yield_share`` of the avoidance and the other ``yield_share`` (the two shares sum to one,
  as ORCA's reciprocity needs; van den Berg et al. 2011 use 1/2 each). Priorities come from the
  expert (longer remaining path first, jammed robots last); equal priorities share evenly.

As in :class:`~mrtanav.policies.orca.ORCAController`, when no candidate satisfies every
half-plane the one with the smallest largest violation is taken, and a robot whose preferred
velocity is not permitted prefers it turned right by ``keep_right`` (breaks head-on symmetry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from mrtanav.policies.expert_safety import rollout, unsafe
from mrtanav.policies.orca import ORCAController, det, orca_half_planes


@dataclass
class LocalInput:
    """What the local controller needs of B worlds x N robots (all true / predicted state)."""

    pose: torch.Tensor  # (B, N, 3) pose when the next command starts to run
    vel: torch.Tensor  # (B, N, 2) (v, w) at that moment
    static: torch.Tensor  # (B, N) robots that will not move
    v_pref: torch.Tensor  # (B, N, 2) preferred velocity of the effective centre
    priority: torch.Tensor  # (B, N) float, higher goes first
    bounds: torch.Tensor  # (B, 4)
    circles: torch.Tensor | None
    boxes: torch.Tensor | None


class PriorityORCA:
    """Discrete-class ORCA with priorities (module doc); ``orca`` provides the obstacle lines."""

    def __init__(self, orca: ORCAController, commands: torch.Tensor, radius: float, margin: float,
                 margin_static: float, yield_share: float, keep_right: float, w_weight: float, k_w: float,
                 lin_acc: float | None, ang_acc: float | None, shield: dict | None = None):
        self.orca, self.commands = orca, commands  # (C, 2) physical (v, w) of every class pair
        self.D = orca.cfg.D
        self.r_move = 2 * radius + margin + 2 * self.D
        self.r_static = 2 * radius + margin_static + self.D
        self.yield_share, self.keep_right, self.w_weight, self.k_w = yield_share, keep_right, w_weight, k_w
        self.lin_acc, self.ang_acc = lin_acc, ang_acc
        self.shield = shield  # keyword arguments of expert_safety.unsafe (thresholds, sub-steps); None: off
        self.shortlist = 24  # classes nearest the preferred velocity that are checked, besides the fixed ones
        k = round(commands.shape[0] ** 0.5)
        a_v, a_w = torch.arange(k).repeat_interleave(k), torch.arange(k).repeat(k)  # class pair of each row
        fixed = (a_v == k // 2) | ((a_v % 2 == 0) & (a_w % 2 == 0))  # standing still (every w), a coarse grid
        self._still = fixed.nonzero().squeeze(-1).view(1, 1, -1)  # (1, 1, F)

    def reachable(self, vel: torch.Tensor, dt: float) -> torch.Tensor:
        """(B, N, C) the classes reachable within one period from ``vel`` under the acceleration
        limits (all of them without limits; always at least the nearest class on each axis)."""
        ok = torch.ones(vel.shape[:2] + (self.commands.shape[0],), dtype=torch.bool, device=vel.device)
        for k, acc in ((0, self.lin_acc), (1, self.ang_acc)):
            if acc is None:
                continue
            gap = (self.commands[:, k] - vel[..., k:k + 1]).abs()  # (B, N, C)
            ok &= gap <= acc * dt + 1e-6 + gap.amin(-1, keepdim=True)
        return ok

    def _robot_planes(self, e: torch.Tensor, ve: torch.Tensor, inp: LocalInput
                      ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Half-plane points, directions (B, N, K, 2) and a padding mask (B, N, K) of the K
        nearest other robots (all of them while N - 1 <= max_neighbors)."""
        b, n = e.shape[:2]
        k_max = self.orca.cfg.max_neighbors
        xy = inp.pose[..., :2]
        anchor = torch.where(inp.static.unsqueeze(-1), xy, e)  # static robots: their true centre
        d = (e.unsqueeze(2) - anchor.unsqueeze(1)).norm(dim=-1)
        d = d + torch.diag(torch.full((n,), float("inf"), device=e.device))
        k = min(k_max, n - 1)
        nb = d.topk(k, dim=-1, largest=False).indices  # (B, N, K)
        rows = torch.arange(b, device=e.device).view(b, 1, 1)
        a_j, ve_j, st_j, pr_j = anchor[rows, nb], ve[rows, nb], inp.static[rows, nb], inp.priority[rows, nb]
        ve_j = torch.where(st_j.unsqueeze(-1), torch.zeros_like(ve_j), ve_j)
        r = torch.where(st_j, self.r_static, self.r_move)
        u, direction = orca_half_planes(a_j - e.unsqueeze(2), ve.unsqueeze(2) - ve_j, r, self.orca.cfg.time_horizon,
                                        self.orca.dt)
        pr_i = inp.priority.unsqueeze(-1)
        share = torch.where(pr_i > pr_j, 1.0 - self.yield_share, torch.where(pr_i < pr_j, self.yield_share, 0.5))
        resp = torch.where(st_j, torch.ones_like(share), share).unsqueeze(-1)
        point = ve.unsqueeze(2) + resp * u
        if self.shield is not None:  # static robots: left to the exact shield (a plane that can never bind)
            point = torch.where(st_j.unsqueeze(-1), point - 1e3 * torch.stack((-direction[..., 1], direction[..., 0]),
                                                                                -1), point)
        return point, direction, torch.zeros_like(st_j)

    def __call__(self, inp: LocalInput, dt: float) -> torch.Tensor:
        """Index (B, N) into ``commands`` of every robot's chosen class pair.

        Every class is scored by its distance to the preferred velocity; the constraints (walls,
        obstacles, the other robots' half-planes, the safety filter) are then evaluated on the
        ``shortlist`` best reachable classes, the standing-still column (v = 0, every w: a stop and
        every turn on the spot) and every other class of every other row (a coarse grid that keeps
        reversing and sharp turns available: a shortlist of 32 alone lost 8 points on dense-8)."""
        D = self.D
        yaw = inp.pose[..., 2]
        h = torch.stack((yaw.cos(), yaw.sin()), -1)
        hp = torch.stack((-yaw.sin(), yaw.cos()), -1)
        e = inp.pose[..., :2] + D * h
        ve = inp.vel[..., :1] * h + D * inp.vel[..., 1:] * hp
        cmd = self.commands
        v_pref = inp.v_pref
        if e.shape[1] > 1:
            point, direction, _ = self._robot_planes(e, ve, inp)
            pref_viol = det(direction, point - v_pref.unsqueeze(2)).amax(-1)  # (B, N)
            c, s = math.cos(self.keep_right), math.sin(self.keep_right)
            right = torch.stack((c * v_pref[..., 0] + s * v_pref[..., 1], -s * v_pref[..., 0] + c * v_pref[..., 1]), -1)
            v_pref = torch.where((pref_viol > 1e-6).unsqueeze(-1), right, v_pref)
        cand = cmd[:, :1] * h.unsqueeze(2) + D * cmd[:, 1:] * hp.unsqueeze(2)  # (B, N, C, 2)
        gap = (cand - v_pref.unsqueeze(2)).pow(2).sum(-1)
        err = torch.atan2(det(h, v_pref), (h * v_pref).sum(-1))
        w_pref = (self.k_w * err).clamp(-float(cmd[:, 1].max()), float(cmd[:, 1].max()))
        gap = gap + self.w_weight * (cmd[:, 1].view(1, 1, -1) - w_pref.unsqueeze(-1)).pow(2)
        gap = gap.masked_fill(~self.reachable(inp.vel, dt), float("inf"))
        sel = torch.cat((gap.topk(min(self.shortlist, gap.shape[-1]), -1, largest=False).indices,
                         self._still.expand(*gap.shape[:2], -1)), -1)  # (B, N, M)
        gap, c_sel = gap.gather(-1, sel), cmd[sel]  # (B, N, M), (B, N, M, 2)
        cand = cand.gather(2, sel.unsqueeze(-1).expand(-1, -1, -1, 2))
        worst = self.orca._wall_violation(e, cand, inp.bounds)
        if inp.circles is not None or inp.boxes is not None:
            worst = torch.maximum(worst, self.orca.obstacle_violation(e, ve, cand, inp.circles, inp.boxes))
        if e.shape[1] > 1:
            # det(dir, point - cand) with cand = v h + D w h_perp, linear in the class (v, w): one matmul
            coef = torch.stack((det(direction, h.unsqueeze(2)), D * det(direction, hp.unsqueeze(2))), -1)
            viol = det(direction, point).unsqueeze(-1) - coef @ c_sel.transpose(-1, -2)  # (B, N, K, M)
            worst = torch.maximum(worst, viol.amax(2))
        if self.shield is not None:  # the exact one-period rollout against all that does not react
            pts = rollout(inp.pose, inp.vel, c_sel, dt, self.shield["substeps"], self.lin_acc, self.ang_acc)
            still = torch.where(inp.static.unsqueeze(-1), torch.zeros_like(inp.vel), inp.vel)
            bad = unsafe(inp.pose, still, pts, inp.bounds, inp.circles, inp.boxes, self.shield["wall"],
                         self.shield["robot"], dt, 4)
            worst = torch.where(bad > 0, worst.clamp_min(0.0) + 1e3 * (1 + bad), worst)
        worst = worst.masked_fill(~torch.isfinite(gap), float("inf"))
        score = torch.where(worst <= 1e-6, gap, 1e6 + worst)
        return sel.gather(-1, score.argmin(-1, keepdim=True)).squeeze(-1)


def static_detour(e: torch.Tensor, v_pref: torch.Tensor, xy: torch.Tensor, static: torch.Tensor, radius: float,
                  reach: float, to_go: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The two tangent directions (B, N, 2, 2) (left, right) past the nearest static robot that
    blocks each robot's preferred velocity, and which robots are blocked (B, N).

    ORCA alone stops in front of a parked robot that lies straight on the path (the permitted
    velocity nearest the preferred one is zero: the classic local minimum of velocity-obstacle
    methods); steering the preferred velocity along a tangent of the parked robot's ``radius``
    disc walks around it, as a bug algorithm follows an obstacle's boundary. Blocking: ahead
    along v_pref, nearer than ``radius + reach``, its disc meeting the segment to the robot's target
    (``to_go`` (B, N) ahead: the straight-line distance to it).
    """
    n = e.shape[1]
    speed = v_pref.norm(dim=-1, keepdim=True)
    u = v_pref / speed.clamp_min(1e-9)  # (B, N, 2)
    rel = xy.unsqueeze(1) - e.unsqueeze(2)  # (B, i, j, 2): static robot j seen from i
    along = (rel * u.unsqueeze(2)).sum(-1)
    perp = (rel[..., 0] * u[..., 1:2] - rel[..., 1] * u[..., 0:1]).abs()
    d = rel.norm(dim=-1)
    eye = torch.eye(n, dtype=torch.bool, device=e.device)
    # the disc meets the segment from E to the target: its centre within radius of the nearest point
    t = torch.minimum(along, to_go.unsqueeze(-1))
    gap = torch.sqrt(perp.square() + (along - t).square())
    block = static.unsqueeze(1) & ~eye & (along > 0) & (gap < radius) & (d < radius + reach) & (speed > 1e-6)
    key = torch.where(block, along, torch.full_like(along, float("inf")))
    j = key.argmin(-1, keepdim=True)  # (B, N, 1) the nearest blocker ahead
    blocked = block.any(-1)
    r_j = rel.gather(2, j.unsqueeze(-1).expand(-1, -1, 1, 2)).squeeze(2)
    d_j = d.gather(2, j).squeeze(-1)
    theta = torch.atan2(r_j[..., 1], r_j[..., 0])
    half = torch.asin((radius / d_j.clamp_min(1e-6)).clamp(max=1.0)) + 0.1
    ang = torch.stack((theta + half, theta - half), -1)  # (B, N, 2): left, right
    return torch.stack((ang.cos(), ang.sin()), -1), blocked
