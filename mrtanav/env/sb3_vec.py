"""Stable-Baselines3 bridge (``pip install mrtanav[sb3]``): :class:`MRTAVectorEnv` as an SB3 ``VecEnv``.

SB3 has its own vector-env API (``terminal_observation`` and ``TimeLimit.truncated`` in a list of
per-env infos); :class:`SB3VecEnv` translates the Gymnasium adapter into it, one sub-env per
robot. Parked robots' *dead steps* (see :mod:`mrtanav.env.gym_vector`) must not be trained on:
pass :class:`ActiveRolloutBuffer` to PPO/A2C (``rollout_buffer_class=ActiveRolloutBuffer,
rollout_buffer_kwargs={"venv": venv}``). It records which samples were acted on and hands only
those to the update; their advantages are exact, because a robot's stream always ends
(``done``) before its dead steps begin. The example ``examples/sb3_ppo.py`` trains SB3 PPO this way.

Everything SB3 needs is imported here, never from the core package.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import numpy as np
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.type_aliases import RolloutBufferSamples
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from mrtanav.env.gym_vector import MRTAVectorEnv


class SB3VecEnv(VecEnv):
    """``venv = SB3VecEnv(MRTAVectorEnv("paper", num_worlds=16, seed=0))``: B x N robots for SB3.

    ``last_active`` (num_envs,) marks the sub-envs whose action the last step applied. Episode
    statistics reach SB3's logger through ``info["episode"]`` (return ``r`` and length ``l`` of
    each robot's episode, counting its active steps)."""

    def __init__(self, env: MRTAVectorEnv):
        self.env = env
        self.render_mode = None
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
        self.last_active = np.ones(env.num_envs, bool)
        self._actions: np.ndarray | None = None

    def reset(self) -> Any:
        seed = self._seeds[0]
        obs, _ = self.env.reset(seed=seed)
        self._reset_seeds()
        self.last_active = np.ones(self.num_envs, bool)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs, 2)

    def step_wait(self) -> Any:
        if self._actions is None:
            raise RuntimeError("step_async() must come before step_wait()")
        obs, reward, term, trunc, info = self.env.step(self._actions)
        self._actions = None
        self.last_active = info["active"].copy()
        dones = term | trunc
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if dones.any():
            final = info["final_obs"]
            episode = info["final_info"]["episode"]
            for i in np.flatnonzero(dones):
                infos[i] = {"terminal_observation": {k: v[i] for k, v in final.items()} if isinstance(final, dict)
                            else final[i],
                            "TimeLimit.truncated": bool(trunc[i] and not term[i]),
                            "episode": {"r": float(episode["r"][i]), "l": int(episode["l"][i]), "t": 0.0}}
        return obs, reward, dones, infos

    def close(self) -> None:
        self.env.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self, attr_name) if attr_name == "render_mode" else getattr(self.env, attr_name)
                for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        raise AttributeError(f"SB3VecEnv does not set sub-env attributes ({attr_name!r}): the worlds are batched")

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        raise AttributeError(f"SB3VecEnv has no per-sub-env methods ({method_name!r}): the worlds are batched")

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]


class ActiveRolloutBuffer(RolloutBuffer):
    """An SB3 ``RolloutBuffer`` that trains only on the samples whose action was applied
    (``venv.last_active`` right after each step); parked robots' dead steps are kept for the
    advantage computation but never reach the loss."""

    def __init__(self, *args: Any, venv: SB3VecEnv, **kwargs: Any):
        self.venv = venv
        super().__init__(*args, **kwargs)

    def reset(self) -> None:
        self.active = np.zeros((self.buffer_size, self.n_envs), dtype=bool)
        super().reset()

    def add(self, *args: Any, **kwargs: Any) -> None:
        self.active[self.pos] = self.venv.last_active
        super().add(*args, **kwargs)

    @property
    def active_samples(self) -> int:
        return int(self.active.sum())

    def get(self, batch_size: int | None = None) -> Generator[RolloutBufferSamples, None, None]:
        assert self.full, "the rollout is not complete"
        keep = np.flatnonzero(self.active.swapaxes(0, 1).reshape(-1))  # the flattening order of swap_and_flatten
        indices = np.random.permutation(keep)
        if not self.generator_ready:
            for name in ("observations", "actions", "values", "log_probs", "advantages", "returns"):
                self.__dict__[name] = self.swap_and_flatten(self.__dict__[name])
            self.generator_ready = True
        size = batch_size or len(indices)
        for start in range(0, len(indices), size):
            yield self._get_samples(indices[start:start + size])
