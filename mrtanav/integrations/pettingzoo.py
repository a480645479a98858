"""PettingZoo ``ParallelEnv`` adapter over one world of :class:`MRTAVecEnv` (numpy in and out).

``mrtanav.make_parallel_env`` builds one. (``from pettingzoo import ParallelEnv`` here is the real
package: imports are absolute, and this module is ``mrtanav.integrations.pettingzoo``.)
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from pettingzoo import ParallelEnv

from mrtanav.env.checks import integer_classes
from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import MRTAVecEnv


class MRTAParallelEnv(ParallelEnv):
    """Agents ``robot_0`` .. ``robot_{N-1}``; a robot that parks on a goal is terminated and leaves
    ``agents``; a collision terminates everybody, T_max truncates everybody. Observations are dicts
    of float32 arrays (``o_e``, ``o_o``, ``o_l``, ``o_aux``), actions ``MultiDiscrete([K, K])`` as
    two integers (floats, even 3.0, and bools are refused). ``reset``'s ``options`` is accepted and
    unused (there are none; PettingZoo's ``parallel_api_test`` passes a dummy dict)."""

    metadata = {"name": "mrtanav_parallel_v0", "render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(self, scenario: Any = "paper", seed: int | None = None, render_mode: str | None = None,
                 **overrides: Any):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.cfg = load_scenario(scenario, **overrides)
        self.render_mode = render_mode
        self.env = MRTAVecEnv(self.cfg, num_envs=1, device="cpu", seed=seed, auto_reset=False)
        self.possible_agents = [f"robot_{i}" for i in range(self.cfg.n_robots)]
        self.agents: list[str] = []
        self._trails: list[np.ndarray] = []
        self._scan: np.ndarray | None = None

    @functools.cache  # noqa: B019 - one space object per agent, as PettingZoo asks
    def observation_space(self, agent: str) -> spaces.Space:
        return self.env.single_observation_space

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Space:
        return self.env.single_action_space

    def _split(self, obs: dict[str, torch.Tensor], agents: list[str]) -> dict[str, dict[str, np.ndarray]]:
        out = {}
        for agent in agents:
            i = self.possible_agents.index(agent)
            out[agent] = {k: v[0, i].cpu().numpy().astype(np.float32) for k, v in obs.items()}
        return out

    def reset(self, seed: int | None = None, options: dict | None = None):
        # ``options`` is accepted and unused: PettingZoo's parallel_api_test resets with options={"options": 1}
        obs, _ = self.env.reset(seed=seed)
        self.agents = list(self.possible_agents)
        self._trails = [self.env.sim.poses[0, :, :2].numpy().copy()]
        self._scan = None
        return self._split(obs, self.agents), {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("the episode is over: call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions must be a dict {{agent: [linear, angular]}} for the live agents {self.agents}, "
                             f"got {type(actions).__name__}")
        unknown = set(actions) - set(self.agents)
        if unknown:
            raise ValueError(f"actions given for agents that are not live: {sorted(unknown)}; "
                             f"live agents: {self.agents}")
        missing = [a for a in self.agents if a not in actions]
        if missing:  # never a silent default: class 0 is full reverse with a full turn
            raise ValueError(f"no action for live agent(s) {missing}; every live agent acts each step "
                             f"(live agents: {self.agents})")
        batch = np.zeros((1, self.cfg.n_robots, 2), dtype=np.int64)
        for agent, act in actions.items():
            try:
                a = integer_classes(act, f"action of {agent}")  # floats (3.0, 3.7) and bools refused
            except ValueError:
                a = np.asarray(None)
            if a.shape != (2,) or not np.issubdtype(a.dtype, np.integer) or a.min() < 0 or a.max() >= self.cfg.task.K:
                raise ValueError(f"action of {agent} must be 2 integers [linear, angular] in "
                                 f"[0, {self.cfg.task.K}), got {act!r}")
            batch[0, self.possible_agents.index(agent)] = a
        live = list(self.agents)
        obs, reward, term, trunc, info = self.env.step(torch.from_numpy(batch))
        self._trails.append(self.env.sim.poses[0, :, :2].numpy().copy())
        done_env_t, done_env_tr = bool(term[0]), bool(trunc[0])
        terminations, truncations, rewards, infos = {}, {}, {}, {}
        for agent in live:
            i = self.possible_agents.index(agent)
            rewards[agent] = float(reward[0, i])
            parked_now = bool(info["reached"][0, i])
            crashed_now = bool(info["collision"][0, i] > 0)  # ends the episode unless task.collision_ends: robot
            terminations[agent] = done_env_t or parked_now or crashed_now
            truncations[agent] = done_env_tr and not (parked_now or crashed_now)
            infos[agent] = {"collision": int(info["collision"][0, i]), "goal": int(info["goal"][0, i]),
                            **{k: float(v[0, i]) for k, v in info["reward_terms"].items()}}
            if "episode" in info:
                infos[agent]["episode"] = {k: _no_nan(v[0].tolist()) for k, v in info["episode"].items()
                                           if isinstance(v, torch.Tensor)}
        self.agents = [a for a in live if not (terminations[a] or truncations[a])]
        return self._split(obs, live), rewards, terminations, truncations, infos

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            return None
        from mrtanav.env.render import render_frame

        scan = (self.env.stacks["lidar"][0, :, -1] * self.cfg.observation.lidar_norm).numpy()  # last scan
        return render_frame(self.cfg, self.env.sim.poses[0].numpy(), self.env.schedule.goals[0].numpy(),
                            (self.env.parked_goal[0] >= 0).numpy(), scan, np.stack(self._trails, 0),
                            self.env.sim.lidar.cfg.offset, float(self.env.t[0]) * self.env.dt)

    def state(self) -> np.ndarray:
        """Global state: poses (N, 3) and goals (N, 2), flattened."""
        return np.concatenate([self.env.sim.poses[0].numpy().ravel(), self.env.schedule.goals[0].numpy().ravel()])

    def close(self) -> None:
        import matplotlib.pyplot as plt

        plt.close("all")


def _no_nan(value):  # noqa: ANN001, ANN202 - nested lists of floats from tolist()
    """``None`` where the batched record holds NaN (``arrival_time_s`` of a robot that did not
    arrive): NaN != NaN would make two identical runs compare unequal (PettingZoo's seed test)."""
    if isinstance(value, list):
        return [_no_nan(v) for v in value]
    return None if isinstance(value, float) and value != value else value
