"""A DAgger stage of a recipe (``kind: dagger``): distil ``expert`` into the student, resumably.

The stage's training config builds the student and its worlds exactly as a PPO stage would (the
method, network, scenario, ``num_envs``, ``run.init_from``); :mod:`mrtanav.train.imitation` runs
the rounds. The stage's budget ``steps`` is in robot-steps, as for PPO: the number of rounds is
ceil(steps / (steps_per_round x num_envs x N)). Into the stage folder it writes

* ``dagger.safetensors`` after every round: the student, Adam's state, the aggregated labelled
  samples, the generators and the per-round records (``--resume`` continues from it);
* ``progress.csv``: one row per round (beta, samples, the student's loss and agreement with the
  expert on the states it just visited, the training loss, robot-steps, wall time);
* at the end ``policy.safetensors`` and a ``checkpoint.safetensors`` at the stage's robot-steps,
  so the recipe treats the stage like any finished one and the next stage starts from its weights.

Deviation from a continuous DAgger run (once here and in ``docs/fidelity.md``): every round starts
its worlds afresh, reset with a seed of (run seed, round), and the expert's memory afresh, so that
a round depends only on what the checkpoint holds and a resumed stage is bitwise the uninterrupted
one. One environment group only: a stage with ``env.mix`` is refused (the samples of different N
have different shapes); a curriculum over N is a sequence of stages. ``imitation.carry`` starts a
stage's buffer with the previous DAgger stage's samples (same N, G and view: e.g. scale-8 then
dense-8), so that a later stage keeps learning from the earlier states instead of forgetting them.
``imitation.shield`` lets the student drive behind the action shield while collecting (the policy
deployed with ``+shield``), so the expert labels the states where the shield stops the student;
``imitation.shield_labels`` projects each label onto the shield's admissible classes (the expert's
class where admissible, else the admissible class nearest to it), so that no label is an action the
shield would veto (how often the expert's labels are: ``tools/shield_label_veto.py``).
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import torch

from mrtanav.policies.expert import Expert
from mrtanav.policies.shield_policy import ShieldedPolicy, project_classes
from mrtanav.train.checkpoint import load_optimizer, optimizer_tensors
from mrtanav.train.config import TrainConfig
from mrtanav.train.imitation import Collector, ImitationConfig, LabelBuffer, fit, imitation_loss
from mrtanav.train.trainer import Trainer
from mrtanav.utils.config import ConfigError, from_dict, to_dict
from mrtanav.utils.files import write_csv
from mrtanav.utils.lock import remove_leftover_temp_files
from mrtanav.utils.signals import interrupt_guard
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

DAGGER_NAME = "dagger.safetensors"
DAGGER_FORMAT = "mrtanav-dagger-v1"
ROUND_SEED_STRIDE = 7919  # round r's worlds are reset with run.seed + 7919 (r + 1)
COLUMNS = ("round", "beta", "samples", "buffer", "loss_on_new_states", "agreement_on_new_states", "train_loss",
           "robot_steps", "wall_time_s")


def labelled_samples(path: str | Path) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
    """The aggregated samples of a DAgger stage's ``dagger.safetensors``: the prepared observations
    and the expert's classes (TensorFileError for another file or one without samples)."""
    tensors, _ = read_tensors(path, DAGGER_FORMAT)
    obs = {k[len("buffer/obs/"):]: v for k, v in tensors.items() if k.startswith("buffer/obs/")}
    if "buffer/labels" not in tensors or not obs:
        raise TensorFileError(f"{path}: holds no labelled samples")
    return obs, tensors["buffer/labels"]


def imitation_config(data: dict) -> ImitationConfig:
    """A stage's ``imitation`` keys, validated; ``rounds`` is the stage's budget, not a key here."""
    if "rounds" in data:
        raise ConfigError("imitation.rounds: set by the stage's steps (rounds = ceil(steps / (steps_per_round x "
                          "num_envs x N))); give steps instead")
    icfg = from_dict(ImitationConfig, data)
    if icfg.shield_labels and not icfg.shield:
        raise ConfigError("imitation.shield_labels: needs imitation.shield true (the labels are projected onto the "
                          "shield's admissible classes)")
    if icfg.carry_from and not icfg.carry:
        raise ConfigError("imitation.carry_from: needs imitation.carry true (it names the samples to carry)")
    return icfg


def dagger_rounds(cfg: TrainConfig, icfg: ImitationConfig) -> int:
    """Rounds that collect at least ``run.total_steps`` robot-steps."""
    scen, envs = cfg.groups()[0]
    return max(1, math.ceil(cfg.run.total_steps / (icfg.steps_per_round * envs * scen.n_robots)))


def check_stage(cfg: TrainConfig) -> None:
    """What a DAgger stage cannot run, refused in one line."""
    if cfg.env.mix:
        raise ConfigError("env.mix: a dagger stage runs one environment group (its samples share one shape); "
                          "use one stage per team size")
    if cfg.method_object().continuous:
        raise ConfigError(f"method: {cfg.method!r} has continuous actions; the expert labels discrete classes")


class _Stage:
    """The student, its optimizer, the collector and what a round checkpoint holds."""

    def __init__(self, cfg: TrainConfig, icfg: ImitationConfig):
        check_stage(cfg)
        self.cfg, self.icfg = cfg, icfg
        self.trainer = Trainer(cfg)  # the student and its worlds, built as a PPO stage builds them
        self.student = self.trainer.policy
        self.optimizer = torch.optim.Adam(self.student.net.parameters(), lr=icfg.lr)
        self.fit_gen = torch.Generator().manual_seed(cfg.run.seed + 11)
        scen = cfg.groups()[0][0]
        prepare = getattr(self.student, "compact_obs", None)
        self.collector = Collector(self.trainer.env, Expert(scen), torch.Generator().manual_seed(cfg.run.seed + 13),
                                   prepare=prepare)
        self.buffer = LabelBuffer(icfg.buffer_size)
        # imitation.shield: the student drives behind the action shield (what is deployed with +shield)
        self.driver = ShieldedPolicy(self.student, scen, cfg=cfg.shield) if icfg.shield else self.student
        if icfg.shield_labels:
            driver = self.driver
            self.collector.relabel = lambda obs, labels: project_classes(
                labels.reshape(-1, 2), driver.allowed(obs), driver.K).view(labels.shape)
        self.records: list[dict] = []
        self.wall = 0.0

    def save(self, path: Path) -> None:
        model = {f"model/{k}": v for k, v in self.student.net.state_dict().items()}
        bad = [k for k, v in model.items() if v.is_floating_point() and not bool(torch.isfinite(v).all())]
        if bad:
            raise ValueError(f"DAgger diverged in round {len(self.records) - 1}: {bad[0]} holds NaN or infinite "
                             f"values, so no checkpoint was written (check imitation.lr)")
        optim, groups = optimizer_tensors(self.optimizer.state_dict())
        tensors = {**model, **optim, **{f"buffer/obs/{k}": v for k, v in self.buffer.obs.items()},
                   "buffer/labels": self.buffer.labels,
                   "rng/fit": self.fit_gen.get_state(), "rng/collect": self.collector.generator.get_state(),
                   "rng/policy": self.student.generator.get_state()}
        meta = {"records": json.dumps(self.records), "param_groups": groups, "added": str(self.buffer.added),
                "wall_time_s": repr(self.wall), "imitation": json.dumps(to_dict(self.icfg))}
        write_tensors(path, tensors, meta, DAGGER_FORMAT)

    def restore(self, path: Path) -> None:
        tensors, meta = read_tensors(path, DAGGER_FORMAT)
        try:
            if json.loads(meta["imitation"]) != to_dict(self.icfg):
                raise TensorFileError(f"{path}: --resume: the stage's imitation settings changed since this "
                                      "checkpoint; restore them or start a new run")
            self.student.net.load_state_dict({k[6:]: v for k, v in tensors.items() if k.startswith("model/")})
            load_optimizer(self.optimizer, {k[6:]: v for k, v in tensors.items() if k.startswith("optim/")},
                           meta["param_groups"], partial=True)  # the critic never gets a gradient here
            obs = {k[len("buffer/obs/"):]: v for k, v in tensors.items() if k.startswith("buffer/obs/")}
            self.buffer.obs, self.buffer.labels = obs, tensors["buffer/labels"]
            self.buffer.added = int(meta["added"])
            self.fit_gen.set_state(tensors["rng/fit"])
            self.collector.generator.set_state(tensors["rng/collect"])
            self.student.generator.set_state(tensors["rng/policy"])
            self.records, self.wall = json.loads(meta["records"]), float(meta["wall_time_s"])
        except (KeyError, RuntimeError, ValueError) as err:
            if isinstance(err, TensorFileError):
                raise
            raise TensorFileError(f"{path}: not a DAgger checkpoint of this stage ({err})") from None

    def carry(self) -> None:
        """``imitation.carry``: the buffer starts with the samples of the DAgger stage whose policy
        ``run.init_from`` names (the newest ``buffer_size`` of them), or of ``imitation.carry_from``."""
        if self.icfg.carry_from:
            path = Path(self.icfg.carry_from)
            if not path.is_file():
                raise ConfigError(f"imitation.carry_from: no such file {path} (a DAgger stage's {DAGGER_NAME})")
        else:
            if not self.cfg.run.init_from:
                raise ConfigError("imitation.carry: needs run.init_from (the previous DAgger stage's policy) or "
                                  "imitation.carry_from")
            path = Path(self.cfg.run.init_from).parent / DAGGER_NAME
            if not path.is_file():
                raise ConfigError(f"imitation.carry: no DAgger checkpoint next to run.init_from ({path}): carry "
                                  "needs the previous stage to be a DAgger stage")
        self.buffer.add(*labelled_samples(path))
        self.buffer.added = 0  # counts this stage's own samples (the carried ones are the previous stage's)
        print(f"imitation.carry: {len(self.buffer):,} samples from {path}", file=sys.stderr)

    def round(self, r: int, per_round: int) -> dict:
        """Round ``r``: fresh worlds (seeded by the round), collect, label, fit; its record."""
        t0 = time.perf_counter()
        col, icfg = self.collector, self.icfg
        col.obs, col.memory = self.trainer.env.reset(seed=self.cfg.run.seed + ROUND_SEED_STRIDE * (r + 1))[0], None
        beta = icfg.beta(r)
        obs, labels = col.collect(self.driver, icfg.steps_per_round, beta, icfg.student_greedy)
        with torch.no_grad():  # the student on the states it just visited, before it learns from them
            n = len(labels)
            before = float(imitation_loss(self.student, obs, labels)) if n else float("nan")
            agree = float((self.student.net.actor_logits(obs).argmax(-1) == labels).all(-1).float().mean()) \
                if n else float("nan")
        self.buffer.add(obs, labels)
        loss = fit(self.student, self.buffer, icfg, self.optimizer, self.fit_gen)
        self.wall += time.perf_counter() - t0
        return {"round": r, "beta": beta, "samples": n, "buffer": len(self.buffer), "loss_on_new_states": before,
                "agreement_on_new_states": agree, "train_loss": loss, "robot_steps": per_round * (r + 1),
                "wall_time_s": round(self.wall, 2)}


def train_dagger(cfg: TrainConfig, icfg: ImitationConfig, out: str | Path, resume: bool = False,
                 quiet: bool = False) -> dict:
    """Run (or, with ``resume``, continue) the DAgger stage into ``out`` (module doc); the last
    round's record. The caller holds the folder's lock (the recipe's)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    remove_leftover_temp_files(out)
    stage = _Stage(cfg, icfg)
    rounds = dagger_rounds(cfg, icfg)
    per_round = icfg.steps_per_round * stage.trainer.env.B * stage.trainer.env.N
    ckpt = out / DAGGER_NAME
    if resume and ckpt.is_file():
        stage.restore(ckpt)
    elif ckpt.is_file():
        raise ValueError(f"{out} already holds a DAgger stage ({ckpt}); pass --resume to continue it")
    elif icfg.carry:
        stage.carry()
    with interrupt_guard("mrtanav: writing the DAgger checkpoint; further interrupts are ignored until written") as g:
        for r in range(len(stage.records), rounds):
            rec = stage.round(r, per_round)
            with g.deferred():  # an interrupt during the writes takes effect after them
                stage.records.append(rec)
                stage.save(ckpt)
                write_csv(out / "progress.csv", COLUMNS, [[x[c] for c in COLUMNS] for x in stage.records])
            if not quiet:
                print(f"dagger round {r + 1}/{rounds}: beta {rec['beta']:.3f}, {rec['samples']:,} samples, agreement "
                      f"{rec['agreement_on_new_states']:.3f}, loss {rec['train_loss']:.3f}", file=sys.stderr)
        g.shield()
        t = stage.trainer
        t.counters = replace(t.counters, iteration=rounds, robot_steps=per_round * rounds,
                             samples=stage.buffer.added, wall_time_s=stage.wall)
        t.save(t.checkpoint_path(out))  # a finished stage's record, as a PPO stage leaves one
        t.save_policy(out / "policy.safetensors")
    return stage.records[-1] if stage.records else {}
