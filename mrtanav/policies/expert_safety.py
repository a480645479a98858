"""The expert's safety filter: every candidate class simulated over one control period, exactly.

ORCA's half-planes (:mod:`mrtanav.policies.expert_local`) are linear in the velocity of an
effective centre and need margins beyond the collision thresholds; near a goal beside a parked
robot or a wall those margins make the goal unreachable, and when no candidate satisfies every
half-plane ORCA's fallback may drive into a wall. Against everything that does not react (walls,
boxes, cylinders, movers on their current velocity, parked or crashed robots) the next period is
known exactly (the other moving robots are carried along their current velocity: a guess), so
each candidate (v, w) is rolled out with the simulator's own kinematics
(:func:`~mrtanav.sim.kinematics.rate_limit` per physics sub-step, then the exact arc of
:func:`~mrtanav.sim.kinematics.unicycle_step`) and its clearance at every sub-step compared with
the task's collision thresholds (Eq. 8-9) plus a small margin (robots at the period's end). A
candidate is *unsafe* when it ends a sub-step nearer than that to a surface or a static robot and nearer than the robot
already is (so a robot that starts inside a margin may always leave it, and standing still is
always safe). This is a one-step shield in the sense of safe RL (Alshiekh et al., AAAI 2018),
applied to a planner.
"""

from __future__ import annotations

import torch

from mrtanav.sim.geometry import box_distance, circle_distance
from mrtanav.sim.kinematics import rate_limit, unicycle_step


def rollout(pose: torch.Tensor, vel: torch.Tensor, cmd: torch.Tensor, dt: float, substeps: int,
            lin_acc: float | None, ang_acc: float | None) -> torch.Tensor:
    """Positions (B, N, C, S, 2) after each of the S = ``substeps`` physics sub-steps of one period
    for every candidate command ``cmd`` ((C, 2) or per robot (B, N, C, 2)) from ``pose`` (B, N, 3)
    moving at ``vel`` (B, N, 2)."""
    b, n = pose.shape[:2]
    c = cmd.shape[-2]
    h = dt / substeps
    p = pose.unsqueeze(2).expand(b, n, c, 3)
    v, w = vel[..., :1].expand(b, n, c), vel[..., 1:].expand(b, n, c)
    out = []
    for _ in range(substeps):  # the simulator's sub-steps (2 by default), batched
        v, w = rate_limit(v, cmd[..., 0], lin_acc, h), rate_limit(w, cmd[..., 1], ang_acc, h)
        p = unicycle_step(p, v, w, h)
        out.append(p[..., :2])
    return torch.stack(out, 3)


def _surface(pts: torch.Tensor, bounds: torch.Tensor, circles: torch.Tensor | None, boxes: torch.Tensor | None,
             dt_points: torch.Tensor | None) -> torch.Tensor:
    """Distance (B, ...) from points (B, ..., 2) to the nearest wall, box, cylinder or mover (movers
    moved along their velocity by ``dt_points`` (S,) seconds at the points' sub-step)."""
    b = pts.shape[0]
    flat = pts.reshape(b, -1, 2)
    x, y = flat[..., 0], flat[..., 1]
    bx = bounds.view(b, 1, 4)
    d = torch.minimum(torch.minimum(x - bx[..., 0], bx[..., 1] - x), torch.minimum(y - bx[..., 2], bx[..., 3] - y))
    if boxes is not None and boxes.shape[1]:
        d = torch.minimum(d, box_distance(flat, boxes.unsqueeze(1)).amin(-1))
    if circles is not None and circles.shape[1]:
        real = circles[..., 2] > 0
        moving = circles[..., 3:5].abs().sum(-1) > 0
        cs = circles[..., :3]
        if bool(moving.any()) and dt_points is not None:  # movers at each sub-step's time
            s = dt_points.numel()
            per = flat.view(b, -1, s, 2)
            shift = circles[..., 3:5].unsqueeze(1) * dt_points.view(1, s, 1, 1)  # (B, S, M, 2)
            moved = torch.cat((cs[..., :2].unsqueeze(1) + shift, cs[..., 2:].unsqueeze(1).expand(b, s, -1, 1)), -1)
            dc = (per.unsqueeze(-2) - moved.unsqueeze(1)[..., :2]).norm(dim=-1) - moved.unsqueeze(1)[..., 2]
            dc = dc.masked_fill(~real.view(b, 1, 1, -1), float("inf")).amin(-1).reshape(b, -1)
        else:
            dc = circle_distance(flat, cs.unsqueeze(1)).masked_fill(~real.unsqueeze(1), float("inf")).amin(-1)
        d = torch.minimum(d, dc)
    return d.view(pts.shape[:-1])


_SLACK = 1e-3  # m: covers the float32 rounding of the distances in the cull of unsafe()


def _reach(xy: torch.Tensor, pts: torch.Tensor, circles: torch.Tensor | None, horizon: float) -> torch.Tensor:
    """(B, N) an upper bound on how much nearer a surface any rollout point of a robot can be than
    its centre is now: the farthest rollout point plus the fastest mover's travel over ``horizon``."""
    reach = (pts - xy.view(*xy.shape[:2], 1, 1, 2)).norm(dim=-1).flatten(2).amax(-1)
    if circles is not None and circles.shape[1]:
        reach = reach + horizon * circles[..., 3:5].norm(dim=-1).amax(-1, keepdim=True)
    return reach


def unsafe(pose: torch.Tensor, vel: torch.Tensor, pts: torch.Tensor, bounds: torch.Tensor,
           circles: torch.Tensor | None, boxes: torch.Tensor | None, wall_thr: float, robot_thr: float,
           dt: float, neighbours: int = 10) -> torch.Tensor:
    """How unsafe (B, N, C) each candidate is (0: safe): its rollout ``pts`` (B, N, C, S, 2) comes
    nearer than ``wall_thr`` to a surface, or than ``robot_thr`` to one of the ``neighbours``
    nearest robots (static ones where they stand, moving ones carried along their current
    heading), and nearer than the robot is now; graded by the depth, ten times for what does not
    move (a moving robot's course is a guess). ``vel`` (B, N, 2) is zero for static robots.

    With obstacles, the surfaces are measured only for the robots whose clearance now, less :func:`_reach`, is
    within ``wall_thr`` (the others cannot come that near in one period): the same verdicts as
    measuring every robot, for a fraction of the work away from the walls and obstacles."""
    b, n, c, s = pts.shape[:4]
    xy = pose[..., :2]
    times = torch.arange(1, s + 1, device=pts.device, dtype=pts.dtype) * (dt / s)
    now_s = _surface(xy.unsqueeze(2), bounds, circles, boxes, None).squeeze(2)  # (B, N)
    obstacles = (circles is not None and circles.shape[1] > 0) or (boxes is not None and boxes.shape[1] > 0)
    if not obstacles:  # walls alone: cheaper to measure than to cull
        new_s = _surface(pts, bounds, circles, boxes, times).amin(-1)  # (B, N, C)
        bad = torch.where(new_s < now_s.unsqueeze(-1), 10 * (wall_thr - new_s).clamp_min(0.0), torch.zeros_like(new_s))
        return _robots(bad, pose, vel, pts, robot_thr, dt, neighbours)
    bad = torch.zeros(pts.shape[:3], device=pts.device, dtype=pts.dtype)
    near = (now_s - _reach(xy, pts, circles, float(times[-1]))) <= wall_thr + _SLACK  # (B, N)
    if bool(near.any()):  # only these can come within wall_thr (the distance is 1-Lipschitz)
        bi, ni = near.nonzero(as_tuple=True)
        new_s = _surface(pts[bi, ni], bounds[bi], None if circles is None else circles[bi],
                         None if boxes is None else boxes[bi], times).amin(-1)  # (K, C)
        bad[bi, ni] = torch.where(new_s < now_s[bi, ni].unsqueeze(-1), 10 * (wall_thr - new_s).clamp_min(0.0),
                                  torch.zeros_like(new_s))
    return _robots(bad, pose, vel, pts, robot_thr, dt, neighbours)


def _robots(bad: torch.Tensor, pose: torch.Tensor, vel: torch.Tensor, pts: torch.Tensor, robot_thr: float,
            dt: float, neighbours: int) -> torch.Tensor:
    """:func:`unsafe`'s verdicts ``bad`` (B, N, C) against the surfaces with the other robots added."""
    b, n = pts.shape[:2]
    xy = pose[..., :2]
    if n < 2:
        return bad
    d_now = (xy.unsqueeze(2) - xy.unsqueeze(1)).norm(dim=-1)
    d_now = d_now + torch.diag(torch.full((n,), float("inf"), device=pts.device))
    k = min(neighbours, n - 1)
    d_k, nb = d_now.topk(k, dim=-1, largest=False)  # (B, N, K)
    yaw = pose[..., 2]
    head = torch.stack((yaw.cos(), yaw.sin()), -1) * vel[..., :1]  # (B, N, 2) straight-line carry
    # robots: at the end of the period only (a robot moves 5 cm in one, against a 0.42 m threshold)
    fut = xy + head * dt  # (B, N, 2)
    rows = torch.arange(b, device=pts.device).view(b, 1, 1)
    fut_j = fut[rows, nb]  # (B, N, K, 2)
    d_new = (pts[:, :, :, -1].unsqueeze(3) - fut_j.unsqueeze(2)).square().sum(-1).sqrt()  # (B, N, C, K)
    depth = torch.where(d_new < d_k.unsqueeze(2), (robot_thr - d_new).clamp_min(0.0), torch.zeros_like(d_new))
    moving_j = (vel[..., 0].abs() > 1e-6)[rows, nb].unsqueeze(2)  # (B, N, 1, K)
    return torch.maximum(bad, torch.where(moving_j, depth, 10 * depth).amax(-1))
