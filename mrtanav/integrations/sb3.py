"""Stable-Baselines3 (``pip install mrtanav[sb3]``): the Gymnasium adapter as an SB3 ``VecEnv``,
and SB3 policies in mrtanav's evaluation.

Training. The one-world joint view :class:`~mrtanav.integrations.gymnasium.MRTAJointEnv` is a
``gymnasium.Env`` (centralised: one joint observation and action), so SB3's own
``PPO("MlpPolicy", MRTAJointEnv("paper-test"))`` (or ``gymnasium.make("mrtanav/MRTA-v0")``) runs
as it is. For the paper's decentralised setting, one shared policy for every robot,
:func:`make_sb3_env` gives the batched worlds as an SB3 ``VecEnv``: SB3 refuses a Gymnasium
``VectorEnv`` (``MRTAVectorEnv``) as "not a Gymnasium environment". SB3 has its own vector-env
API (``terminal_observation`` and ``TimeLimit.truncated`` in a list of per-env infos);
:class:`SB3VecEnv` translates :class:`MRTAVectorEnv` into it, one
sub-env per robot. Parked robots' *dead steps* (see :mod:`mrtanav.integrations.gymnasium`) must
not be trained on: pass :class:`ActiveRolloutBuffer` to PPO/A2C
(``rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv}``). It records
which samples were acted on and hands only those to the update; their advantages are exact,
because a robot's stream always ends (``done``) before its dead steps begin. The example
``examples/sb3_ppo.py`` trains SB3 PPO this way.

Evaluation. A model trained on :class:`MRTAVectorEnv` (flat observations) is run by
:class:`SB3Policy`, so ``evaluate``, ``compare`` and the report treat it like any other policy:

* Python: ``evaluate(SB3Policy(model, scenario), "paper-test", 2.0, "out")``;
* command line: ``mrtanav eval --policy sb3:model.zip``.

Loading a zip never unpickles it: SB3's ``model.save`` pickles parts of its ``data`` member
(spaces, schedules, classes), so :func:`load_sb3_zip` reads only ``policy.pth`` with
``torch.load(weights_only=True)`` and the plain-text fields of ``data``, and rebuilds an
``ActorCriticPolicy`` (``MlpPolicy``) from the layer shapes, the activation's name and this
scenario's spaces. Other SB3 policies (CNN, recurrent, custom extractors) are refused. Sizes are
bounded before reading (the zip 512 MiB, ``policy.pth`` 256 MiB, ``data`` 16 MiB uncompressed, as
declared and as read), so a zip bomb is refused in one line like every other flaw of the file.

Everything SB3 needs is imported here, never from the core package.
"""

from __future__ import annotations

import io
import json
import lzma
import re
import zipfile
import zlib
from collections.abc import Generator
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.type_aliases import RolloutBufferSamples
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.spaces import action_space, observation_space
from mrtanav.env.task import TaskSpec
from mrtanav.integrations.gymnasium import MRTAVectorEnv, flat_observation_space, obs_to_vector
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims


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


def make_sb3_env(scenario: str | ScenarioConfig | dict = "paper", num_worlds: int = 8, seed: int | None = None,
                 device: str | torch.device = "cpu") -> SB3VecEnv:
    """``num_worlds`` worlds of ``scenario`` as an SB3 ``VecEnv`` of B x N robots (what SB3 takes
    where a Gymnasium ``VectorEnv`` such as :class:`MRTAVectorEnv` is refused). Train with
    ``PPO("MlpPolicy", venv, rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv})``
    to keep parked robots' dead steps out of the loss."""
    return SB3VecEnv(MRTAVectorEnv(scenario, num_worlds=num_worlds, seed=seed, device=device))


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


ACTIVATIONS = ("Tanh", "ReLU", "ELU", "LeakyReLU", "GELU", "SiLU")
# Bounds on what a model zip may make mrtanav read (an MlpPolicy of this project is well under 1 MB):
MAX_ZIP_BYTES = 512 * 2**20  # the zip file itself (os.stat, before it is opened)
MEMBER_BYTES = {"policy.pth": 256 * 2**20, "data": 16 * 2**20}  # each member's uncompressed size


class SB3Policy:
    """Runs an SB3 policy (``model`` or ``model.policy``) on the ``mrta`` task of ``scenario``:
    each robot's observation flattened as the Gymnasium adapter does, ``predict`` on all robots
    at once; ``deterministic=True`` (evaluation) takes the most likely classes."""

    task = TaskSpec("mrta")
    n_goals_input = None

    def __init__(self, model: Any, scenario: ScenarioConfig, name: str = "sb3", description: str | None = None):
        self.policy = getattr(model, "policy", model)
        self.dict_space = observation_space(scenario)
        want = flat_observation_space(self.dict_space).shape
        have = tuple(self.policy.observation_space.shape or ())
        if have != want:
            raise ValueError(f"the SB3 policy takes observations of shape {have}; scenario {scenario.name} gives "
                             f"{want} (train it on MRTAVectorEnv of a scenario with the same N, G, q and beams)")
        self.name = name
        self.description = description or f"Stable-Baselines3 {type(self.policy).__name__}"

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        b, n = batch_dims(obs)
        flat = obs_to_vector(obs, self.dict_space).reshape(b * n, -1).cpu().numpy()
        actions, _ = self.policy.predict(flat, deterministic=deterministic)
        device = next(iter(obs.values())).device
        return PolicyOutput(torch.as_tensor(np.asarray(actions), dtype=torch.long, device=device).reshape(b, n, 2))


def _layers(state: dict[str, torch.Tensor], prefix: str) -> list[int]:
    sizes, i = [], 0
    while f"{prefix}.{i}.weight" in state:
        sizes.append(int(state[f"{prefix}.{i}.weight"].shape[0]))
        i += 2  # Linear, activation, Linear, ...
    return sizes


def _read_member(zf: zipfile.ZipFile, path: Path, name: str) -> bytes:
    """A member's bytes: its declared size bounded (:data:`MEMBER_BYTES`) before anything is read,
    then a bounded read, so neither a zip bomb nor a header that understates the size gets past."""
    limit = MEMBER_BYTES[name]
    try:
        info = zf.getinfo(name)
    except KeyError:
        raise ValueError(f"{path}: not a Stable-Baselines3 model zip (member {name} is missing)") from None
    if info.file_size > limit:
        raise ValueError(f"{path}: member {name} declares {info.file_size:,} bytes uncompressed, over the "
                         f"{limit:,}-byte bound (a zip bomb?); refused before reading")
    try:
        with zf.open(info) as fh:
            blob = fh.read(limit + 1)
    except (zipfile.BadZipFile, OSError, EOFError, RuntimeError, NotImplementedError, ValueError, zlib.error,
            lzma.LZMAError) as err:
        raise ValueError(f"{path}: member {name} is damaged or unreadable ({err})") from None
    if len(blob) > limit:
        raise ValueError(f"{path}: member {name} holds over {limit:,} bytes; refused")
    return blob


def _read_state(blob: bytes, path: Path) -> dict[str, torch.Tensor]:
    """``policy.pth`` as a state dict of tensors, loaded with ``weights_only=True`` (never unpickled)."""
    try:
        state = torch.load(io.BytesIO(blob), map_location="cpu", weights_only=True)
    except Exception:  # torch raises UnpicklingError, RuntimeError, EOFError, ... on what it refuses
        raise ValueError(f"{path}: member policy.pth is not a plain tensor state dict (pickled objects are never "
                         "loaded)") from None
    if not isinstance(state, dict):
        raise ValueError(f"{path}: member policy.pth holds a {type(state).__name__}, not a tensor state dict")
    bad = [k for k, v in state.items() if not isinstance(k, str) or not isinstance(v, torch.Tensor)]
    if bad:
        raise ValueError(f"{path}: member policy.pth: entry {bad[0]!r} is not a named tensor")
    return state


def _read_data(blob: bytes, path: Path) -> dict[str, Any]:
    """The ``data`` member as a JSON object whose ``policy_class`` is SB3's serialized-class object."""
    try:
        data = json.loads(blob.decode("utf-8"))
    except UnicodeDecodeError as err:
        raise ValueError(f"{path}: member data is not UTF-8 text (byte {err.start})") from None
    except (json.JSONDecodeError, RecursionError) as err:
        raise ValueError(f"{path}: member data is not JSON ({err})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: member data holds a JSON {type(data).__name__}, not SB3's object of fields")
    if not isinstance(data.get("policy_class", {}), dict):
        raise ValueError(f"{path}: member data: policy_class is a {type(data['policy_class']).__name__}, not SB3's "
                         "serialized class object")
    return data


def load_sb3_zip(path: str | Path, scenario: ScenarioConfig, device: str | torch.device = "cpu") -> SB3Policy:
    """An SB3 ``MlpPolicy`` PPO/A2C zip as an :class:`SB3Policy`, without unpickling anything.
    Every flaw is one ``ValueError`` naming the file and the member: the zip larger than
    :data:`MAX_ZIP_BYTES`, a member missing, declaring more than :data:`MEMBER_BYTES`, damaged,
    not UTF-8 / JSON of the right shape (``data``), or not a plain state dict of tensors (``policy.pth``)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_ZIP_BYTES:
            raise ValueError(f"{path}: {size:,} bytes, over the {MAX_ZIP_BYTES:,}-byte bound on a Stable-Baselines3 "
                             "model zip; refused before reading")
        with zipfile.ZipFile(path) as zf:
            state = _read_state(_read_member(zf, path, "policy.pth"), path)
            data = _read_data(_read_member(zf, path, "data"), path)
    except (OSError, zipfile.BadZipFile, EOFError) as err:
        raise ValueError(f"{path}: not a Stable-Baselines3 model zip ({err})") from None
    cls = str(data.get("policy_class", {}).get(":type:", "")) + str(data.get("policy_class", {}))
    if "ActorCriticPolicy" not in cls and "MlpPolicy" not in cls:
        raise ValueError(f"{path}: only SB3 MlpPolicy (ActorCriticPolicy) models are supported")
    kwargs = data.get("policy_kwargs", {})
    activation = "Tanh"  # SB3's default for on-policy MlpPolicy
    if isinstance(kwargs, dict) and "activation_fn" in kwargs:  # stored as text next to the pickled dict
        m = re.search(r"\.(\w+)'>", str(kwargs["activation_fn"]))
        if not m or m.group(1) not in ACTIVATIONS:
            raise ValueError(f"{path}: activation {kwargs['activation_fn']!r} is not one of {ACTIVATIONS}")
        activation = m.group(1)
    flat = flat_observation_space(observation_space(scenario))
    policy = ActorCriticPolicy(flat, action_space(scenario), lambda _: 0.0,
                               net_arch={"pi": _layers(state, "mlp_extractor.policy_net"),
                                         "vf": _layers(state, "mlp_extractor.value_net")},
                               activation_fn=getattr(torch.nn, activation))
    try:
        policy.load_state_dict(state, strict=True)
    except RuntimeError as err:
        raise ValueError(f"{path}: its weights do not fit an MlpPolicy for scenario {scenario.name} "
                         f"({str(err).splitlines()[0]})") from None
    policy.to(device).eval()
    return SB3Policy(policy, scenario, name=path.stem,
                     description=f"Stable-Baselines3 PPO MlpPolicy from {path} ({activation}); argmax actions")
