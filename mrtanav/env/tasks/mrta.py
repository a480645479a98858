"""The paper's task (Sec. 3-4): every robot picks a unique goal while it drives there.

Observation O = [o_e, o_o, o_l, o_aux] (Sec. 4.1.1), actions two K-way class indices (Eq. 3-4),
reward r = r_d + r_col + r_o + r_t (Eq. 5-13; the authors' fixes in ``docs/fidelity.md``).
Option ``privileged: true`` appends the true world state as ``s_*`` keys
(:mod:`mrtanav.env.privileged`) for the centralised ``expert``; learned policies never read them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces

import mrtanav.env.observation as obs_mod
from mrtanav.env.privileged import privileged_obs, privileged_spaces
from mrtanav.env.reward import collision_reward, other_robot_reward, progress_reward, time_reward
from mrtanav.env.spaces import action_space, observation_space
from mrtanav.env.task import StackSpec, StepRules, Task, TaskEnv, register_task


def action_values(actions: torch.Tensor, K: int) -> torch.Tensor:
    """Eq. (3)-(4): class index a in [0, K) -> c = (2a + 1)/K - 1 in (-1, 1)."""
    return (2.0 * actions.to(torch.float32) + 1.0) / K - 1.0


def check_index_actions(actions: Any, B: int, N: int, K: int, device: torch.device) -> torch.Tensor:
    """Integer class indices (B, N, 2) in [0, K), or ``ValueError`` saying what is wrong."""
    if isinstance(actions, np.ndarray):
        actions = torch.from_numpy(actions)
    if not isinstance(actions, torch.Tensor):
        raise ValueError(f"actions must be an integer tensor of shape ({B}, {N}, 2), got {type(actions).__name__}")
    if tuple(actions.shape) != (B, N, 2):
        raise ValueError(f"actions must have shape ({B}, {N}, 2) = (envs, robots, [linear, angular]), "
                         f"got {tuple(actions.shape)}")
    if actions.dtype.is_floating_point or actions.dtype.is_complex or actions.dtype == torch.bool:
        raise ValueError(f"actions must be integer class indices in [0, {K}), got dtype {actions.dtype} "
                         "(NaN and fractional values are not actions)")
    actions = actions.to(device)
    lo, hi = int(actions.min()), int(actions.max())
    if lo < 0 or hi >= K:
        raise ValueError(f"action indices must lie in [0, {K}), got values in [{lo}, {hi}]")
    return actions


@register_task
class MRTATask(Task):
    """The paper's MRTA task; G >= N goals (G = N in the paper), any robot may claim any free goal."""

    name = "mrta"
    reward_terms = ("r_d", "r_col", "r_o", "r_t")

    def __init__(self, scenario, num_envs: int, device: torch.device, privileged: bool = False):
        super().__init__(scenario, num_envs, device)
        self.privileged = bool(privileged)
        self.K = scenario.task.K
        self.d_min = torch.zeros(num_envs, self.N, device=device)  # nearest-goal distance before the step
        self.free_progress = scenario.reward.progress_goal == "nearest_free"
        if self.free_progress:  # every goal's distance before the step (B, N, G)
            self.prev_dist = torch.zeros(num_envs, self.N, self.G, device=device)

    def spaces(self) -> tuple[spaces.Dict, spaces.Space]:
        obs = observation_space(self.cfg)
        if self.privileged:
            g, o = self.cfg.geometry, self.cfg.obstacles
            obs = spaces.Dict({**obs.spaces, **privileged_spaces(self.cfg, self.G, len(g.circles) + o.count
                                                                 + len(g.movers), len(g.boxes) + o.boxes)})
        return obs, action_space(self.cfg)

    def stacks(self) -> dict[str, StackSpec]:
        q = self.cfg.observation.q
        return {"goal": StackSpec(q), "lidar": StackSpec(q)}

    def frames(self, env: TaskEnv, scan: torch.Tensor, idx: torch.Tensor | None,
               rules: StepRules | None = None) -> dict[str, torch.Tensor]:
        if rules is not None and env.obs_poses is env.sim.poses:  # after a step, no pose noise: the
            dist, heading = rules.dist, rules.heading  # distances the rules computed at the same poses
        else:  # the poses the robots observe (realism.pose_noise_std: with their error)
            dist, heading = obs_mod.goal_polar(env.obs_poses, env.schedule.goals)
        if idx is not None:
            dist, heading = dist[idx], heading[idx]
        return {"goal": obs_mod.goal_frame(dist, heading, self.cfg.observation), "lidar": scan}

    def decode_actions(self, actions: Any) -> torch.Tensor:
        return action_values(check_index_actions(actions, self.B, self.N, self.K, self.device), self.K)

    def reset(self, env: TaskEnv, mask: torch.Tensor) -> None:
        dist, _ = obs_mod.goal_polar(env.sim.poses, env.schedule.goals)
        self.d_min = torch.where(mask.unsqueeze(-1), dist.amin(-1), self.d_min)
        if self.free_progress:
            self.prev_dist = torch.where(mask.view(-1, 1, 1), dist, self.prev_dist)

    def _progress(self, env: TaskEnv, rules: StepRules) -> torch.Tensor:
        """r_d (Eq. 6-7). ``progress_goal: nearest_free``: toward the nearest goal that no parked
        robot holds, measured on that goal's own distance before and after the step (so a goal
        taken by another robot changes the target without a jump in the reward)."""
        cfg = self.cfg.reward
        if not self.free_progress:
            return progress_reward(rules.dist.amin(-1), self.d_min, rules.reached, env.dt, cfg)
        held = torch.nn.functional.one_hot(env.parked_goal.clamp_min(0), self.G).bool()
        held = (held & (env.parked_goal >= 0).unsqueeze(-1)).any(1)  # (B, G)
        target = rules.dist.masked_fill(held.unsqueeze(1), float("inf")).argmin(-1, keepdim=True)  # (B, N, 1)
        d_now = rules.dist.gather(-1, target).squeeze(-1)
        d_prev = self.prev_dist.gather(-1, target).squeeze(-1)
        self.prev_dist = rules.dist
        return progress_reward(d_now, d_prev, rules.reached, env.dt, cfg)

    def reward(self, env: TaskEnv, rules: StepRules, commands: torch.Tensor) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        d_min = rules.dist.amin(-1)
        terms = {
            "r_d": self._progress(env, rules),
            "r_col": collision_reward(rules.collided, cfg.reward),
            "r_o": other_robot_reward(env.sim.poses, env.schedule.goals, rules.dist, cfg.reward),
            "r_t": time_reward(env.time_s, env.T_max, cfg.reward).unsqueeze(-1).expand(self.B, self.N),
        }
        self.d_min = d_min
        return terms

    def observe(self, env: TaskEnv) -> dict[str, torch.Tensor]:
        t_norm = env.t.float() * env.dt / env.T_max
        obs = obs_mod.build_observation(env.stacks["goal"], env.stacks["lidar"], t_norm, env.prev_action,
                                        env.sim.other_idx)
        return {**obs, **privileged_obs(env)} if self.privileged else obs

    def observe_envs(self, env: TaskEnv, idx: torch.Tensor, obs: dict[str, torch.Tensor]
                     ) -> dict[str, torch.Tensor]:
        """Only the reset environments' rows are rebuilt, in place: ``obs`` was made this step
        (``o_o`` by this step's gather, ``o_e`` / ``o_l`` are the current frame stacks)."""
        t_norm = env.t[idx].float() * env.dt / env.T_max
        fresh = obs_mod.build_observation(env.stacks["goal"][idx], env.stacks["lidar"][idx], t_norm,
                                          env.prev_action[idx], env.sim.other_idx)
        for k, v in fresh.items():
            obs[k][idx] = v
        return {**obs, **privileged_obs(env)} if self.privileged else obs

    def _state_keys(self) -> tuple[str, ...]:
        return ("d_min", "prev_dist") if self.free_progress else ("d_min",)

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {k: getattr(self, k).clone() for k in self._state_keys()}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        from mrtanav.utils.state import load_tensors

        load_tensors(self, "task", self._state_keys(), state)
