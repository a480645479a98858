"""The training loop: collect (Alg. 1 lines 3-15), GAE, update (lines 16-29), log, checkpoint."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
import yaml

from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.base import LearnedPolicy
from mrtanav.policies.io import load_policy, save_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, Checkpoint, Counters, load_optimizer, save_checkpoint
from mrtanav.train.config import TrainConfig
from mrtanav.train.ppo import compute_gae, iterations_for, learning_rate, ppo_update
from mrtanav.train.rollout import RolloutBuffer, collect
from mrtanav.utils.config import to_dict
from mrtanav.utils.state import generator_state
from mrtanav.utils.tensorfile import TensorFileError


def resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ValueError("device 'cuda' requested but CUDA is not available; use --device cpu or auto")
    return torch.device(name)


def make_optimizer(params: Any, lr: float, eps: float) -> torch.optim.Adam:
    try:
        return torch.optim.Adam(params, lr=lr, eps=eps, fused=True)
    except (RuntimeError, TypeError):  # fused Adam is missing on some builds/devices
        return torch.optim.Adam(params, lr=lr, eps=eps, foreach=True)


@dataclass
class Snapshot:
    """The state at an iteration boundary (what a checkpoint holds)."""

    model: dict[str, torch.Tensor]
    optim: dict[str, Any]
    env: dict[str, torch.Tensor]
    rng: dict[str, torch.Tensor]
    counters: Counters


class Trainer:
    """Builds the environment, networks and optimizer from a :class:`TrainConfig`.

    ``train_iteration()`` runs one iteration and returns its log row; ``snapshot()`` and
    ``save(path)`` capture the boundary state; ``restore(checkpoint)`` continues a run exactly.
    """

    def __init__(self, cfg: TrainConfig):
        self.cfg = cfg
        if cfg.run.threads is not None:
            torch.set_num_threads(cfg.run.threads)
        self.device = resolve_device(cfg.run.device)
        scenario = cfg.scenario()
        seed = cfg.run.seed
        self.method = cfg.method_object()
        self.task = self.method.task(cfg)
        self.env = BatchedEnv(scenario, cfg.env.num_envs, self.device, seed=seed, compile=cfg.env.compile,
                              task=self.task)
        self.policy: LearnedPolicy = self.method.make_policy(scenario, cfg, seed, self.device)
        self.obs, _ = self.env.reset(seed=seed)
        self.policy.generator.manual_seed(seed + 1)
        self.shuffle = torch.Generator(device=self.device)
        self.shuffle.manual_seed(seed + 2)
        if cfg.run.init_from:
            self._init_from(cfg.run.init_from, cfg.run.init_exclude)
        self.optimizer = make_optimizer(self.policy.net.parameters(), cfg.ppo.lr, cfg.ppo.adam_eps)
        self.buffer = RolloutBuffer(cfg.ppo.rollout_steps, cfg.env.num_envs, scenario.n_robots, self.obs, self.device,
                                    torch.float32 if self.method.continuous else torch.long)
        self.counters = Counters()
        self.robot_steps_per_iteration = cfg.ppo.rollout_steps * cfg.env.num_envs * scenario.n_robots

    def _init_from(self, path: str, exclude: list[str]) -> None:
        """Weights from a policy/checkpoint file, except names starting with an ``exclude`` prefix."""
        source = load_policy(path).net.state_dict()
        own = self.policy.net.state_dict()
        if set(source) != set(own):
            extra, missing = sorted(set(source) - set(own))[:3], sorted(set(own) - set(source))[:3]
            raise ValueError(f"init_from {path}: its network does not match this config's "
                             f"(unexpected {extra}, missing {missing})")
        unknown = [p for p in exclude if not any(k.startswith(p) for k in own)]
        if unknown:
            raise ValueError(f"init_exclude {unknown} match no parameter; parameters: {sorted(own)}")
        keep = {k: v for k, v in source.items() if not any(k.startswith(p) for p in exclude)}
        self.policy.net.load_state_dict({**own, **keep})

    @property
    def n_iterations(self) -> int:
        return iterations_for(self.cfg.run.total_steps, self.robot_steps_per_iteration)

    # ---------------------------------------------------------------- the loop
    def train_iteration(self) -> dict[str, float | int]:
        cfg, buf = self.cfg.ppo, self.buffer
        it = self.counters.iteration
        lr = learning_rate(cfg, it, self.n_iterations)
        for group in self.optimizer.param_groups:
            group["lr"] = lr
        t0 = time.perf_counter()
        self.obs, episodes = collect(self.env, self.policy, buf, self.obs, cfg.reward_scale, cfg.bootstrap_truncated)
        t1 = time.perf_counter()
        adv, ret = compute_gae(buf.reward, buf.value, buf.active, buf.done, buf.boot_value, buf.last_value,
                               cfg.gamma, cfg.lam)
        stats = ppo_update(self.policy, self.optimizer, buf, adv, ret, cfg, self.shuffle)
        t2 = time.perf_counter()
        samples = int(buf.active.sum())
        c = self.counters
        c.iteration += 1
        c.robot_steps += self.robot_steps_per_iteration
        c.samples += samples
        c.wall_time_s += t2 - t0
        row: dict[str, float | int] = {
            "iteration": c.iteration, "robot_steps": c.robot_steps, "samples": c.samples,
            "wall_time_s": c.wall_time_s, **episodes.summary(), **stats, "learning_rate": lr,
            "samples_per_s": self.robot_steps_per_iteration / (t2 - t0), "rollout_s": t1 - t0, "update_s": t2 - t1,
        }
        row.pop("minibatches", None)
        return row

    # ---------------------------------------------------------- state / files
    def snapshot(self) -> Snapshot:
        opt = self.optimizer.state_dict()
        optim = {"state": {i: {k: v.clone() if isinstance(v, torch.Tensor) else v for k, v in st.items()}
                           for i, st in opt["state"].items()}, "param_groups": opt["param_groups"]}
        return Snapshot({k: v.clone() for k, v in self.policy.net.state_dict().items()}, optim,
                        self.env.state_dict(),
                        {"policy": generator_state(self.policy.generator), "shuffle": generator_state(self.shuffle)},
                        Counters(**vars(self.counters)))

    def save(self, path: str | Path, snap: Snapshot | None = None) -> None:
        """Write a checkpoint of ``snap`` (default: the current state) atomically."""
        snap = snap or self.snapshot()
        save_checkpoint(path, self.cfg, self.policy.net, snap.model, snap.optim, snap.env, snap.rng, snap.counters)

    def restore(self, ckpt: Checkpoint) -> None:
        try:
            self.policy.net.load_state_dict(ckpt.section("model"), strict=True)
            load_optimizer(self.optimizer, ckpt.section("optim"), ckpt.meta["param_groups"])
            self.env.load_state_dict(ckpt.section("env"))
            rng = ckpt.section("rng")
            self.policy.generator.set_state(rng["policy"])
            self.shuffle.set_state(rng["shuffle"])
        except (RuntimeError, ValueError, KeyError) as err:
            raise TensorFileError(f"checkpoint does not fit this configuration ({err})") from None
        self.obs = self.env.observe()
        self.counters = Counters(**vars(ckpt.counters))

    def save_policy(self, path: str | Path) -> None:
        default = "navigation" if self.method.continuous else "mrta"
        save_policy(path, self.policy.net, {"config": yaml.safe_dump(to_dict(self.cfg.resolved()), sort_keys=False),
                                            "iteration": str(self.counters.iteration),
                                            "robot_steps": str(self.counters.robot_steps)},
                    task=None if self.task.name == default and self.method.name in ("mrta", "long") else self.task)

    def checkpoint_path(self, out: str | Path) -> Path:
        return Path(out) / CHECKPOINT_NAME
