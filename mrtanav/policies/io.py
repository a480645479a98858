"""Save and load a learned policy (the network weights and what is needed to rebuild it).

Training checkpoints (``mrtanav.train.checkpoint``) use the same ``model/`` tensors and
``policy`` metadata, so :func:`load_policy` reads a policy file or a full checkpoint alike.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.long import LongActorCritic, LongPolicy
from mrtanav.policies.networks import NetworkConfig, PaperActorCritic
from mrtanav.policies.set_network import SetActorCritic, SetNetworkConfig
from mrtanav.utils.config import from_dict, to_dict
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

POLICY_FORMAT = "mrtanav-policy-v1"
CHECKPOINT_FORMAT = "mrtanav-checkpoint-v2"  # v2: the task seam (environment state by task)
OLD_CHECKPOINT_FORMATS = ("mrtanav-checkpoint-v1",)  # their weights still load as policies


Net = PaperActorCritic | LongActorCritic | SetActorCritic


def policy_tensors(net: Net, weights: dict[str, torch.Tensor] | None = None
                   ) -> tuple[dict[str, torch.Tensor], dict[str, str]]:
    """``model/<param>`` tensors (``weights``, default the net's own) and the ``policy`` metadata
    (the network kind, its dimensions and config)."""
    if isinstance(net, (LongActorCritic, SetActorCritic)):
        meta = net.describe()
    else:
        meta = {"kind": "mrta", "n_robots": net.n_robots, "n_goals": net.n_goals, "q": net.q, "beams": net.beams,
                "K": net.K, "network": to_dict(net.cfg)}
    weights = net.state_dict() if weights is None else weights
    return {f"model/{k}": v for k, v in weights.items()}, {"policy": json.dumps(meta)}


def build_from(tensors: dict[str, torch.Tensor], meta: dict[str, str], path: Path | str,
               device: str | torch.device = "cpu") -> Net:
    try:
        info = json.loads(meta["policy"])
        kind = info.get("kind", "mrta")
        if kind == "long":
            net: Net = LongActorCritic(int(info["beams"]), int(info["frames"]), float(info["log_std_init"]),
                                       squash=bool(info.get("squash", True)))
        elif kind == "mrta":
            net = PaperActorCritic(int(info["n_robots"]), int(info["q"]), int(info["beams"]), int(info["K"]),
                                   from_dict(NetworkConfig, info["network"], "network"),
                                   n_goals=int(info.get("n_goals", info["n_robots"])))  # older files: G = N
        elif kind == "set":
            net = SetActorCritic(int(info["q"]), int(info["beams"]), int(info["K"]),
                                 from_dict(SetNetworkConfig, info["network"], "network"))
        else:
            raise ValueError(f"unknown policy kind {kind!r} (known: 'mrta', 'long', 'set')")
    except (KeyError, ValueError, TypeError) as err:
        raise TensorFileError(f"{path}: policy description missing or invalid ({err})") from None
    weights = {k[len("model/"):]: v for k, v in tensors.items() if k.startswith("model/")}
    try:
        net.load_state_dict(weights, strict=True)
    except RuntimeError as err:
        raise TensorFileError(f"{path}: weights do not fit the network ({err})") from None
    return net.to(device)


def save_policy(path: str | Path, net: Net, extra: dict[str, str] | None = None,
                task: TaskSpec | None = None) -> None:
    """Write the policy file; ``task`` (the task it was trained in) is recorded when it is not the
    network kind's default (``mrta`` for the paper network)."""
    tensors, meta = policy_tensors(net)
    if task is not None:
        meta["task"] = task_json(task)
    write_tensors(path, tensors, {**meta, **(extra or {})}, POLICY_FORMAT)


def task_json(task: TaskSpec) -> str:
    """The task name and its JSON-representable options (others fall back to the task's defaults)."""
    opts = {k: v for k, v in task.options.items() if isinstance(v, (str, int, float, bool))}
    return json.dumps({"name": task.name, "options": opts})


def read_task(meta: dict[str, str], path: Path | str) -> TaskSpec | None:
    if "task" not in meta:
        return None
    try:
        data = json.loads(meta["task"])
        return TaskSpec(str(data["name"]), dict(data.get("options", {})))
    except (KeyError, ValueError, TypeError) as err:
        raise TensorFileError(f"{path}: task description invalid ({err})") from None


def load_policy(path: str | Path, device: str | torch.device = "cpu", seed: int = 0
                ) -> ActorCriticPolicy | LongPolicy:
    """An :class:`ActorCriticPolicy` (a :class:`SetPolicy` for the any-N network, a
    :class:`LongPolicy` for Long et al.'s) from a policy file or a checkpoint."""
    tensors, meta = read_tensors(path, (POLICY_FORMAT, CHECKPOINT_FORMAT, *OLD_CHECKPOINT_FORMATS))
    net = build_from(tensors, meta, path, device)
    task = read_task(meta, path)
    gen = torch.Generator(device=device)
    gen.manual_seed(seed)
    if isinstance(net, LongActorCritic):
        policy = LongPolicy(net, gen)
        if task is not None:
            policy.task = task
        return policy
    if isinstance(net, SetActorCritic):
        return SetPolicy(net, gen, task)
    return ActorCriticPolicy(net, gen, task)
