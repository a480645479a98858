"""Training checkpoints: one safetensors file with everything needed to continue exactly.

Tensors: ``model/*`` (pi_theta and V_phi), ``optim/<i>/<key>`` (Adam moments and step counts),
``env/*`` (the whole batched environment, see ``BatchedEnv.state_dict``) and ``rng/*`` (the
sampling and shuffling generators). Metadata: the resolved training config (YAML), the counters
and the optimizer's hyper-parameters (JSON). Written atomically; read back with a checksum, so a
missing, truncated or corrupt checkpoint is refused (never a silent fresh start). Nothing is
unpickled. A state whose weights or optimizer moments are not finite (a diverged update, e.g.
``ppo.adam_eps: 0``) is never written: :class:`NonFiniteStateError` names the iteration and the
tensor, and the checkpoint already on disk (the last finite state) stays, so ``--resume`` can go on.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
import yaml

from mrtanav.policies.io import (
    CHECKPOINT_FORMAT,
    LEGACY_CHECKPOINT_FORMATS,
    OLD_CHECKPOINT_FORMATS,
    Net,
    policy_tensors,
)
from mrtanav.train.config import TrainConfig, load_train_config
from mrtanav.utils.config import ConfigError, to_dict
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

CHECKPOINT_NAME = "checkpoint.safetensors"
SECTIONS = ("model", "optim", "env", "rng")  # every tensor of a checkpoint is in one of them


class NonFiniteStateError(ValueError):
    """The training state holds NaN or infinite values: nothing is written."""


@dataclass
class Counters:
    iteration: int = 0  # completed iterations
    robot_steps: int = 0  # T x B x N per iteration, summed
    samples: int = 0  # transitions that entered the loss (active robots)
    wall_time_s: float = 0.0  # training wall time, summed over sessions


def optimizer_tensors(sd: dict[str, Any]) -> tuple[dict[str, torch.Tensor], str]:
    """Tensors and JSON param groups of an optimizer ``state_dict()``."""
    tensors = {f"optim/{i}/{k}": v for i, st in sd["state"].items() for k, v in st.items()
               if isinstance(v, torch.Tensor)}
    return tensors, json.dumps(sd["param_groups"])


def load_optimizer(opt: torch.optim.Optimizer, tensors: dict[str, torch.Tensor], groups_json: str,
                   partial: bool = False) -> None:
    """Restore from ``<i>/<key>`` tensors (the checkpoint's ``optim`` section) and JSON groups;
    ``partial``: some parameters may have no state (they never had a gradient, e.g. the critic's
    under an imitation loss)."""
    state: dict[int, dict[str, torch.Tensor]] = {}
    for key, value in tensors.items():
        i, k = key.split("/", 1)
        state.setdefault(int(i), {})[k] = value
    params = [p for g in opt.param_groups for p in g["params"]]
    n_params = len(params)
    if state and len(state) != n_params and not partial:
        raise ValueError(f"optimizer state covers {len(state)} parameters, the network has {n_params}")
    need = ("step", "exp_avg", "exp_avg_sq") if isinstance(opt, torch.optim.Adam) else ()
    for i, st in sorted(state.items()):
        gone = [k for k in need if k not in st]
        if gone or not 0 <= i < n_params:
            what = f"tensor optim/{i}/{gone[0]} is missing" if gone else f"optim/{i} names no parameter"
            raise ValueError(f"optimizer state: {what}")
        for k in ("exp_avg", "exp_avg_sq"):
            if k in st and tuple(st[k].shape) != tuple(params[i].shape):
                raise ValueError(f"optimizer state: optim/{i}/{k} has shape {tuple(st[k].shape)}, its parameter "
                                 f"{tuple(params[i].shape)}")
    groups = json.loads(groups_json)
    for g in groups:
        g["betas"] = tuple(g.get("betas", (0.9, 0.999)))
    opt.load_state_dict({"state": state, "param_groups": groups})


def save_checkpoint(path: str | Path, cfg: TrainConfig, net: Net, weights: dict[str, torch.Tensor],
                    optim_state: dict[str, Any], env_state: dict[str, torch.Tensor], rng: dict[str, torch.Tensor],
                    counters: Counters) -> None:
    """Write ``weights`` (a state dict of ``net``'s architecture) and the rest of the state; refuse
    (:class:`NonFiniteStateError`) a non-finite weight or optimizer moment, writing nothing."""
    model, policy_meta = policy_tensors(net, weights)
    optim, groups = optimizer_tensors(optim_state)
    for name, t in {**model, **optim}.items():
        if t.is_floating_point() and not bool(torch.isfinite(t).all()):
            raise NonFiniteStateError(
                f"training diverged at iteration {counters.iteration} ({counters.robot_steps:,} robot-steps): "
                f"{name} holds NaN or infinite values, so no checkpoint was written ({Path(path).name} on disk, "
                "if any, is the last finite state; check ppo.lr, ppo.adam_eps and the reward scale)")
    tensors = {**model, **optim, **{f"env/{k}": v for k, v in env_state.items()},
               **{f"rng/{k}": v for k, v in rng.items()}}
    meta = {**policy_meta, "config": yaml.safe_dump(to_dict(cfg.resolved()), sort_keys=False), "param_groups": groups,
            "counters": json.dumps(vars(counters))}
    write_tensors(path, tensors, meta, CHECKPOINT_FORMAT)


@dataclass
class Checkpoint:
    cfg: TrainConfig
    tensors: dict[str, torch.Tensor]
    meta: dict[str, str]
    counters: Counters
    path: str = ""

    def section(self, prefix: str) -> dict[str, torch.Tensor]:
        return {k[len(prefix) + 1:]: v for k, v in self.tensors.items() if k.startswith(prefix + "/")}


def read_checkpoint(path: str | Path) -> Checkpoint:
    """Read and verify a checkpoint; raises :class:`TensorFileError` with the reason.

    Checkpoints of an older format (v1, before the task seam stored the environment by task) are
    refused with a message: their environment state cannot be restored exactly, but their
    weights still load as a policy (``--init-from`` or ``mrtanav eval --policy``).
    """
    tensors, meta = read_tensors(path, CHECKPOINT_FORMAT, legacy=(*LEGACY_CHECKPOINT_FORMATS, *OLD_CHECKPOINT_FORMATS))
    if meta.get("format") in OLD_CHECKPOINT_FORMATS:
        raise TensorFileError(f"{path}: a {meta['format']} checkpoint from an older mrtanav; its environment state "
                              "cannot be resumed by this version. Start a new run, optionally from its weights "
                              f"(--init-from {path}); evaluating it with --policy still works")
    stray = sorted(k for k in tensors if k.split("/", 1)[0] not in SECTIONS or "/" not in k)
    if stray:
        raise TensorFileError(f"{path}: tensor {stray[0]!r} is in none of a checkpoint's sections "
                              f"({', '.join(s + '/' for s in SECTIONS)}): refused")
    if not any(k.startswith("model/") for k in tensors):
        raise TensorFileError(f"{path}: a checkpoint without network weights (no model/ tensor): refused")
    try:
        cfg = load_train_config(yaml.safe_load(meta["config"]))
        counters = Counters(**json.loads(meta["counters"]))
        json.loads(meta["param_groups"])
    except (KeyError, TypeError, ValueError, ConfigError, yaml.YAMLError) as err:
        raise TensorFileError(f"{path}: checkpoint metadata missing or invalid ({err})") from None
    return Checkpoint(cfg, tensors, meta, counters, str(path))
