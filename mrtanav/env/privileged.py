"""Privileged state: what a centralised planner (the ``expert``) may read of a batched world.

Learned MRTA policies see only their own lidar and goal frames. The expert
(:mod:`mrtanav.policies.expert`) is a teacher and an upper reference: it reads the true state
of every environment. :func:`privileged_state` extracts it from any :class:`~mrtanav.env.task.
TaskEnv` (whatever task it runs and however it got into that state, e.g. a student's
rollout), :func:`privileged_obs` writes the same state as ``s_*`` observation keys with leading
dims (B, N) (the ``mrta`` task appends them with its ``privileged: true`` option; learned
policies never read them), and :meth:`PrivilegedState.from_obs` reads them back.

Fields (B environments, N robots, G goals): ``pose`` (B, N, 3) true x, y, yaw; ``vel`` (B, N, 2)
the true (v, w) the robots move with; ``static`` (B, N) robots that will not move again (parked
on a goal, or stopped by a crash under ``task.collision_ends: robot``); ``parked_goal`` (B, N)
the goal each robot holds (-1: none); ``goals`` (B, G, 2); ``claimed`` (B, G) goals held by a
parked robot; ``bounds`` (B, 4) the arena's inner faces (xmin, xmax, ymin, ymax); ``circles``
(B, M, 5) every static cylinder and mover (x, y, r, vx, vy; r = 0: no circle; a non-zero
velocity makes it a mover) or None; ``boxes`` (B, Mb, 4) (cx, cy, half_x, half_y) or None;
``queue`` (B, N, L, 2) the normalised commands issued but not yet executed
(``realism.latency_steps`` L > 0) or None; ``t`` (B,) steps since the episode began.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from gymnasium import spaces

from mrtanav.env.task import TaskEnv


@dataclass
class PrivilegedState:
    """The true state of B worlds (see the module doc for every field)."""

    pose: torch.Tensor
    vel: torch.Tensor
    static: torch.Tensor
    parked_goal: torch.Tensor
    goals: torch.Tensor
    claimed: torch.Tensor
    bounds: torch.Tensor
    circles: torch.Tensor | None = None
    boxes: torch.Tensor | None = None
    queue: torch.Tensor | None = None
    t: torch.Tensor | None = None

    @property
    def parked(self) -> torch.Tensor:
        """(B, N) robots standing on a goal."""
        return self.parked_goal >= 0

    @classmethod
    def from_obs(cls, obs: dict[str, torch.Tensor]) -> PrivilegedState:
        """The state from the ``s_*`` keys of an observation (robot 0's copy of the shared ones)."""
        if "s_goals" not in obs:
            raise ValueError("the observation has no privileged keys (s_goals ...): run the mrta task with "
                             "TaskSpec('mrta', {'privileged': True})")
        pg = obs["s_parked_goal"].round().long()
        return cls(pose=obs["s_pose"], vel=obs["s_vel"], static=obs["s_static"] > 0.5, parked_goal=pg,
                   goals=obs["s_goals"][:, 0], claimed=obs["s_claimed"][:, 0] > 0.5, bounds=obs["s_bounds"][:, 0],
                   circles=obs["s_circles"][:, 0] if "s_circles" in obs else None,
                   boxes=obs["s_boxes"][:, 0] if "s_boxes" in obs else None,
                   queue=obs.get("s_queue"), t=obs["s_t"][:, 0].round().long())


def _circles(env: TaskEnv) -> torch.Tensor | None:
    """(B, M, 5) static circles (zero velocity) then movers (their true velocity), or None."""
    sim, b = env.sim, env.B
    parts = []
    if sim.circles.shape[1]:
        still = torch.zeros_like(sim.circles[..., :2])
        parts.append(torch.cat((sim.circles * sim.circle_valid.unsqueeze(-1), still), -1))
    if sim.mover_pos.shape[1]:
        parts.append(torch.cat((sim.mover_pos, sim.mover_radius.expand(b, -1).unsqueeze(-1), sim.mover_vel), -1))
    return torch.cat(parts, 1) if parts else None


def privileged_state(env: TaskEnv) -> PrivilegedState:
    """The true state of every environment of ``env`` (copies; any task, any moment)."""
    pg = env.parked_goal
    held = torch.nn.functional.one_hot(pg.clamp_min(0), env.G).bool() & (pg >= 0).unsqueeze(-1)
    sim = env.sim
    boxes = sim.boxes.expand(env.B, -1, 4).clone() if sim.boxes.shape[1] else None
    return PrivilegedState(
        pose=sim.poses.clone(), vel=sim.velocity.clone(), static=(pg >= 0) | (env.crash_cat > 0),
        parked_goal=pg.clone(), goals=env.schedule.goals.clone(), claimed=held.any(1),
        bounds=sim.bounds.expand(env.B, 4).clone(), circles=_circles(env), boxes=boxes,
        queue=env.cmd_queue.clone() if env.latency else None, t=env.t.clone())


def privileged_obs(env: TaskEnv) -> dict[str, torch.Tensor]:
    """:func:`privileged_state` as ``s_*`` observation keys, each with leading dims (B, N)."""
    s = privileged_state(env)
    b, n = s.pose.shape[:2]

    def shared(x: torch.Tensor) -> torch.Tensor:  # per-environment data, one copy per robot
        return x.unsqueeze(1).expand(b, n, *x.shape[1:])

    out = {"s_pose": s.pose, "s_vel": s.vel, "s_static": s.static.float(), "s_parked_goal": s.parked_goal.float(),
           "s_goals": shared(s.goals), "s_claimed": shared(s.claimed.float()), "s_bounds": shared(s.bounds),
           "s_t": shared(s.t.float())}
    if s.circles is not None:
        out["s_circles"] = shared(s.circles)
    if s.boxes is not None:
        out["s_boxes"] = shared(s.boxes)
    if s.queue is not None:
        out["s_queue"] = s.queue
    return out


def privileged_spaces(env_cfg, n_goals: int, n_circles: int, n_boxes: int) -> dict[str, spaces.Box]:
    """One robot's spaces of the ``s_*`` keys (``n_circles`` static circles + movers, ``n_boxes``)."""
    big = np.float32(1e6)
    lat = env_cfg.realism.latency_steps

    def box(*shape: int) -> spaces.Box:
        return spaces.Box(-big, big, shape, np.float32)

    out = {"s_pose": box(3), "s_vel": box(2), "s_static": spaces.Box(0, 1, (), np.float32),
           "s_parked_goal": spaces.Box(-1, n_goals, (), np.float32), "s_goals": box(n_goals, 2),
           "s_claimed": spaces.Box(0, 1, (n_goals,), np.float32), "s_bounds": box(4), "s_t": box()}
    if n_circles:
        out["s_circles"] = box(n_circles, 5)
    if n_boxes:
        out["s_boxes"] = box(n_boxes, 4)
    if lat:
        out["s_queue"] = box(lat, 2)
    return out
