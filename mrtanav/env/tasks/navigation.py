"""Navigation with pre-assigned goals: the task the navigation-only baselines solve (Sec. 2, 5.3).

Long et al. (2018), Fan et al. (2020) and the classical pipelines do not allocate: each robot is
given one goal when its episode starts (centralised, :mod:`mrtanav.env.assignment`) and may
park only on that one. The world, the episode rules, the collision categories and the episode
summaries are the shared driver's, so the evaluation protocol and metrics apply unchanged.

* assignment ``index``, ``hungarian``, ``minmax`` or ``greedy`` on straight-line start-goal
  distances, redone whenever an episode starts (with G > N goals, N of them are assigned);
* actions: normalised (v, w) in [-1, 1]^2, scaled by the robot's ``v_scale`` / ``w_scale``;
* Long et al.'s observation: ``o_z`` the last ``frames`` (3) lidar scans, range / 3.5 m - 0.5
  (centred like Long's range / 6 - 0.5; the frames before an episode's first repeat its first
  scan, as in Long's code); ``o_g`` the assigned goal in polar coordinates (distance [m], heading
  [rad]); ``o_v`` the robot's current (v [m/s], w [rad/s]);
* privileged state for the classical controllers only (``s_pose`` (x, y, yaw), ``s_goal``
  assigned goal (x, y), ``s_vel`` (v, w), ``s_parked``, ``s_bounds`` arena (xmin, xmax, ymin,
  ymax)): the learned baselines never read these keys;
* Long et al.'s reward r = r_g + r_c + r_w (:func:`navigation_reward`; constants as recalled in
  ``docs/baselines-reference.md``), reported with those term names.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from gymnasium import spaces

from mrtanav.env.assignment import MODES, assign_goals, distance_costs
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.observation import goal_polar
from mrtanav.env.task import StackSpec, StepRules, Task, TaskEnv, TaskSpec, register_task
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.utils.config import spec
from mrtanav.utils.state import load_tensors

LIDAR_CENTRE = 0.5  # o_z = range / lidar_norm - 0.5, in [-0.5, 0.5] like Long et al.'s scan


@dataclass(frozen=True)
class NavigationRewardConfig:
    """Long et al. (2018) reward constants, r = r_g + r_c + r_w (their reward as recalled in
    ``docs/baselines-reference.md``; not an equation of the paper reproduced here)."""

    r_arrival: float = spec(15.0, range=(0.0, 1e6), doc="r_g on reaching the goal")
    w_g: float = spec(2.5, range=(0.0, 1e6), doc="r_g = w_g (d_prev - d) otherwise [per m]")
    r_collision: float = spec(-15.0, range=(-1e6, 0.0), doc="r_c on a collision")
    w_w: float = spec(-0.1, range=(-1e6, 0.0), doc="r_w = w_w |w| when |w| > w_threshold")
    w_threshold: float = spec(0.7, range=(0.0, 100.0), doc="rad/s")


def navigation_terms(d: torch.Tensor, d_prev: torch.Tensor, reached: torch.Tensor, collided: torch.Tensor,
                     w: torch.Tensor, cfg: NavigationRewardConfig) -> dict[str, torch.Tensor]:
    """Long et al.'s per-robot reward terms (B, N).

    r_g = ``r_arrival`` on arrival, else ``w_g`` (d_prev - d) (progress towards the assigned goal);
    r_c = ``r_collision`` on a collision; r_w = ``w_w`` |w| when |w| > ``w_threshold`` [rad/s].
    """
    r_g = torch.where(reached, torch.full_like(d, cfg.r_arrival), cfg.w_g * (d_prev - d))
    r_c = torch.where(collided, cfg.r_collision, 0.0)
    r_w = torch.where(w.abs() > cfg.w_threshold, cfg.w_w * w.abs(), 0.0)
    return {"r_g": r_g, "r_c": r_c, "r_w": r_w}


def navigation_reward(d: torch.Tensor, d_prev: torch.Tensor, reached: torch.Tensor, collided: torch.Tensor,
                      w: torch.Tensor, cfg: NavigationRewardConfig) -> torch.Tensor:
    """r = r_g + r_c + r_w (B, N), see :func:`navigation_terms`."""
    t = navigation_terms(d, d_prev, reached, collided, w, cfg)
    return t["r_g"] + t["r_c"] + t["r_w"]


def check_continuous_actions(actions: Any, B: int, N: int, device: torch.device) -> torch.Tensor:
    """Finite float actions (B, N, 2) in [-1, 1] (normalised v, w), or ``ValueError``."""
    if isinstance(actions, np.ndarray):
        actions = torch.from_numpy(actions)
    if not isinstance(actions, torch.Tensor) or not actions.dtype.is_floating_point:
        raise ValueError(f"continuous actions must be a float tensor of shape ({B}, {N}, 2), got "
                         f"{type(actions).__name__} {getattr(actions, 'dtype', '')}")
    if tuple(actions.shape) != (B, N, 2):
        raise ValueError(f"actions must have shape ({B}, {N}, 2) = (envs, robots, [linear, angular]), "
                         f"got {tuple(actions.shape)}")
    actions = actions.to(device, torch.float32)
    if not bool(torch.isfinite(actions).all()):
        raise ValueError("continuous actions must be finite (got NaN or inf)")
    lo, hi = float(actions.min()), float(actions.max())
    if lo < -1.0 - 1e-5 or hi > 1.0 + 1e-5:
        raise ValueError(f"continuous actions must lie in [-1, 1] (normalised v, w), got [{lo:.4g}, {hi:.4g}]")
    return actions.clamp(-1.0, 1.0)


@register_task
class NavigationTask(Task):
    """Pre-assigned goals, Long et al.'s observation and reward, continuous actions (module doc)."""

    name = "navigation"
    reward_terms = ("r_g", "r_c", "r_w")
    continuous = True

    def __init__(self, scenario, num_envs: int, device: torch.device, assignment: str = "index",
                 reward: NavigationRewardConfig | None = None, frames: int = 3):
        if assignment not in MODES:
            raise ValueError(f"assignment {assignment!r} is not one of {list(MODES)}")
        if not isinstance(frames, int) or not 1 <= frames <= scenario.observation.q:
            raise ValueError(f"frames must be an integer in [1, q = {scenario.observation.q}], got {frames!r}")
        super().__init__(scenario, num_envs, device)
        self.assignment, self.n_frames = assignment, frames
        self.reward_cfg = reward or NavigationRewardConfig()
        a = scenario.geometry.arena
        self._bounds = torch.tensor([a.xmin, a.xmax, a.ymin, a.ymax], device=device)
        self._scale = torch.tensor([scenario.robot.v_scale, scenario.robot.w_scale], device=device)
        self.assigned = torch.arange(self.N, device=device).expand(num_envs, self.N).clone()
        g, o = scenario.geometry, scenario.obstacles
        self.n_circles = len(g.circles) + o.count + len(g.movers)  # s_circles: static ones, then the movers
        self.n_boxes = len(g.boxes) + o.boxes
        self.d_prev = torch.zeros(num_envs, self.N, device=device)

    def spaces(self) -> tuple[spaces.Dict, spaces.Space]:
        n, beams = self.n_frames, self.cfg.lidar.beams
        big = np.float32(1e6)
        obs = spaces.Dict({
            "o_z": spaces.Box(-LIDAR_CENTRE, self.cfg.lidar.range_max / self.cfg.observation.lidar_norm - LIDAR_CENTRE,
                              (n, beams), np.float32),
            "o_g": spaces.Box(np.array([0, -np.pi], np.float32), np.array([big, np.pi], np.float32)),
            "o_v": spaces.Box(-big, big, (2,), np.float32),
            "s_pose": spaces.Box(-big, big, (3,), np.float32), "s_goal": spaces.Box(-big, big, (2,), np.float32),
            "s_vel": spaces.Box(-big, big, (2,), np.float32), "s_parked": spaces.Box(0, 1, (), np.float32),
            "s_bounds": spaces.Box(-big, big, (4,), np.float32),
            # worlds with obstacles only: circles (x, y, r, vx, vy; r = 0: none) and boxes (cx, cy, hx, hy)
            **({"s_circles": spaces.Box(-big, big, (self.n_circles, 5), np.float32)} if self.n_circles else {}),
            **({"s_boxes": spaces.Box(-big, big, (self.n_boxes, 4), np.float32)} if self.n_boxes else {})})
        return obs, spaces.Box(-1.0, 1.0, (2,), np.float32)

    def stacks(self) -> dict[str, StackSpec]:
        return {"lidar": StackSpec(self.n_frames, pad="repeat")}

    def frames(self, env: TaskEnv, scan: torch.Tensor, idx: torch.Tensor | None,
               rules: StepRules | None = None) -> dict[str, torch.Tensor]:
        return {"lidar": scan}

    def decode_actions(self, actions: Any) -> torch.Tensor:
        return check_continuous_actions(actions, self.B, self.N, self.device)

    def allowed_goals(self, env: TaskEnv) -> torch.Tensor:
        return torch.nn.functional.one_hot(self.assigned, self.G).bool()

    def _goal_distance(self, poses: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
        """Distance (B, N) of every robot to its assigned goal."""
        g = torch.gather(goals, 1, self.assigned.unsqueeze(-1).expand(-1, -1, 2))
        return (g - poses[..., :2]).norm(dim=-1)

    def reset(self, env: TaskEnv, mask: torch.Tensor) -> None:
        """Pre-assign goals in the environments ``mask`` (B,) from their start poses."""
        idx = mask.nonzero().squeeze(-1)  # only the environments that start an episode
        if idx.numel():
            cost = distance_costs(env.sim.poses[idx], env.schedule.goals[idx])
            self.assigned = self.assigned.index_copy(0, idx, assign_goals(cost, self.assignment))
        d = self._goal_distance(env.sim.poses, env.schedule.goals)
        self.d_prev = torch.where(mask.unsqueeze(-1), d, self.d_prev)

    def reward(self, env: TaskEnv, rules: StepRules, commands: torch.Tensor) -> dict[str, torch.Tensor]:
        d = self._goal_distance(env.sim.poses, env.schedule.goals)
        terms = navigation_terms(d, self.d_prev, rules.reached, rules.collided, commands[..., 1] * self._scale[1],
                                 self.reward_cfg)
        self.d_prev = d
        return terms

    def observe(self, env: TaskEnv) -> dict[str, torch.Tensor]:
        poses, goals = env.sim.poses, env.schedule.goals
        b, n = poses.shape[:2]
        dist, heading = goal_polar(env.obs_poses, goals)  # as the robot observes it (realism: with pose noise)
        pick = self.assigned.unsqueeze(-1)
        o_g = torch.stack((dist.gather(-1, pick).squeeze(-1), heading.gather(-1, pick).squeeze(-1)), -1)
        o_v = env.prev_action * self._scale
        goal_xy = torch.gather(goals, 1, pick.expand(-1, -1, 2))
        out = {"o_z": env.stacks["lidar"] - LIDAR_CENTRE, "o_g": o_g, "o_v": o_v, "s_pose": poses.clone(),
               "s_goal": goal_xy, "s_vel": o_v.clone(), "s_parked": (env.parked_goal >= 0).float(),
               "s_bounds": self._bounds.expand(b, n, 4).clone()}
        sim = env.sim
        if self.n_circles:  # privileged: every obstacle, for the classical controllers (ORCA)
            still = torch.zeros_like(sim.circles[..., :2])
            static = torch.cat((sim.circles * sim.circle_valid.unsqueeze(-1), still), -1)
            movers = torch.cat((sim.mover_pos, sim.mover_radius.expand(b, -1).unsqueeze(-1), sim.mover_vel), -1)
            out["s_circles"] = torch.cat((static, movers), 1).unsqueeze(1).expand(b, n, -1, 5).clone()
        if self.n_boxes:
            out["s_boxes"] = sim.boxes.expand(b, -1, 4).unsqueeze(1).expand(b, n, -1, 4).clone()
        return out

    def step_info(self, env: TaskEnv) -> dict[str, torch.Tensor]:
        return {"assigned": self.assigned.clone()}

    def episode_info(self, env: TaskEnv, idx: torch.Tensor) -> dict[str, torch.Tensor]:
        return {"assigned": self.assigned[idx].clone()}

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {"assigned": self.assigned.clone(), "d_prev": self.d_prev.clone()}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        load_tensors(self, "task", ("assigned", "d_prev"), state)


class NavigationVecEnv(BatchedEnv):
    """The driver running :class:`~mrtanav.env.tasks.navigation.NavigationTask` (pre-assigned goals)."""

    def __init__(self, scenario: ScenarioConfig, num_envs: int = 1, device: str | torch.device = "cpu",
                 seed: int | None = None, assignment: str = "index", reward: NavigationRewardConfig | None = None,
                 frames: int = 3, compile: bool | None = None, auto_reset: bool = True):
        spec = TaskSpec("navigation", {"assignment": assignment, "reward": reward, "frames": frames})
        super().__init__(scenario, num_envs, device, seed=seed, auto_reset=auto_reset, compile=compile, task=spec)
