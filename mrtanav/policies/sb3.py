"""Stable-Baselines3 policies in mrtanav's evaluation (``pip install mrtanav[sb3]``).

A model trained on :class:`~mrtanav.env.gym_vector.MRTAVectorEnv` (flat observations) is run by
:class:`SB3Policy`, so ``evaluate``, ``compare`` and the report treat it like any other policy:

* Python: ``evaluate(SB3Policy(model, scenario), "paper-test", 2.0, "out")``;
* command line: ``mrtanav eval --policy sb3:model.zip``.

Loading a zip never unpickles it: SB3's ``model.save`` pickles parts of its ``data`` member
(spaces, schedules, classes), so :func:`load_sb3_zip` reads only ``policy.pth`` with
``torch.load(weights_only=True)`` and the plain-text fields of ``data``, and rebuilds an
``ActorCriticPolicy`` (``MlpPolicy``) from the layer shapes, the activation's name and this
scenario's spaces. Other SB3 policies (CNN, recurrent, custom extractors) are refused.
"""

from __future__ import annotations

import io
import json
import re
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.gym_vector import flat_observation_space, obs_to_vector
from mrtanav.env.spaces import action_space, observation_space
from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims

ACTIVATIONS = ("Tanh", "ReLU", "ELU", "LeakyReLU", "GELU", "SiLU")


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


def load_sb3_zip(path: str | Path, scenario: ScenarioConfig, device: str | torch.device = "cpu") -> SB3Policy:
    """An SB3 ``MlpPolicy`` PPO/A2C zip as an :class:`SB3Policy`, without unpickling anything."""
    from stable_baselines3.common.policies import ActorCriticPolicy

    path = Path(path)
    try:
        with zipfile.ZipFile(path) as zf:
            state = torch.load(io.BytesIO(zf.read("policy.pth")), map_location="cpu", weights_only=True)
            data = json.loads(zf.read("data").decode("utf-8"))
    except (OSError, KeyError, zipfile.BadZipFile, json.JSONDecodeError, RuntimeError) as err:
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
