"""Navigation with pre-assigned goals: the task the navigation-only baselines solve (Sec. 2, 5.3).

Long et al. (2018), Fan et al. (2020) and the classical pipelines do not allocate: each robot is
given one goal before the episode (centralised, :mod:`mrtanav.env.assignment`) and may only park
on that one. :class:`NavigationVecEnv` wraps :class:`~mrtanav.env.vec_env.MRTAVecEnv` (same world,
episode rules, collision categories and episode summaries, so the evaluation protocol and metrics
apply unchanged) and adds

* the pre-assignment, redone whenever an episode starts (``index``, ``hungarian``, ``minmax`` or
  ``greedy`` on straight-line start-goal distances);
* continuous actions: normalised (v, w) in [-1, 1]^2, scaled by the robot's ``v_scale`` /
  ``w_scale``;
* Long et al.'s observation: ``o_z`` the last ``frames`` (q = 3) lidar scans, range / 3.5 m - 0.5
  (centred like Long's range / 6 - 0.5; earlier frames of a new episode repeat its first scan, as
  in Long's code); ``o_g`` the assigned goal in polar coordinates (distance [m], heading [rad]);
  ``o_v`` the robot's current (v [m/s], w [rad/s]);
* privileged state for the classical controllers only (``s_pose`` (x, y, yaw), ``s_goal`` assigned
  goal (x, y), ``s_vel`` (v, w), ``s_parked``, ``s_bounds`` arena (xmin, xmax, ymin, ymax)): the
  learned baselines never read these keys;
* Long et al.'s reward (:func:`navigation_reward`) as the returned reward.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch

from mrtanav.env.assignment import MODES, assign_goals, distance_costs
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.observation import goal_polar
from mrtanav.env.vec_env import MRTAVecEnv
from mrtanav.utils.config import spec

LIDAR_CENTRE = 0.5  # o_z = range / lidar_norm - 0.5, in [-0.5, 0.5] like Long et al.'s scan


@dataclass(frozen=True)
class NavigationRewardConfig:
    """Long et al. (2018) reward constants, r = r_g + r_c + r_w (their reward, as recalled in
    ``../shared/reference/baselines.md`` 1.4; not an equation of the paper reproduced here)."""

    r_arrival: float = spec(15.0, range=(0.0, 1e6), doc="r_g on reaching the goal")
    w_g: float = spec(2.5, range=(0.0, 1e6), doc="r_g = w_g (d_prev - d) otherwise [per m]")
    r_collision: float = spec(-15.0, range=(-1e6, 0.0), doc="r_c on a collision")
    w_w: float = spec(-0.1, range=(-1e6, 0.0), doc="r_w = w_w |w| when |w| > w_threshold")
    w_threshold: float = spec(0.7, range=(0.0, 100.0), doc="rad/s")


def navigation_reward(d: torch.Tensor, d_prev: torch.Tensor, reached: torch.Tensor, collided: torch.Tensor,
                      w: torch.Tensor, cfg: NavigationRewardConfig) -> torch.Tensor:
    """Long et al.'s per-robot reward (B, N): r_g + r_c + r_w.

    r_g = ``r_arrival`` on arrival, else ``w_g`` (d_prev - d) (progress towards the assigned goal);
    r_c = ``r_collision`` on a collision; r_w = ``w_w`` |w| when |w| > ``w_threshold`` [rad/s].
    """
    r_g = torch.where(reached, torch.full_like(d, cfg.r_arrival), cfg.w_g * (d_prev - d))
    r_c = torch.where(collided, cfg.r_collision, 0.0)
    r_w = torch.where(w.abs() > cfg.w_threshold, cfg.w_w * w.abs(), 0.0)
    return r_g + r_c + r_w


class NavigationVecEnv:
    """B worlds x N robots, each robot driving to its pre-assigned goal (see the module doc).

    Same ``reset``/``step``/``observe``/``state_dict`` API and ``info`` as ``MRTAVecEnv``; ``info``
    also holds ``assigned`` (B, N), the goal index of every robot. ``reward`` is Long et al.'s, and
    ``info["episode"]["return"]`` sums it (the ``return_r_*`` entries stay the paper's terms).
    """

    def __init__(self, scenario: ScenarioConfig, num_envs: int = 1, device: str | torch.device = "cpu",
                 seed: int | None = None, assignment: str = "index", reward: NavigationRewardConfig | None = None,
                 frames: int = 3, compile: bool = False):
        if assignment not in MODES:
            raise ValueError(f"assignment {assignment!r} is not one of {list(MODES)}")
        if not isinstance(frames, int) or not 1 <= frames <= scenario.observation.q:
            raise ValueError(f"frames must be an integer in [1, q = {scenario.observation.q}], got {frames!r}")
        self.env = MRTAVecEnv(scenario, num_envs, device, seed=seed, compile=compile, continuous=True)
        self.cfg, self.B, self.N, self.device = scenario, self.env.B, self.env.N, self.env.device
        self.dt, self.T_max, self.max_steps, self.K = self.env.dt, self.env.T_max, self.env.max_steps, None
        self.assignment, self.frames = assignment, frames
        self.reward_cfg = reward or NavigationRewardConfig()
        a = scenario.geometry.arena
        self._bounds = torch.tensor([a.xmin, a.xmax, a.ymin, a.ymax], device=self.device)
        self._scale = torch.tensor([scenario.robot.v_scale, scenario.robot.w_scale], device=self.device)

    # ------------------------------------------------------------ state view
    @property
    def poses(self) -> torch.Tensor:
        return self.env.poses

    @property
    def goals(self) -> torch.Tensor:
        return self.env.goals

    @property
    def parked(self) -> torch.Tensor:
        return self.env.parked

    @property
    def sim(self):  # noqa: ANN201 - the underlying Simulator (rendering, tests)
        return self.env.sim

    # --------------------------------------------------------------- episode
    def _assign(self, mask: torch.Tensor) -> None:
        """Pre-assign goals in the environments ``mask`` (B,) from their start poses."""
        cost = distance_costs(self.env.sim.poses, self.env.schedule.goals)
        new = assign_goals(cost, self.assignment)
        self.assigned = torch.where(mask.unsqueeze(-1), new, self.assigned)
        self.env.goal_mask = torch.nn.functional.one_hot(self.assigned, self.N).bool()
        d = self._goal_distance(self.env.sim.poses, self.env.schedule.goals)
        self.d_prev = torch.where(mask.unsqueeze(-1), d, self.d_prev)
        self.ret = self.ret.masked_fill(mask.unsqueeze(-1), 0.0)

    def _goal_distance(self, poses: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
        """Distance (B, N) of every robot to its assigned goal."""
        g = torch.gather(goals, 1, self.assigned.unsqueeze(-1).expand(-1, -1, 2))
        return (g - poses[..., :2]).norm(dim=-1)

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, torch.Tensor], dict[str, Any]]:
        _, info = self.env.reset(seed=seed, options=options)
        z = torch.zeros(self.B, self.N, device=self.device)
        self.assigned = torch.arange(self.N, device=self.device).expand(self.B, self.N).clone()
        self.d_prev, self.ret = z.clone(), z.clone()
        self._assign(torch.ones(self.B, dtype=torch.bool, device=self.device))
        return self._obs(), {**info, "assigned": self.assigned.clone()}

    def observe(self) -> dict[str, torch.Tensor]:
        self.env.observe()  # raises before the first reset
        return self._obs()

    def _obs(self) -> dict[str, torch.Tensor]:
        env = self.env
        return self._build(env.lidar_stack, env.t, env.sim.poses, env.schedule.goals, self.assigned,
                           env.prev_action, env.parked_goal >= 0)

    def _build(self, lidar_stack: torch.Tensor, t: torch.Tensor, poses: torch.Tensor, goals: torch.Tensor,
               assigned: torch.Tensor, prev_action: torch.Tensor, parked: torch.Tensor) -> dict[str, torch.Tensor]:
        """The observation of E environments from their state tensors (leading dim E)."""
        b, n, q, beams = lidar_stack.shape
        age = torch.arange(self.frames - 1, -1, -1, device=self.device)  # oldest first
        src = q - 1 - torch.minimum(age.view(1, -1), t.view(-1, 1))  # (E, frames): repeat the first scan
        idx = src.view(b, 1, self.frames, 1).expand(b, n, self.frames, beams)
        o_z = torch.gather(lidar_stack, 2, idx) - LIDAR_CENTRE
        dist, heading = goal_polar(poses, goals)
        pick = assigned.unsqueeze(-1)
        o_g = torch.stack((dist.gather(-1, pick).squeeze(-1), heading.gather(-1, pick).squeeze(-1)), -1)
        o_v = prev_action * self._scale
        goal_xy = torch.gather(goals, 1, pick.expand(-1, -1, 2))
        return {"o_z": o_z, "o_g": o_g, "o_v": o_v, "s_pose": poses.clone(), "s_goal": goal_xy, "s_vel": o_v.clone(),
                "s_parked": parked.float(), "s_bounds": self._bounds.expand(b, n, 4).clone()}

    def step(self, actions: Any) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor,
                                          torch.Tensor, dict[str, Any]]:
        _, _, terminated, truncated, info = self.env.step(actions)
        active = info["active"]
        w = torch.as_tensor(actions, device=self.device)[..., 1].float().clamp(-1.0, 1.0) * self._scale[1]
        # distances at the end of this step: for finished envs, their last poses and the episode's
        # goals (auto-reset has already moved the robots and may have drawn new goals)
        poses, goals = self.env.sim.poses.clone(), self.env.schedule.goals.clone()
        assigned = self.assigned
        done_idx = info.get("done_envs")
        if done_idx is not None:
            poses[done_idx] = info["final_poses"]
            goals[done_idx] = info["episode"]["goals"]
        d = self._goal_distance(poses, goals)
        reward = navigation_reward(d, self.d_prev, info["reached"], info["collision"] > 0, w, self.reward_cfg)
        reward = reward * active
        self.ret = self.ret + reward
        self.d_prev = d
        info["assigned"] = assigned.clone()
        if done_idx is not None:  # the final observation in this env's terms (for bootstrapping)
            ep, fin = info["episode"], info["final_obs"]
            info["final_obs"] = self._build(fin["o_l"], ep["length"], info["final_poses"], ep["goals"],
                                            assigned[done_idx], fin["o_aux"][..., 1:], ep["reached"])
            info["episode"] = {**info["episode"], "return": self.ret[done_idx].clone(),
                               "assigned": assigned[done_idx].clone()}
            mask = torch.zeros(self.B, dtype=torch.bool, device=self.device)
            mask[done_idx] = True
            self._assign(mask)
        return self._obs(), reward, terminated, truncated, info

    # -------------------------------------------------------------- snapshot
    def state_dict(self) -> dict[str, torch.Tensor]:
        state = self.env.state_dict()
        state.update({"nav.assigned": self.assigned.clone(), "nav.d_prev": self.d_prev.clone(),
                      "nav.ret": self.ret.clone()})
        return state

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        if not self.env._started:
            self.reset()
        for key in ("nav.assigned", "nav.d_prev", "nav.ret"):
            if key not in state or state[key].shape != getattr(self, key[4:]).shape:
                raise ValueError(f"state for 'nav' does not match: {key!r} missing or of another shape")
        self.env.load_state_dict({k: v for k, v in state.items() if not k.startswith("nav.")})
        self.assigned = state["nav.assigned"].to(self.device).clone()
        self.d_prev = state["nav.d_prev"].to(self.device).clone()
        self.ret = state["nav.ret"].to(self.device).clone()

    def close(self) -> None:
        self.env.close()
