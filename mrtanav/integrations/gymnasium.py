"""Gymnasium adapter: the batched env as a ``gymnasium.vector.VectorEnv`` of B x N robots, and a
checker for Gymnasium vector envs.

Each sub-environment is one robot: sub-env ``b * N + n`` is robot n of world b. All robots
share one policy (parameter sharing), see only their own observation (numpy, float32; flattened
to one vector by default, or the task's Dict) and take a ``MultiDiscrete([K, K])`` action (Eq. 3-4).

Episodes follow Gymnasium 1.x, ``AutoresetMode.SAME_STEP``:

* a robot's episode **terminates** when it parks on a goal or its world ends in a collision
  (any robot's), and is **truncated** at the time limit ``T_max``; on that step
  ``infos["final_obs"][i]`` holds its last observation and ``infos["_final_obs"][i]`` is True;
* when the whole world has ended, it is reset within the same step: the returned observation is
  the first of the next episode (the final one is only in ``final_obs``);
* a robot that parked before the rest of its world is **waiting**: until its world resets, its
  sub-env returns its parked observation, reward 0, ``terminated = truncated = False``, ignores
  the action, and ``infos["active"][i]`` is False. These *dead steps* carry no learning signal;
  a trainer must drop them (``mrtanav.integrations.sb3`` does for Stable-Baselines3), as it drops
  the ignored step of Gymnasium's next-step autoreset.

``infos["active"]`` marks the sub-envs whose action was applied this step (the samples to train
on). Gymnasium 1.x ships ``gymnasium.utils.env_checker.check_env`` for single environments only;
:func:`check_vector_env` applies its parts to a ``VectorEnv``: Gymnasium's space checks on the
single spaces, the batched spaces equal to ``batch_space`` of them, ``check_obs`` and
``data_equivalence`` on what ``reset`` and ``step`` return, and the Gymnasium 1.x contract of the
declared autoreset mode (``final_obs`` / ``_final_obs`` exactly where an episode ended for
``SAME_STEP``); every failure raises ``AssertionError`` naming the rule. Gymnasium's ``check_env``
passes on the one-world joint view :class:`MRTAJointEnv`.

Importing this module registers ``mrtanav/MRTA-v0`` with Gymnasium: ``gymnasium.make(
"mrtanav/MRTA-v0", scenario="paper-test")`` is one world as :class:`MRTAJointEnv`, and
``gymnasium.make_vec("mrtanav/MRTA-v0", num_envs=W, scenario=...)`` is W worlds as
:class:`MRTAVectorEnv` (W x N sub-envs). Without an import first, name the module in the id:
``gymnasium.make("mrtanav.integrations.gymnasium:mrtanav/MRTA-v0")``.

(``import gymnasium`` here is the real package: imports are absolute, and this module is
``mrtanav.integrations.gymnasium``.)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium
import numpy as np
import torch
from gymnasium import spaces
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.utils.passive_env_checker import check_action_space, check_obs, check_observation_space
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mrtanav.env.checks import check_reset_options, check_single_seed, integer_classes
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.utils.args import check_bool


def flat_observation_space(space: spaces.Dict) -> spaces.Box:
    """One robot's observation as one float32 vector (the Dict's parts, each flattened, in order)."""
    return spaces.flatten_space(space)


def obs_to_vector(obs: dict[str, torch.Tensor], space: spaces.Dict) -> torch.Tensor:
    """(B, N, ...) observation dict -> (B, N, D), in the order of :func:`flat_observation_space`."""
    b, n = next(iter(obs.values())).shape[:2]
    return torch.cat([obs[k].reshape(b, n, -1) for k in space.spaces], dim=-1)


def vector_to_obs(flat: torch.Tensor, space: spaces.Dict) -> dict[str, torch.Tensor]:
    """(M, D) flat observations -> the task's dict with leading dim M (the inverse of :func:`obs_to_vector`)."""
    out, at = {}, 0
    for k, sub in space.spaces.items():
        size = int(np.prod(sub.shape))
        out[k] = flat[:, at:at + size].reshape((flat.shape[0],) + tuple(sub.shape))
        at += size
    return out


def _scenario(scenario: str | ScenarioConfig | dict) -> ScenarioConfig:
    return scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)


class MRTAVectorEnv(gymnasium.vector.VectorEnv):
    """``num_worlds`` worlds of the scenario's N robots: ``num_envs = num_worlds * N`` sub-envs.

    Actions must be integer-typed class indices (floats, even 3.0, and bools are refused, as
    ``MultiDiscrete.contains`` refuses them). ``reset(seed=...)`` takes one integer: the worlds share
    one generator, so a list of per-sub-env seeds is refused rather than reduced to its first entry.
    ``reset`` takes no options (``None`` or ``{}``)."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, scenario: str | ScenarioConfig | dict = "paper", num_worlds: int = 8, seed: int | None = None,
                 device: str | torch.device = "cpu", flatten: bool = True):
        flatten = check_bool(flatten, "flatten")
        self.scenario = _scenario(scenario)
        self.env = BatchedEnv(self.scenario, num_worlds, device, seed=seed)
        self.B, self.N = self.env.B, self.env.N
        self.num_envs = self.B * self.N
        self.flatten = flatten
        self.dict_space: spaces.Dict = self.env.single_observation_space
        self.single_observation_space = flat_observation_space(self.dict_space) if flatten else self.dict_space
        self.single_action_space = self.env.single_action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seed = seed
        self._started = False
        self._return = np.zeros(self.num_envs, np.float64)
        self._length = np.zeros(self.num_envs, np.int64)

    # ------------------------------------------------------------ conversions
    def _np(self, obs: dict[str, torch.Tensor]) -> np.ndarray | dict[str, np.ndarray]:
        m = self.num_envs
        if self.flatten:
            return obs_to_vector(obs, self.dict_space).reshape(m, -1).cpu().numpy().astype(np.float32, copy=True)
        return {k: v.reshape((m,) + tuple(v.shape[2:])).cpu().numpy().astype(np.float32, copy=True)
                for k, v in obs.items()}

    def _actions(self, actions: Any) -> torch.Tensor:
        a = integer_classes(actions, "actions")
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions must have shape ({self.num_envs}, 2) (num_envs x [linear, angular] class), "
                             f"got {a.shape}")
        return torch.as_tensor(a, dtype=torch.long, device=self.env.device).reshape(self.B, self.N, 2)

    # ------------------------------------------------------------------ API
    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        seed = check_single_seed(seed, self.num_envs)  # checked before anything changes
        check_reset_options(options)
        if seed is not None:
            self._seed = seed
        obs, _ = self.env.reset(seed=seed if seed is not None or self._started else self._seed)
        self._started = True
        self._return[:] = 0
        self._length[:] = 0
        return self._np(obs), {"active": np.ones(self.num_envs, bool)}

    def step(self, actions: Any):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        obs, reward, terminated, truncated, info = self.env.step(self._actions(actions))
        m = self.num_envs
        active = info["active"].reshape(m).cpu().numpy()
        reached = info["reached"].reshape(m).cpu().numpy()
        world_term = terminated.unsqueeze(-1).expand(self.B, self.N).reshape(m).cpu().numpy()
        world_trunc = truncated.unsqueeze(-1).expand(self.B, self.N).reshape(m).cpu().numpy()
        term = active & (reached | world_term)
        trunc = active & world_trunc & ~term
        rew = reward.reshape(m).cpu().numpy().astype(np.float64)
        rew[~active] = 0.0
        ended = term | trunc
        self._return += rew
        self._length += active
        infos: dict[str, Any] = {"active": active}
        if ended.any():
            # the final observation: where the world ended, its last one (obs is already the reset
            # observation there); elsewhere the current one (the robot parked and waits)
            last = obs
            if "done_envs" in info:
                last = {k: v.clone() for k, v in obs.items()}
                for k, v in info["final_obs"].items():
                    last[k][info["done_envs"]] = v
            infos["final_obs"] = _masked(self._np(last), ended)
            infos["_final_obs"] = ended.copy()
            episode = {"r": np.where(ended, self._return, 0.0), "l": np.where(ended, self._length, 0),
                       "_r": ended.copy()}
            infos["final_info"] = {"episode": episode, "_episode": ended.copy()}
            infos["_final_info"] = ended.copy()
            self._return[ended] = 0.0
            self._length[ended] = 0
        return self._np(obs), rew.astype(np.float32), term, trunc, infos

    def close(self, **kwargs: Any) -> None:
        self.env.close()


def _masked(obs: np.ndarray | dict[str, np.ndarray], mask: np.ndarray) -> np.ndarray | dict[str, np.ndarray]:
    """Rows of ``obs`` where ``mask``, zeros elsewhere (Gymnasium's ``final_obs`` with ``_final_obs``)."""
    if isinstance(obs, dict):
        return {k: np.where(mask.reshape((-1,) + (1,) * (v.ndim - 1)), v, 0).astype(v.dtype) for k, v in obs.items()}
    return np.where(mask[:, None], obs, 0).astype(obs.dtype)


class MRTAJointEnv(gymnasium.Env):
    """One world as a single Gymnasium ``Env`` with a joint observation (N robots' flat
    observations, (N, D)) and a joint action: a centralised view, for Gymnasium's ``check_env``
    and single-agent tooling (``gym.make("mrtanav/MRTA-v0")``; SB3's ``PPO("MlpPolicy", env)``).

    The action space is the flat ``MultiDiscrete([K] * 2N)``, ``[linear_0, angular_0, linear_1,
    ...]`` (single-agent libraries such as SB3 take one-dimensional ``MultiDiscrete`` only);
    ``step`` also takes the same classes as an (N, 2) array. The reward is the robots' sum; the
    episode ends when the world's does (a parked robot's entries are ignored)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: str | ScenarioConfig | dict = "paper", seed: int | None = None):
        self.scenario = _scenario(scenario)
        self.env = BatchedEnv(self.scenario, 1, "cpu", seed=seed, auto_reset=False)
        self.dict_space = self.env.single_observation_space
        flat = flat_observation_space(self.dict_space)
        n = self.env.N
        self.observation_space = spaces.Box(np.broadcast_to(flat.low, (n,) + flat.shape).copy(),
                                            np.broadcast_to(flat.high, (n,) + flat.shape).copy(), dtype=np.float32)
        self.action_space = spaces.MultiDiscrete(np.full(2 * n, self.scenario.task.K))

    def _obs(self, obs: dict[str, torch.Tensor]) -> np.ndarray:
        return obs_to_vector(obs, self.dict_space)[0].numpy().astype(np.float32, copy=True)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        check_reset_options(options)
        super().reset(seed=seed)
        if seed is None and not self.env._started:
            seed = int(self.np_random.integers(2**31))
        obs, _ = self.env.reset(seed=seed)
        return self._obs(obs), {}

    def step(self, action: Any):
        a = integer_classes(action, "action")
        if a.shape not in ((2 * self.env.N,), (self.env.N, 2)):
            raise ValueError(f"action must have shape ({2 * self.env.N},) or ({self.env.N}, 2) "
                             f"([linear, angular] class of each robot), got {a.shape}")
        a = torch.as_tensor(a, dtype=torch.long).reshape(1, self.env.N, 2)
        obs, reward, terminated, truncated, info = self.env.step(a)
        if "done_envs" in info:
            obs = info["final_obs"]
        return (self._obs(obs), float(reward.sum()), bool(terminated[0]), bool(truncated[0]),
                {"active": info["active"][0].numpy().copy()})


ENV_ID = "mrtanav/MRTA-v0"


def make_vector_env(num_envs: int = 1, scenario: str | ScenarioConfig | dict = "paper", seed: int | None = None,
                    device: str | torch.device = "cpu", flatten: bool = True) -> MRTAVectorEnv:
    """``gymnasium.make_vec(ENV_ID, num_envs=W)``: an :class:`MRTAVectorEnv` of W worlds, that is
    W x N robot sub-envs (``num_envs`` counts worlds, each the env that ``gymnasium.make`` gives)."""
    flatten = check_bool(flatten, "flatten")
    if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
        raise ValueError(f"make_vec({ENV_ID!r}, num_envs=...) counts worlds: a positive integer, got {num_envs!r}")
    return MRTAVectorEnv(scenario, num_worlds=num_envs, seed=seed, device=device, flatten=flatten)


if ENV_ID not in gymnasium.registry:  # importing this module registers it (Gymnasium 1.x has no plugin entry points)
    gymnasium.register(ENV_ID, entry_point=MRTAJointEnv, vector_entry_point=make_vector_env,
                       disable_env_checker=False)


def _contained(space, value, what: str) -> None:  # noqa: ANN001
    check_obs(value, space, what)
    assert space.contains(value), f"{what}: the value is not in its space"


def _leaves(data) -> list[np.ndarray]:  # noqa: ANN001
    return [v for x in data.values() for v in _leaves(x)] if isinstance(data, dict) else [np.asarray(data)]


def check_vector_env(make: Callable[[], VectorEnv], steps: int = 300, seed: int = 123) -> None:
    """Check the vector env that ``make()`` builds (called twice, for the determinism checks)."""
    env, twin = make(), make()
    n = env.num_envs
    assert isinstance(env, VectorEnv), "not a gymnasium.vector.VectorEnv"
    mode = env.metadata.get("autoreset_mode")
    assert isinstance(mode, AutoresetMode), "metadata['autoreset_mode'] must be a gymnasium.vector.AutoresetMode"
    check_observation_space(env.single_observation_space)
    check_action_space(env.single_action_space)
    assert env.observation_space == batch_space(env.single_observation_space, n), "observation_space != batch_space"
    assert env.action_space == batch_space(env.single_action_space, n), "action_space != batch_space"

    obs, info = env.reset(seed=seed)
    obs2, info2 = twin.reset(seed=seed)
    _contained(env.observation_space, obs, "reset observation")
    assert isinstance(info, dict), "reset must return an info dict"
    assert data_equivalence(obs, obs2, exact=True), "reset(seed) is not deterministic"
    env.action_space.seed(seed)
    ended_total = 0
    previous = obs
    for t in range(steps):
        action = env.action_space.sample()
        out, out2 = env.step(action), twin.step(action)
        obs, reward, term, trunc, info = out
        assert data_equivalence(out, out2, exact=True), f"step {t}: the same actions after reset(seed) differ"
        _contained(env.observation_space, obs, f"step {t} observation")
        for name, arr, dtype in (("reward", reward, np.floating), ("terminated", term, np.bool_),
                                 ("truncated", trunc, np.bool_)):
            assert isinstance(arr, np.ndarray) and arr.shape == (n,), f"step {t}: {name} must be an array ({n},)"
            assert np.issubdtype(arr.dtype, dtype), f"step {t}: {name} has dtype {arr.dtype}"
        assert np.all(np.isfinite(reward)), f"step {t}: reward is not finite"
        assert not np.any(term & trunc), f"step {t}: a sub-env both terminated and truncated"
        assert isinstance(info, dict), f"step {t}: info must be a dict"
        ended = term | trunc
        if mode is AutoresetMode.SAME_STEP:
            if ended.any():
                assert "final_obs" in info and "_final_obs" in info, f"step {t}: SAME_STEP needs final_obs"
                assert np.array_equal(info["_final_obs"], ended), f"step {t}: _final_obs != terminated | truncated"
                for i in np.flatnonzero(ended):
                    row = {k: v[i] for k, v in info["final_obs"].items()} if isinstance(obs, dict) \
                        else info["final_obs"][i]
                    _contained(env.single_observation_space, row, f"step {t} final_obs[{i}]")
            else:
                assert "final_obs" not in info, f"step {t}: final_obs without an ended episode"
        ended_total += int(ended.sum())
        for a in _leaves(obs):  # a later step must not write into arrays handed out before
            assert not any(np.shares_memory(a, b) for b in _leaves(previous)), f"step {t}: observation reused"
        previous = obs
    assert ended_total > 0, f"no episode ended in {steps} random steps: the end-of-episode contract went unchecked"
    env.close()
    twin.close()
