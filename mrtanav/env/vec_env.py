"""The batched driver: B environments x N robots stepped as tensors (paper Sec. 3-5), any task.

The driver owns what every task shares: the simulator, the goal schedule, time, parking,
auto-reset, the frame stacks the task asks for, the episode tracker, ``final_obs`` and
snapshots. Everything task-specific (observation, action decoding, reward, which goals a robot
may claim) is behind :class:`mrtanav.env.task.Task`.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

import numpy as np
import torch

from mrtanav.env.checks import check_reset_options
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT, EpisodeTracker
from mrtanav.env.goals import GoalSchedule
from mrtanav.env.reachability import reachable
from mrtanav.env.rules import episode_category
from mrtanav.env.task import StepRules, Task, TaskSpec, task_class
from mrtanav.sim.kinematics import wrap_angle
from mrtanav.sim.world import Simulator
from mrtanav.utils.args import check_bool, check_device, check_seed
from mrtanav.utils.config import ConfigError
from mrtanav.utils.memory import check_fits, env_bytes
from mrtanav.utils.state import check_finite, check_tensors, generator_state, prefixed, section

__all__ = ["BatchedEnv", "MRTAVecEnv", "make_env"]


def push_frame(stack: torch.Tensor, frame: torch.Tensor) -> torch.Tensor:
    """New stack (B, N, q, ...) with ``frame`` (B, N, ...) appended as the newest (last) frame.

    Returns a fresh tensor, so observations handed out earlier are never modified.
    """
    return torch.cat((stack[:, :, 1:], frame.unsqueeze(2)), dim=2)


class BatchedEnv:
    """N robots, G >= N goals, in B independent worlds, auto-reset, running one task.

    ``reset()`` -> (obs, info); ``step(actions)`` -> (obs, reward (B, N), terminated (B,),
    truncated (B,), info). The action format is the task's (``single_action_space``: two K-way
    class indices for ``mrta``, normalised (v, w) for ``navigation``); bad actions raise
    ``ValueError`` before anything changes. Robots parked on a goal take no further actions
    (their entries are ignored) and get zero reward: ``info["active"]`` (B, N) marks the robots
    whose reward and action counted this step, ``info["robot_done"]`` (B, N) those whose own
    trajectory ended (parked, collided, or the episode ended). Timeouts are reported as ``truncated``.
    With ``task.collision_ends: robot`` (a training option; the paper's rule is ``episode``) a robot
    that collides stops where it is, as an obstacle, takes no further actions and gets zero reward;
    the episode ends when every robot has parked or crashed (outcome: collision if any crashed).
    When environments finish, ``info["done_envs"]`` holds their indices, ``info["final_obs"]``
    their last observation, ``info["final_poses"]`` the robots' last poses and
    ``info["episode"]`` their summary (see :class:`EpisodeTracker`); they are reset at once
    (``auto_reset=False`` leaves them for an explicit ``reset()``). ``compile`` (default None:
    by size) compiles the full lidar scan with ``torch.compile``; see :mod:`mrtanav.sim.accel`.
    """

    def __init__(self, scenario: ScenarioConfig, num_envs: int = 1, device: str | torch.device = "cpu",
                 seed: int | None = None, auto_reset: bool = True, compile: bool | None = None,
                 task: str | TaskSpec | Task = "mrta"):
        if not isinstance(num_envs, int) or isinstance(num_envs, bool) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        seed = check_seed(seed)
        check_bool(auto_reset, "auto_reset")
        if compile is not None and not isinstance(compile, bool):
            raise ValueError(f"compile must be True, False or None (decide by size), got {compile!r}")
        self.cfg, self.B, self.N, self.G = scenario, num_envs, scenario.n_robots, scenario.G
        self.device = check_device(device)
        check_fits(env_bytes(num_envs, self.N, self.G, scenario.observation.q, scenario.lidar.beams),
                   f"num_envs {num_envs}", f"{num_envs} envs x {self.N} robots, their lidar and goal frames")
        self.auto_reset = auto_reset
        if isinstance(task, Task):
            self.task = task
        else:
            spec = TaskSpec(task) if isinstance(task, str) else task
            self.task = task_class(spec.name)(scenario, num_envs, self.device, **spec.options)
        self.K, self.dt, self.T_max = scenario.task.K, scenario.task.dt, scenario.task.T_max
        self.max_steps = int(round(self.T_max / self.dt))
        self.single_observation_space, self.single_action_space = self.task.spaces()
        self.observation_space, self.action_space = self.single_observation_space, self.single_action_space
        self.generator = torch.Generator(device=self.device)
        self.generator.manual_seed(int(seed) if seed is not None else int(np.random.SeedSequence().entropy % 2**63))
        self.sim = Simulator(num_envs, self.N, scenario.robot, scenario.lidar, scenario.geometry,
                             self.device, max_circles=len(scenario.geometry.circles) + scenario.obstacles.count,
                             compile=compile, max_boxes=len(scenario.geometry.boxes) + scenario.obstacles.boxes)
        self.schedule = GoalSchedule(scenario, num_envs, self.device)
        self.tracker = EpisodeTracker(num_envs, self.N, self.device, self.task.reward_terms)
        self.latency = scenario.realism.latency_steps
        rz = scenario.realism
        self._pose_noise = torch.tensor([rz.pose_noise_std, rz.pose_noise_std, rz.yaw_noise_std], device=self.device) \
            if rz.pose_noise_std > 0 or rz.yaw_noise_std > 0 else None
        self.stack_specs = self.task.stacks()
        self.stacks: dict[str, torch.Tensor] = {}
        self._started = False

    # --------------------------------------------------------------- state view
    @property
    def poses(self) -> torch.Tensor:
        """Robot poses (B, N, 3): x, y [m], yaw [rad] (a copy)."""
        return self.sim.poses.clone()

    @property
    def goals(self) -> torch.Tensor:
        """Goal positions (B, G, 2) [m] (a copy; tasks read ``schedule.goals``)."""
        return self.schedule.goals.clone()

    @property
    def parked(self) -> torch.Tensor:
        """Robots standing on a goal (B, N) (a copy)."""
        return (self.parked_goal >= 0).clone()

    def _draw_layout(self, mask: torch.Tensor, new_goals: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Starts (B, N, 3) for ``mask`` and new goals (and random obstacles) for ``new_goals``. With
        ``obstacles.reachable``, an environment whose starts and goals are not all in one free
        region (``mrtanav.env.reachability``) draws its obstacles, goals and starts again; returns
        the starts and every environment that got new goals."""
        sched, o, gen = self.schedule, self.cfg.obstacles, self.generator
        starts = torch.zeros(self.B, self.N, 3, device=self.device)
        redo_s, redo_g, changed = mask, new_goals, new_goals
        for _ in range(o.max_tries if o.reachable else 1):
            if sched.fixed_starts is not None:
                s = sched.draw_starts(redo_s, gen)
                sched.draw_goals(redo_g, gen, s)
            else:
                sched.draw_goals(redo_g, gen, None)
                s = sched.draw_starts(redo_s, gen)
            starts = torch.where(redo_s.view(-1, 1, 1), s, starts)
            if not o.reachable:
                return starts, changed
            idx = mask.nonzero().squeeze(-1)
            geo = self.cfg.geometry
            boxes = torch.cat((torch.tensor(geo.boxes, device=self.device).reshape(1, -1, 4).expand(idx.numel(), -1, 4),
                               sched.boxes[idx]), 1)
            circles = torch.cat((torch.tensor(geo.circles, device=self.device).reshape(1, -1, 3)
                                 .expand(idx.numel(), -1, 3), sched.obstacles[idx]), 1)
            ok = reachable(geo.arena, self.cfg.robot.body_radius, starts[idx], sched.goals[idx], boxes, circles)
            bad = torch.zeros_like(mask)
            bad[idx[~ok]] = True
            if not bad.any():
                return starts, changed
            redo_s, redo_g, changed = bad, bad, changed | bad
        raise ConfigError(f"obstacles: no layout with every start and goal reachable in {o.max_tries} draws; "
                          "lower the obstacle density (obstacles.count, obstacles.boxes) or their size")

    def _observe_poses(self, mask: torch.Tensor | None) -> None:
        """``obs_poses`` (B, N, 3): the poses the robots observe themselves at (realism.pose_noise_std,
        yaw_noise_std: a fresh Gaussian error each step; the true poses when both are 0). The
        rules, rewards and the classical baselines' privileged state use the true poses."""
        if self._pose_noise is None:
            self.obs_poses = self.sim.poses
            return
        poses = self.sim.poses
        err = torch.randn(poses.shape, generator=self.generator, device=poses.device, dtype=poses.dtype)
        noisy = poses + err * self._pose_noise
        noisy = torch.cat((noisy[..., :2], wrap_angle(noisy[..., 2:])), -1)
        if mask is None or not hasattr(self, "obs_poses") or self.obs_poses is self.sim.poses:
            self.obs_poses = noisy
        else:
            self.obs_poses = torch.where(mask.view(-1, 1, 1), noisy, self.obs_poses)

    @property
    def robot_crashes(self) -> bool:
        """``task.collision_ends: robot``: a collision stops only the robot that collided."""
        return self.cfg.task.collision_ends == "robot"

    @property
    def acting(self) -> torch.Tensor:
        """(B, N) robots that act in the next step: not parked on a goal and not stopped by a crash."""
        return (self.parked_goal < 0) & (self.crash_cat == 0)

    @property
    def time_s(self) -> torch.Tensor:
        """Episode time (B,) in seconds."""
        return self.t.float() * self.dt

    # ------------------------------------------------------------------- reset
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, torch.Tensor], dict[str, Any]]:
        """Start a new episode in every environment.

        The first reset, and any reset with a ``seed``, draws new goals everywhere; later resets
        follow the goal schedule (new goals only where the last episode was a full success or
        ``E_g`` episodes were played), as auto-reset does.
        """
        seed, _ = check_seed(seed), check_reset_options(options)  # no reset options exist: {} or None only
        fresh = seed is not None or not self._started
        if seed is not None:
            self.generator.manual_seed(int(seed))
            self.sim.lidar.load_state_dict({"pool": None, "pool_age": 0})
        b, n, dev = self.B, self.N, self.device
        self.t = torch.zeros(b, dtype=torch.long, device=dev)
        self.parked_goal = torch.full((b, n), -1, dtype=torch.long, device=dev)
        self.crash_cat = torch.zeros(b, n, dtype=torch.long, device=dev)  # collision_ends robot: who stopped, why
        self.prev_action = torch.zeros(b, n, 2, device=dev)
        self.cmd_queue = torch.zeros(b, n, self.latency, 2, device=dev)  # commands not yet executed (latency)
        self.start_poses = torch.zeros(b, n, 3, device=dev)
        self.tracker.reset(torch.ones(b, dtype=torch.bool, device=dev))
        self.stacks = {}  # fresh tensors: observations handed out before are never modified
        everything = torch.ones(b, dtype=torch.bool, device=dev)
        if fresh:
            self.schedule.episodes_with_goals.zero_()
        self._reset_envs(everything, everything if fresh else self.pending_goals)
        self.pending_goals = torch.zeros(b, dtype=torch.bool, device=dev)
        self._started = True
        return self.task.observe(self), {"combo": self.schedule.combo.clone(), **self.task.step_info(self)}

    def _reset_envs(self, mask: torch.Tensor, new_goals: torch.Tensor) -> None:
        sched = self.schedule
        starts, new_goals = self._draw_layout(mask, new_goals)
        if self.cfg.obstacles.count > 0:
            base = len(self.cfg.geometry.circles)
            circles, valid = self.sim.circles.clone(), self.sim.circle_valid.clone()
            circles[:, base:] = sched.obstacles
            valid[:, base:] = True
            self.sim.set_circles(new_goals, circles, valid)
        if self.cfg.obstacles.boxes > 0:
            self.sim.set_boxes(new_goals, sched.boxes)
        self.sim.reset_envs(mask, starts)
        self.start_poses = torch.where(mask.view(-1, 1, 1), starts, self.start_poses)
        self.t = self.t.masked_fill(mask, 0)
        self.parked_goal = torch.where(mask.unsqueeze(-1), sched.start_parked, self.parked_goal)  # -1: driving
        self.crash_cat = self.crash_cat.masked_fill(mask.unsqueeze(-1), 0)
        self.prev_action = self.prev_action.masked_fill(mask.view(-1, 1, 1), 0.0)
        if self.latency:
            self.cmd_queue = self.cmd_queue.masked_fill(mask.view(-1, 1, 1, 1), 0.0)
        self._observe_poses(mask)
        self.tracker.reset(mask)
        self.task.reset(self, mask)
        idx = mask.nonzero().squeeze(-1)
        scan = self.sim.scan(self.generator, env_idx=idx) / self.cfg.observation.lidar_norm
        for name, frame in self.task.frames(self, scan, idx).items():
            spec = self.stack_specs[name]
            if name not in self.stacks:  # first reset: allocate (B, N, depth, ...)
                self.stacks[name] = torch.zeros((self.B, self.N, spec.depth) + tuple(frame.shape[2:]),
                                                dtype=frame.dtype, device=self.device)
            stack = self.stacks[name]
            if spec.pad == "zero":
                stack[idx] = 0.0
                stack[idx, :, -1] = frame
            else:
                stack[idx] = frame.unsqueeze(2).expand_as(stack[idx])

    def observe(self) -> dict[str, torch.Tensor]:
        """The current observation (what the last ``reset``/``step`` returned)."""
        if not self._started:
            raise RuntimeError("call reset() before observe()")
        return self.task.observe(self)

    # -------------------------------------------------------------------- step
    def step(self, actions: Any) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor,
                                          torch.Tensor, dict[str, Any]]:
        if not self._started:
            raise RuntimeError("call reset() before step()")
        c = self.task.decode_actions(actions)  # raises before any state changes
        cfg = self.cfg
        active = self.acting  # robots acting this step (B, N)
        c = c.masked_fill(~active.unsqueeze(-1), 0.0)
        xy_before = self.sim.poses[..., :2]
        executed = c
        if self.latency:  # realism.latency_steps: the robot runs the command issued that many steps ago
            executed = self.cmd_queue[:, :, 0]
            self.cmd_queue = torch.cat((self.cmd_queue[:, :, 1:], c.unsqueeze(2)), 2)
        self.sim.step(executed[..., 0] * cfg.robot.v_scale, executed[..., 1] * cfg.robot.w_scale, self.dt,
                      frozen=~active)
        self._observe_poses(None)
        self.t = self.t + 1
        self.prev_action = c
        poses = self.sim.poses

        rules = self.task.rules(self, active)
        self.parked_goal = torch.where(rules.reached, rules.goal, self.parked_goal)
        if self.robot_crashes:  # the crashed robot stops; the episode ends once every robot parked or crashed
            self.crash_cat = torch.where(self.crash_cat == 0, rules.category, self.crash_cat)
            stopped = self.crash_cat > 0
            rules.any_collision, rules.ended = stopped.any(-1), (rules.parked | stopped).all(-1)
        terms = {k: v * active for k, v in self.task.reward(self, rules, c).items()}
        reward = None
        for k in self.task.reward_terms:
            reward = terms[k] if reward is None else reward + terms[k]
        terminated = rules.terminated
        truncated = (self.t >= self.max_steps) & ~terminated
        done = terminated | truncated
        step_len = (poses[..., :2] - xy_before).norm(dim=-1)
        self.tracker.add(reward, terms, step_len, rules.reached, self.t, rules.category)

        scan = self.sim.scan(self.generator) / cfg.observation.lidar_norm
        for name, frame in self.task.frames(self, scan, None, rules).items():
            self.stacks[name] = push_frame(self.stacks[name], frame)
        obs = self.task.observe(self)
        info: dict[str, Any] = {
            "active": active, "reached": rules.reached, "parked": rules.parked, "goal": rules.goal,
            "collision": rules.category,
            "robot_done": active & (rules.reached | rules.collided | done.unsqueeze(-1)),
            "reward_terms": terms, "time_s": self.time_s, **self.task.step_info(self),
        }
        done_idx = done.nonzero().squeeze(-1)
        if done_idx.numel() > 0:
            obs = self._end_episodes(done, done_idx, rules, obs, info)
        return obs, reward, terminated, truncated, info

    def _end_episodes(self, done: torch.Tensor, done_idx: torch.Tensor, rules: StepRules,
                      obs: dict[str, torch.Tensor], info: dict[str, Any]) -> dict[str, torch.Tensor]:
        """Fill ``info`` for the environments that just finished (their final observation and poses,
        their episode summary), end their episodes in the goal schedule and auto-reset them; returns
        the observation to hand out (with the reset environments' first observation)."""
        sched, poses = self.schedule, self.sim.poses
        outcome = torch.where(rules.any_collision, COLLISION, torch.where(rules.all_parked, SUCCESS, TIMEOUT))
        info["done_envs"] = done_idx
        info["final_obs"] = {k: v[done_idx] for k, v in obs.items()}
        info["final_poses"] = poses[done_idx].clone()
        info["episode"] = {**self.tracker.summary(
            done_idx, outcome, episode_category(self.crash_cat if self.robot_crashes else rules.category), self.t,
            self.dt, self.parked_goal,
            self.start_poses, sched.goals, sched.combo), **self.task.episode_info(self, done_idx)}
        if sched.obstacles.shape[1] > 0:
            info["episode"]["obstacles"] = sched.obstacles[done_idx].clone()
        if sched.boxes.shape[1] > 0:
            info["episode"]["obstacle_boxes"] = sched.boxes[done_idx].clone()
        new_goals = sched.end_episodes(done, rules.all_parked & ~rules.any_collision)
        if self.auto_reset:
            self._reset_envs(done, new_goals)
            return self.task.observe_envs(self, done_idx, obs)
        self.pending_goals = self.pending_goals | new_goals
        return obs

    # -------------------------------------------------------------- snapshot
    STATE = ("t", "parked_goal", "prev_action", "start_poses", "pending_goals")

    def _state_names(self) -> tuple[str, ...]:
        """STATE, plus the pending commands and observed poses where realism options hold them."""
        return self.STATE + (("cmd_queue",) if self.latency else ()) + \
            (("obs_poses",) if self._pose_noise is not None else ()) + (("crash_cat",) if self.robot_crashes else ())

    def state_dict(self) -> dict[str, torch.Tensor]:
        """Everything that determines the next steps (world, goals, stacks, trackers, task, RNG), as
        tensors, for exact resume of training. Restore with :meth:`load_state_dict`."""
        if not self._started:
            raise RuntimeError("call reset() before state_dict()")
        return {**{f"env.{k}": getattr(self, k).clone() for k in self._state_names()},
                **prefixed("stack", {k: v.clone() for k, v in self.stacks.items()}),
                **prefixed("sim", self.sim.state_dict()), **prefixed("schedule", self.schedule.state_dict()),
                **prefixed("tracker", self.tracker.state_dict()), **prefixed("task", self.task.state_dict()),
                "rng.env": generator_state(self.generator)}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """Restore a :meth:`state_dict` taken from an env of the same scenario, task and size.

        Everything is checked before anything changes; a mismatch raises ``ValueError``.
        """
        check_finite("env", state)  # NaN or inf anywhere (poses, stacks, returns) is refused before any change
        if not self._started:
            self.reset()  # creates the per-episode tensors so that names and shapes can be checked
        known = ("env", "stack", "sim", "schedule", "tracker", "task", "rng")
        unknown = sorted(k for k in state if k.split(".", 1)[0] not in known)
        if unknown:
            raise ValueError(f"environment state has unknown entries {unknown[:5]}")
        current = self.state_dict()
        check_tensors("env", {k: v for k, v in current.items() if not k.startswith(("sim.", "rng."))},
                      {k: v for k, v in state.items() if not k.startswith(("sim.", "rng."))})
        if "rng.env" not in state:
            raise ValueError("environment state 'rng.env' is missing")
        self.sim.load_state_dict(section("sim", state))  # checks before it changes anything
        for k in self._state_names():
            setattr(self, k, state[f"env.{k}"].to(self.device).clone())
        if self._pose_noise is None:
            self.obs_poses = self.sim.poses
        self.stacks = {k: v.to(self.device).clone() for k, v in section("stack", state).items()}
        self.schedule.load_state_dict(section("schedule", state))
        self.tracker.load_state_dict(section("tracker", state))
        self.task.load_state_dict(section("task", state))
        self.generator.set_state(state["rng.env"].clone())

    def close(self) -> None:
        """Nothing to release (kept for the Gymnasium-style API)."""


MRTAVecEnv = BatchedEnv  # the paper's task is the default


def make_env(task: str | TaskSpec, scenario: ScenarioConfig, num_envs: int = 1, device: str | torch.device = "cpu",
             seed: int | None = None, **kwargs: Any) -> BatchedEnv:
    """The batched driver running ``task`` (a registered task name or a :class:`TaskSpec`)."""
    return BatchedEnv(scenario, num_envs, device, seed=seed, task=task, **kwargs)


# names that moved to the task that defines them (kept here for one release)
_MOVED = {"NavigationVecEnv": "mrtanav.env.tasks.navigation", "action_values": "mrtanav.env.tasks.mrta"}


def __getattr__(name: str) -> Any:
    if name in _MOVED:
        warnings.warn(f"mrtanav.env.vec_env.{name} is deprecated; use {_MOVED[name]}.{name} "
                      f"(or mrtanav.env.{name})", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(_MOVED[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
