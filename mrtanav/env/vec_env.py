"""The batched MRTA environment: B environments x N robots stepped as tensors (paper Sec. 3-5)."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from mrtanav.env import observation as obs_mod
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT, EpisodeTracker
from mrtanav.env.goals import GoalSchedule
from mrtanav.env.reward import collision_reward, other_robot_reward, progress_reward, time_reward
from mrtanav.env.rules import collisions, episode_category, reach_goals
from mrtanav.env.spaces import action_space, observation_space
from mrtanav.sim.world import Simulator
from mrtanav.utils.state import generator_state, load_tensor_state, tensor_state


def action_values(actions: torch.Tensor, K: int) -> torch.Tensor:
    """Eq. (3)-(4): class index a in [0, K) -> c = (2a + 1)/K - 1 in (-1, 1)."""
    return (2.0 * actions.to(torch.float32) + 1.0) / K - 1.0


class MRTAVecEnv:
    """N robots, N goals, in B independent worlds, auto-reset.

    ``reset()`` -> (obs, info); ``step(actions)`` with an integer tensor (B, N, 2) -> (obs, reward
    (B, N), terminated (B,), truncated (B,), info). Robots parked on a goal take no further actions
    (their entries are ignored) and get zero reward: ``info["active"]`` (B, N) marks the robots whose
    reward and action counted this step, ``info["robot_done"]`` (B, N) those whose own trajectory
    ended (parked, or the episode ended). Timeouts are reported as ``truncated``. When environments
    finish, ``info["done_envs"]`` holds their indices, ``info["final_obs"]`` their last observation,
    ``info["final_poses"]`` the robots' last poses and ``info["episode"]`` their summary (see
    :class:`EpisodeTracker`); they are reset at once
    (``auto_reset=False`` leaves them for an explicit ``reset()``). ``compile=True`` compiles the
    lidar ray cast with ``torch.compile`` (one-off cost of ~30 s; worth it for long runs).

    ``continuous=True`` takes float actions (B, N, 2) in [-1, 1] instead of class indices: the
    normalised (v, w) command, scaled by ``robot.v_scale`` / ``w_scale`` (used by the navigation
    baselines, :mod:`mrtanav.env.navigation`). ``goal_mask`` (B, N, G) bool, when set, restricts
    the goals each robot may park on (pre-assigned goals); ``None`` (the paper) allows every goal.
    """

    def __init__(self, scenario: ScenarioConfig, num_envs: int = 1, device: str | torch.device = "cpu",
                 seed: int | None = None, auto_reset: bool = True, compile: bool = False,
                 continuous: bool = False):
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.cfg, self.B, self.N = scenario, num_envs, scenario.n_robots
        self.device = torch.device(device)
        self.auto_reset = auto_reset
        self.continuous = bool(continuous)
        self.goal_mask: torch.Tensor | None = None
        self.K, self.dt, self.T_max = scenario.task.K, scenario.task.dt, scenario.task.T_max
        self.max_steps = int(round(self.T_max / self.dt))
        self.single_observation_space = observation_space(scenario)
        self.single_action_space = action_space(scenario)
        self.observation_space, self.action_space = self.single_observation_space, self.single_action_space
        self.generator = torch.Generator(device=self.device)
        self.generator.manual_seed(int(seed) if seed is not None else int(np.random.SeedSequence().entropy % 2**63))
        self.sim = Simulator(num_envs, self.N, scenario.robot, scenario.lidar, scenario.geometry,
                             self.device, max_circles=len(scenario.geometry.circles) + scenario.obstacles.count,
                             compile=compile)
        self.schedule = GoalSchedule(scenario, num_envs, self.device)
        self.tracker = EpisodeTracker(num_envs, self.N, self.device)
        self._started = False

    # --------------------------------------------------------------- state view
    @property
    def poses(self) -> torch.Tensor:
        """Robot poses (B, N, 3): x, y [m], yaw [rad] (a copy)."""
        return self.sim.poses.clone()

    @property
    def goals(self) -> torch.Tensor:
        """Goal positions (B, N, 2) [m] (a copy)."""
        return self.schedule.goals.clone()

    @property
    def parked(self) -> torch.Tensor:
        """Robots standing on a goal (B, N) (a copy)."""
        return (self.parked_goal >= 0).clone()

    # ------------------------------------------------------------------- reset
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, torch.Tensor], dict[str, Any]]:
        """Start a new episode in every environment.

        The first reset, and any reset with a ``seed``, draws new goals everywhere; later resets
        follow the goal schedule (new goals only where the last episode was a full success or
        ``E_g`` episodes were played), as auto-reset does.
        """
        fresh = seed is not None or not self._started
        if seed is not None:
            self.generator.manual_seed(int(seed))
            self.sim.lidar.load_state_dict({"pool": None, "pool_age": 0})
        b, n, g, dev = self.B, self.N, self.N, self.device
        q, beams = self.cfg.observation.q, self.cfg.lidar.beams
        self.t = torch.zeros(b, dtype=torch.long, device=dev)
        self.parked_goal = torch.full((b, n), -1, dtype=torch.long, device=dev)
        self.prev_action = torch.zeros(b, n, 2, device=dev)
        self.start_poses = torch.zeros(b, n, 3, device=dev)
        self._d_min = torch.zeros(b, n, device=dev)  # nearest-goal distance before the step (Eq. 6)
        self.goal_stack = torch.zeros(b, n, q, 2, g, device=dev)
        self.lidar_stack = torch.zeros(b, n, q, beams, device=dev)
        self.tracker.reset(torch.ones(b, dtype=torch.bool, device=dev))
        everything = torch.ones(b, dtype=torch.bool, device=dev)
        if fresh:
            self.schedule.episodes_with_goals.zero_()
        self._reset_envs(everything, everything if fresh else self._pending_goals)
        self._pending_goals = torch.zeros(b, dtype=torch.bool, device=dev)
        self._started = True
        return self._obs(), {"combo": self.schedule.combo.clone()}

    def _reset_envs(self, mask: torch.Tensor, new_goals: torch.Tensor) -> None:
        sched = self.schedule
        if sched.fixed_starts is not None:
            starts = sched.draw_starts(mask, self.generator)
            sched.draw_goals(new_goals, self.generator, starts)
        else:
            sched.draw_goals(new_goals, self.generator, None)
            starts = sched.draw_starts(mask, self.generator)
        if self.cfg.obstacles.count > 0:
            base = len(self.cfg.geometry.circles)
            circles, valid = self.sim.circles.clone(), self.sim.circle_valid.clone()
            circles[:, base:] = sched.obstacles
            valid[:, base:] = True
            self.sim.set_circles(new_goals, circles, valid)
        self.sim.reset_envs(mask, starts)
        self.start_poses = torch.where(mask.view(-1, 1, 1), starts, self.start_poses)
        self.t = self.t.masked_fill(mask, 0)
        self.parked_goal = self.parked_goal.masked_fill(mask.unsqueeze(-1), -1)
        self.prev_action = self.prev_action.masked_fill(mask.view(-1, 1, 1), 0.0)
        self.tracker.reset(mask)
        dist, heading = obs_mod.goal_polar(self.sim.poses, sched.goals)
        self._d_min = torch.where(mask.unsqueeze(-1), dist.min(-1).values, self._d_min)
        idx = mask.nonzero().squeeze(-1)
        frame = obs_mod.goal_frame(dist[idx], heading[idx], self.cfg.observation)
        obs_mod.reset_stack_(self.goal_stack, idx, frame)
        scan = self.sim.scan(self.generator, env_idx=idx) / self.cfg.observation.lidar_norm
        obs_mod.reset_stack_(self.lidar_stack, idx, scan)

    def observe(self) -> dict[str, torch.Tensor]:
        """The current observation (what the last ``reset``/``step`` returned)."""
        if not self._started:
            raise RuntimeError("call reset() before observe()")
        return self._obs()

    def _obs(self) -> dict[str, torch.Tensor]:
        t_norm = self.t.float() * self.dt / self.T_max
        return obs_mod.build_observation(self.goal_stack, self.lidar_stack, t_norm, self.prev_action,
                                         self.sim.other_idx)

    # -------------------------------------------------------------------- step
    def _check_actions(self, actions: Any) -> torch.Tensor:
        if isinstance(actions, np.ndarray):
            actions = torch.from_numpy(actions)
        if self.continuous:
            return self._check_continuous(actions)
        if not isinstance(actions, torch.Tensor):
            raise ValueError(f"actions must be an integer tensor of shape ({self.B}, {self.N}, 2), "
                             f"got {type(actions).__name__}")
        if tuple(actions.shape) != (self.B, self.N, 2):
            raise ValueError(f"actions must have shape ({self.B}, {self.N}, 2) = (envs, robots, "
                             f"[linear, angular]), got {tuple(actions.shape)}")
        if actions.dtype.is_floating_point or actions.dtype.is_complex or actions.dtype == torch.bool:
            raise ValueError(f"actions must be integer class indices in [0, {self.K}), got dtype "
                             f"{actions.dtype} (NaN and fractional values are not actions)")
        actions = actions.to(self.device)
        lo, hi = int(actions.min()), int(actions.max())
        if lo < 0 or hi >= self.K:
            raise ValueError(f"action indices must lie in [0, {self.K}), got values in [{lo}, {hi}]")
        return actions

    def _check_continuous(self, actions: Any) -> torch.Tensor:
        if not isinstance(actions, torch.Tensor) or not actions.dtype.is_floating_point:
            raise ValueError(f"continuous actions must be a float tensor of shape ({self.B}, {self.N}, 2), got "
                             f"{type(actions).__name__} {getattr(actions, 'dtype', '')}")
        if tuple(actions.shape) != (self.B, self.N, 2):
            raise ValueError(f"actions must have shape ({self.B}, {self.N}, 2) = (envs, robots, "
                             f"[linear, angular]), got {tuple(actions.shape)}")
        actions = actions.to(self.device, torch.float32)
        if not bool(torch.isfinite(actions).all()):
            raise ValueError("continuous actions must be finite (got NaN or inf)")
        lo, hi = float(actions.min()), float(actions.max())
        if lo < -1.0 - 1e-5 or hi > 1.0 + 1e-5:
            raise ValueError(f"continuous actions must lie in [-1, 1] (normalised v, w), got [{lo:.4g}, {hi:.4g}]")
        return actions.clamp(-1.0, 1.0)

    def step(self, actions: Any) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor,
                                          torch.Tensor, dict[str, Any]]:
        if not self._started:
            raise RuntimeError("call reset() before step()")
        actions = self._check_actions(actions)  # raises before any state changes
        cfg, task, sched = self.cfg, self.cfg.task, self.schedule
        active = self.parked_goal < 0  # robots acting this step (B, N)
        c = actions if self.continuous else action_values(actions, self.K)
        c = c.masked_fill(~active.unsqueeze(-1), 0.0)
        xy_before = self.sim.poses[..., :2]
        self.sim.step(c[..., 0] * cfg.robot.v_scale, c[..., 1] * cfg.robot.w_scale, self.dt, frozen=~active)
        self.t = self.t + 1
        self.prev_action = c
        poses = self.sim.poses
        dist, heading = obs_mod.goal_polar(poses, sched.goals)

        # Goal reached and parking (Eq. 7); collisions of the robots still moving (Eq. 8-9)
        held = torch.nn.functional.one_hot(self.parked_goal.clamp_min(0), self.N).bool()
        claimed = (held & ~active.unsqueeze(-1)).any(1)  # (B, G) goals a parked robot stands on
        reached, goal = reach_goals(dist, active, claimed, task.goal_radius, self.goal_mask)
        self.parked_goal = torch.where(reached, goal, self.parked_goal)
        parked = self.parked_goal >= 0
        robot_cat = collisions(self.sim.surface_distance(), self.sim.robot_distances(), parked,
                               active & ~reached, task.wall_factor * task.R, task.robot_factor * task.R)
        collided = robot_cat > 0

        # Reward, Eq. (5)-(13): every term for every robot that acted this step
        time_s = self.t.float() * self.dt
        d_min = dist.min(-1).values
        terms = {
            "r_d": progress_reward(d_min, self._d_min, reached, self.dt, cfg.reward),
            "r_col": collision_reward(collided, cfg.reward),
            "r_o": other_robot_reward(poses, sched.goals, dist, cfg.reward),
            "r_t": time_reward(time_s, self.T_max, cfg.reward).unsqueeze(-1).expand(self.B, self.N),
        }
        terms = {k: v * active for k, v in terms.items()}
        reward = terms["r_d"] + terms["r_col"] + terms["r_o"] + terms["r_t"]
        self._d_min = d_min

        # Episode end: any collision, all parked, or T_max
        any_col = collided.any(-1)
        all_parked = parked.all(-1)
        terminated = any_col | all_parked
        truncated = (self.t >= self.max_steps) & ~terminated
        done = terminated | truncated
        step_len = (poses[..., :2] - xy_before).norm(dim=-1)
        self.tracker.add(reward, terms, step_len, reached, self.t, robot_cat)

        self.goal_stack = obs_mod.push_frame(self.goal_stack, obs_mod.goal_frame(dist, heading, cfg.observation))
        scan = self.sim.scan(self.generator) / cfg.observation.lidar_norm
        self.lidar_stack = obs_mod.push_frame(self.lidar_stack, scan)
        obs = self._obs()
        info: dict[str, Any] = {
            "active": active, "reached": reached, "parked": parked, "goal": goal,
            "collision": robot_cat, "robot_done": active & (reached | done.unsqueeze(-1)),
            "reward_terms": terms, "time_s": time_s,
        }
        done_idx = done.nonzero().squeeze(-1)
        if done_idx.numel() > 0:
            outcome = torch.where(any_col, COLLISION, torch.where(all_parked, SUCCESS, TIMEOUT))
            info["done_envs"] = done_idx
            info["final_obs"] = {k: v[done_idx] for k, v in obs.items()}
            info["final_poses"] = poses[done_idx].clone()
            info["episode"] = self.tracker.summary(
                done_idx, outcome, episode_category(robot_cat), self.t, self.dt, self.parked_goal,
                self.start_poses, sched.goals, sched.combo)
            new_goals = sched.end_episodes(done, all_parked & ~any_col)
            if self.auto_reset:
                self._reset_envs(done, new_goals)
                obs = self._obs()
            else:
                self._pending_goals = self._pending_goals | new_goals
        return obs, reward, terminated, truncated, info

    # -------------------------------------------------------------- snapshot
    def state_dict(self) -> dict[str, torch.Tensor]:
        """Everything that determines the next steps (world, goals, stacks, trackers, RNG), as
        tensors, for exact resume of training. Restore with :meth:`load_state_dict`."""
        if not self._started:
            raise RuntimeError("call reset() before state_dict()")
        state = {**tensor_state(self, "env"), **tensor_state(self.sim, "sim"),
                 **tensor_state(self.schedule, "schedule"), **tensor_state(self.tracker, "tracker"),
                 "rng.env": generator_state(self.generator)}
        lidar = self.sim.lidar.state_dict()
        state["lidar.pool_age"] = torch.tensor(int(lidar["pool_age"]))
        if lidar["pool"] is not None:
            state["lidar.pool"] = lidar["pool"].clone()
        return state

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """Restore a :meth:`state_dict` taken from an env of the same scenario and size."""
        if not self._started:
            self.reset()  # creates the per-episode tensors so that names and shapes can be checked
        for prefix, obj in (("env", self), ("sim", self.sim), ("schedule", self.schedule),
                            ("tracker", self.tracker)):
            load_tensor_state(obj, prefix, state)
        self.generator.set_state(state["rng.env"].clone())
        pool = state.get("lidar.pool")
        self.sim.lidar.load_state_dict({"pool": None if pool is None else pool.to(self.device).clone(),
                                        "pool_age": int(state["lidar.pool_age"])})

    def close(self) -> None:
        """Nothing to release (kept for the Gymnasium-style API)."""
