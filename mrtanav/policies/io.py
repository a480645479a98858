"""Save and load a learned policy (the network weights and what is needed to rebuild it).

Training checkpoints (``mrtanav.train.checkpoint``) use the same ``model/`` tensors and
``policy`` metadata, so :func:`load_policy` reads a policy file or a full checkpoint alike. A file
labelled a policy must hold exactly the network's ``model/`` tensors and none of a checkpoint's
sections or counters: a checkpoint relabelled as a policy (its checksums recomputed) is refused
by its structure, naming what is off.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.fast_network import FastActorCritic, FastNetworkConfig
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.long import LongActorCritic, LongPolicy
from mrtanav.policies.networks import NetworkConfig, PaperActorCritic
from mrtanav.policies.set_network import SetActorCritic, SetNetworkConfig
from mrtanav.utils.config import from_dict, to_dict
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

# v2 / v3: the checksum covers the header too (mrtanav.utils.tensorfile)
POLICY_FORMAT = "mrtanav-policy-v2"
CHECKPOINT_FORMAT = "mrtanav-checkpoint-v3"
LEGACY_POLICY_FORMATS = ("mrtanav-policy-v1",)  # payload checksum only; still loaded
LEGACY_CHECKPOINT_FORMATS = ("mrtanav-checkpoint-v2",)  # payload checksum only; still resumed
OLD_CHECKPOINT_FORMATS = ("mrtanav-checkpoint-v1",)  # before the task seam: their weights still load as policies
CHECKPOINT_ONLY_METADATA = ("counters", "param_groups")  # written by save_checkpoint, never by save_policy


Net = PaperActorCritic | LongActorCritic | SetActorCritic | FastActorCritic


def policy_tensors(net: Net, weights: dict[str, torch.Tensor] | None = None
                   ) -> tuple[dict[str, torch.Tensor], dict[str, str]]:
    """``model/<param>`` tensors (``weights``, default the net's own) and the ``policy`` metadata
    (the network kind, its dimensions and config)."""
    if isinstance(net, (LongActorCritic, SetActorCritic, FastActorCritic)):
        meta = net.describe()
    else:
        meta = {"kind": "mrta", "n_robots": net.n_robots, "n_goals": net.n_goals, "q": net.q, "beams": net.beams,
                "K": net.K, "network": to_dict(net.cfg)}
    weights = net.state_dict() if weights is None else weights
    return {f"model/{k}": v for k, v in weights.items()}, {"policy": json.dumps(meta)}


def _construct(info: dict) -> Net:
    kind = info.get("kind", "mrta")
    if kind == "long":
        return LongActorCritic(int(info["beams"]), int(info["frames"]), float(info["log_std_init"]),
                               squash=bool(info.get("squash", True)))
    if kind == "mrta":
        return PaperActorCritic(int(info["n_robots"]), int(info["q"]), int(info["beams"]), int(info["K"]),
                                from_dict(NetworkConfig, info["network"], "network"),
                                n_goals=int(info.get("n_goals", info["n_robots"])))  # older files: G = N
    if kind == "set":
        return SetActorCritic(int(info["q"]), int(info["beams"]), int(info["K"]),
                              from_dict(SetNetworkConfig, info["network"], "network"))
    if kind == "fast":
        return FastActorCritic(int(info["q"]), int(info["beams"]), int(info["K"]),
                               from_dict(FastNetworkConfig, info["network"], "network"))
    raise ValueError(f"unknown policy kind {kind!r} (known: 'mrta', 'long', 'set', 'fast')")


def build_from(tensors: dict[str, torch.Tensor], meta: dict[str, str], path: Path | str,
               device: str | torch.device = "cpu") -> Net:
    """The network a file describes, with its weights. The description is checked against the
    file's tensors on torch's ``meta`` device first (no memory), so a file that declares other
    dimensions than its tensors have (e.g. huge ones) is refused before anything is allocated."""
    weights = {k[len("model/"):]: v for k, v in tensors.items() if k.startswith("model/")}
    try:
        info = json.loads(meta["policy"])
        if not isinstance(info, dict):
            raise ValueError("not a JSON object")
        with torch.device("meta"):
            shapes = {k: tuple(v.shape) for k, v in _construct(info).state_dict().items()}
    except (KeyError, ValueError, TypeError, RuntimeError, OverflowError) as err:
        raise TensorFileError(f"{path}: policy description missing or invalid ({err})") from None
    missing = sorted(set(shapes) - set(weights))
    if missing:
        raise TensorFileError(f"{path}: tensor model/{missing[0]} is missing ({len(missing)} missing in all)")
    extra = sorted(set(weights) - set(shapes))
    if extra:
        raise TensorFileError(f"{path}: unexpected tensor model/{extra[0]} for this network")
    bad = [k for k in shapes if tuple(weights[k].shape) != shapes[k]]
    if bad:
        raise TensorFileError(f"{path}: tensor model/{bad[0]} has shape {tuple(weights[bad[0]].shape)}, the described "
                              f"network needs {shapes[bad[0]]}")
    net = _construct(info)
    net.load_state_dict(weights, strict=True)
    return net.to(device)


def check_policy_structure(tensors: dict[str, torch.Tensor], meta: dict[str, str], path: Path | str) -> None:
    """Refuse a file labelled a policy that holds a checkpoint's tensors (``optim/``, ``env/``,
    ``rng/``) or metadata (counters, optimizer groups); :func:`build_from` then checks that the
    ``model/`` tensors are exactly the network's."""
    foreign = sorted(k for k in tensors if not k.startswith("model/"))
    if foreign:
        raise TensorFileError(f"{path}: labelled {meta.get('format')} but holds tensor {foreign[0]} ({len(foreign)} "
                              "tensors that are not network weights in all; optimizer or environment state belongs "
                              "only in a checkpoint): refused")
    keys = [k for k in CHECKPOINT_ONLY_METADATA if k in meta]
    if keys:
        raise TensorFileError(f"{path}: labelled {meta.get('format')} but holds checkpoint metadata {keys[0]!r}: "
                              "refused")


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


def load_policy(path: str | Path, device: str | torch.device = "cpu", seed: int = 0, name: str | None = None,
                task: TaskSpec | None = None) -> ActorCriticPolicy | LongPolicy:
    """An :class:`ActorCriticPolicy` (a :class:`SetPolicy` for the any-N network, a
    :class:`LongPolicy` for Long et al.'s) from a policy file or a checkpoint. ``name`` labels its
    results (default: its class's); ``task`` replaces the task the file records."""
    tensors, meta = read_tensors(path, (POLICY_FORMAT, CHECKPOINT_FORMAT),
                                 legacy=(*LEGACY_POLICY_FORMATS, *LEGACY_CHECKPOINT_FORMATS, *OLD_CHECKPOINT_FORMATS))
    if meta.get("format") in (POLICY_FORMAT, *LEGACY_POLICY_FORMATS):
        check_policy_structure(tensors, meta, path)
    net = build_from(tensors, meta, path, device)
    task = task or read_task(meta, path)
    gen = torch.Generator(device=device)
    gen.manual_seed(seed)
    if isinstance(net, LongActorCritic):
        return LongPolicy(net, gen, task=task, name=name)
    if isinstance(net, SetActorCritic):
        return SetPolicy(net, gen, task, name=name)
    if isinstance(net, FastActorCritic):
        return FastPolicy(net, gen, task, name=name)
    return ActorCriticPolicy(net, gen, task, name=name)
