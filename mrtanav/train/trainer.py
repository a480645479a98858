"""The training loop: collect (Alg. 1 lines 3-15), GAE, update (lines 16-29), log, checkpoint."""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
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
from mrtanav.train.rollout import EpisodeStats, RolloutBuffer, collect
from mrtanav.utils.config import to_dict
from mrtanav.utils.device import resolve_device
from mrtanav.utils.memory import check_fits, rollout_bytes
from mrtanav.utils.state import generator_state
from mrtanav.utils.tensorfile import TensorFileError
from mrtanav.utils.threads import apply_threads


def make_optimizer(params: Any, lr: float, eps: float) -> torch.optim.Adam:
    """Adam (fused where the build has it). Every step bumps the parameters' version counters:
    fused Adam writes them in place without doing so, and the acting paths' cached weights
    (:class:`~mrtanav.policies.fast_actor.FastActor`, ``inference.PaperActor``) are keyed on
    those counters; without the bump a quick evaluation during training acted with stale weights."""
    try:
        opt = torch.optim.Adam(params, lr=lr, eps=eps, fused=True)
    except (RuntimeError, TypeError):  # fused Adam is missing on some builds/devices
        opt = torch.optim.Adam(params, lr=lr, eps=eps, foreach=True)
    opt.register_step_post_hook(_bump_versions)
    return opt


def _bump_versions(opt: torch.optim.Optimizer, args: Any, kwargs: Any) -> None:
    for group in opt.param_groups:
        for p in group["params"]:
            torch.autograd.graph.increment_version(p)


@dataclass
class Snapshot:
    """The state at an iteration boundary (what a checkpoint holds)."""

    model: dict[str, torch.Tensor]
    optim: dict[str, Any]
    env: dict[str, torch.Tensor]
    rng: dict[str, torch.Tensor]
    counters: Counters


MIX_SEED_STRIDE = 1000  # env.mix group g is seeded with run.seed + 1000 g


class Trainer:
    """Builds the environment, networks and optimizer from a :class:`TrainConfig`.

    ``train_iteration()`` runs one iteration and returns its log row; ``snapshot()`` and
    ``save(path)`` capture the boundary state; ``restore(checkpoint)`` continues a run exactly.
    """

    def __init__(self, cfg: TrainConfig):
        self.cfg = cfg
        apply_threads(cfg.run.threads)
        self.device = resolve_device(cfg.run.device)
        groups = cfg.groups()
        scenario = groups[0][0]
        need = sum(rollout_bytes(cfg.ppo.rollout_steps, b, s.n_robots, s.G, s.observation.q, s.lidar.beams)
                   for s, b in groups)
        check_fits(need, f"ppo.rollout_steps {cfg.ppo.rollout_steps} with env.num_envs {cfg.env.num_envs}",
                   "the rollout buffer holds every observation of an iteration")
        seed = cfg.run.seed
        self.method = cfg.method_object()
        self.task = self.method.task(cfg)
        # group 0 is env.scenario (seeded with the run seed); env.mix groups follow with seeds seed + 1000 g
        self.envs = [BatchedEnv(scen, n_envs, self.device, seed=seed + MIX_SEED_STRIDE * g, compile=cfg.env.compile,
                                task=self.task) for g, (scen, n_envs) in enumerate(groups)]
        self.policy: LearnedPolicy = self.method.make_policy(scenario, cfg, seed, self.device)
        if cfg.ppo.shield:  # masked logits in acting and in the loss (docs/shield.md)
            from mrtanav.policies.shield_policy import ShieldedPolicy

            if self.method.continuous:
                raise ValueError(f"ppo.shield: method {self.method.name!r} has continuous actions; the shield "
                                 "masks discrete classes")
            self.policy = ShieldedPolicy(self.policy, scenario, cfg=cfg.shield, device=self.device)
        self.obs_groups = [env.reset(seed=seed + MIX_SEED_STRIDE * g)[0] for g, env in enumerate(self.envs)]
        self.policy.generator.manual_seed(seed + 1)
        self.shuffle = torch.Generator(device=self.device)
        self.shuffle.manual_seed(seed + 2)
        if cfg.run.init_from:
            self._init_from(cfg.run.init_from, cfg.run.init_exclude, cfg.run.init_only)
        self.reference = self._reference(cfg)
        self.optimizer = make_optimizer(self.policy.net.parameters(), cfg.ppo.lr, cfg.ppo.adam_eps)
        dtype = torch.float32 if self.method.continuous else torch.long
        compact = getattr(self.policy, "compact_obs", None)  # the buffer holds what the network reads
        self.buffers = [RolloutBuffer(cfg.ppo.rollout_steps, env.B, env.N, obs if compact is None else compact(obs),
                                      self.device, dtype) for env, obs in zip(self.envs, self.obs_groups)]
        self.counters = Counters()
        self.robot_steps_per_iteration = cfg.ppo.rollout_steps * sum(env.B * env.N for env in self.envs)

    # the main group (the only one without env.mix)
    @property
    def env(self) -> BatchedEnv:
        return self.envs[0]

    @property
    def buffer(self) -> RolloutBuffer:
        return self.buffers[0]

    @property
    def obs(self) -> dict[str, torch.Tensor]:
        return self.obs_groups[0]

    def _reference(self, cfg: TrainConfig) -> LearnedPolicy | None:
        """pi_ref of ``ppo.ref_kl``: a frozen copy of the policy as ``run.init_from`` left it."""
        if cfg.ppo.ref_kl == 0 and cfg.ppo.ref_kl_final == 0:
            return None
        if not cfg.run.init_from:
            raise ValueError("ppo.ref_kl: the KL term needs a reference policy: give run.init_from (--init-from, or "
                             "init: previous in a recipe stage)")
        reference = copy.deepcopy(self.policy)
        for p in reference.net.parameters():
            p.requires_grad_(False)
        return reference

    def _init_from(self, path: str, exclude: list[str], only: list[str] | None = None) -> None:
        """Weights from a policy/checkpoint file, except names starting with an ``exclude`` prefix;
        with ``only``, just the parameters starting with those prefixes (same names and shapes)."""
        source = load_policy(path).net.state_dict()
        upgrade = getattr(self.policy.net, "upgrade_state", None)
        source = source if upgrade is None else upgrade(source)
        own = self.policy.net.state_dict()
        if only:
            picked = {k: v for k, v in source.items() if any(k.startswith(p) for p in only)}
            bad = [k for k, v in picked.items() if k not in own or own[k].shape != v.shape]
            if not picked or bad:
                raise ValueError(f"init_only {only}: {'no parameter of ' + path + ' matches' if not picked else ''}"
                                 f"{'parameters missing or shaped differently here: ' + str(bad[:3]) if bad else ''}")
            self.policy.net.load_state_dict({**own, **picked})
            return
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
    def train_iteration(self, on_step: Callable[[int], None] | None = None) -> dict[str, float | int]:
        """One PPO iteration; ``on_step(robot_steps)`` is called after every rollout step (progress)."""
        cfg = self.cfg.ppo
        it = self.counters.iteration
        lr = learning_rate(cfg, it, self.n_iterations)
        for group in self.optimizer.param_groups:
            group["lr"] = lr
        t0 = time.perf_counter()
        episodes = EpisodeStats()
        per_group = []
        for g, (env, buf) in enumerate(zip(self.envs, self.buffers)):
            own = EpisodeStats()
            self.obs_groups[g], _ = collect(env, self.policy, buf, self.obs_groups[g], cfg.reward_scale,
                                            cfg.bootstrap_truncated, stats=(episodes, own), on_step=on_step,
                                            veto_penalty=cfg.shield_penalty)
            per_group.append(own)
        t1 = time.perf_counter()
        gae = [compute_gae(buf.reward, buf.value, buf.active, buf.done, buf.boot_value, buf.last_value,
                           cfg.gamma, cfg.lam) for buf in self.buffers]
        ref_coef = cfg.ref_kl + (cfg.ref_kl_final - cfg.ref_kl) * min(1.0, it / max(1, self.n_iterations - 1))
        stats = ppo_update(self.policy, self.optimizer, self.buffers, [a for a, _ in gae], [r for _, r in gae],
                           cfg, self.shuffle, self.reference, ref_coef)
        t2 = time.perf_counter()
        samples = sum(int(buf.active.sum()) for buf in self.buffers)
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
        if len(self.envs) > 1:  # each group's success rate, named after its scenario and position
            for g, (env, own) in enumerate(zip(self.envs, per_group)):
                row[f"group{g}_{env.cfg.name}_success_rate"] = own.summary().get("success_rate", float("nan"))
        row.pop("minibatches", None)
        return row

    # ---------------------------------------------------------- state / files
    def snapshot(self) -> Snapshot:
        opt = self.optimizer.state_dict()
        optim = {"state": {i: {k: v.clone() if isinstance(v, torch.Tensor) else v for k, v in st.items()}
                           for i, st in opt["state"].items()}, "param_groups": opt["param_groups"]}
        return Snapshot({k: v.clone() for k, v in self.policy.net.state_dict().items()}, optim,
                        self._env_state(),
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
            self._load_env_state(ckpt.section("env"))
            rng = ckpt.section("rng")
            self.policy.generator.set_state(rng["policy"])
            self.shuffle.set_state(rng["shuffle"])
        except (RuntimeError, ValueError, KeyError) as err:
            where = f"{ckpt.path}: " if ckpt.path else ""
            detail = f"tensor {err.args[0]!r} is missing" if isinstance(err, KeyError) else str(err)
            raise TensorFileError(f"{where}checkpoint does not fit this configuration ({detail})") from None
        self.obs_groups = [env.observe() for env in self.envs]
        self.counters = Counters(**vars(ckpt.counters))

    def _env_state(self) -> dict[str, torch.Tensor]:
        """Every group's environment state: group 0 unprefixed (as a single-group run), group g >= 1
        under ``mix<g>.``."""
        state = dict(self.envs[0].state_dict())
        for g, env in enumerate(self.envs[1:], 1):
            state.update({f"mix{g}.{k}": v for k, v in env.state_dict().items()})
        return state

    def _load_env_state(self, state: dict[str, torch.Tensor]) -> None:
        mixed = {k for k in state if k.startswith("mix") and "." in k and k[3:k.index(".")].isdigit()}
        self.envs[0].load_state_dict({k: v for k, v in state.items() if k not in mixed})
        for g, env in enumerate(self.envs[1:], 1):
            pre = f"mix{g}."
            env.load_state_dict({k[len(pre):]: v for k, v in state.items() if k.startswith(pre)})
        extra = {k for k in mixed if int(k[3:k.index(".")]) >= len(self.envs)}
        if extra:
            raise ValueError(f"the checkpoint holds more environment groups than env.mix ({sorted(extra)[0]})")

    def save_policy(self, path: str | Path) -> None:
        default = "navigation" if self.method.continuous else "mrta"
        save_policy(path, self.policy.net, {"config": yaml.safe_dump(to_dict(self.cfg.resolved()), sort_keys=False),
                                            "iteration": str(self.counters.iteration),
                                            "robot_steps": str(self.counters.robot_steps)},
                    task=None if self.task.name == default and self.method.name in ("mrta", "long") else self.task)

    def checkpoint_path(self, out: str | Path) -> Path:
        return Path(out) / CHECKPOINT_NAME
