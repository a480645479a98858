"""Imitation of the privileged ``expert``: behaviour cloning, then DAgger rounds.

The student is any learned MRTA policy whose network returns the two heads' logits (M, 2, K) from
flat robot observations (``net.actor_logits``: the any-N set network, the fast network). Robot i
sees only its own observation; the teacher (:class:`~mrtanav.policies.expert.Expert`) reads the
privileged state of the whole world (:func:`~mrtanav.env.privileged.privileged_state`) and labels
every robot's discrete (v, w) class.

DAgger (Ross, Gordon & Bagnell, "A Reduction of Imitation Learning and Structured Prediction to
No-Regret Online Learning", AISTATS 2011): in round r each robot's executed action is the expert's
with probability beta_r = ``beta0`` x ``beta_decay``^r and the student's otherwise. The expert
labels every state visited, whoever drove into it. The labelled samples of all rounds are
aggregated (a ring buffer of ``buffer_size``), and the student is trained on them by cross-entropy
on both heads, for ``epochs`` passes per round. Round 0 with beta0 = 1 is plain behaviour cloning
on the expert's own rollouts. Only robots that still act (not parked, not stopped by a crash) are
labelled: a parked robot's action is ignored by the simulator.

The expert keeps its memory (targets, jam timers) along the trajectory it labels, as it does when
it drives. :meth:`Expert.label` renews the memory of every world that starts a new episode.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)

from mrtanav.env.privileged import PrivilegedState, privileged_state
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.base import LearnedPolicy, flatten_obs
from mrtanav.policies.expert import Expert, ExpertMemory
from mrtanav.utils.config import spec


@dataclass(frozen=True)
class ImitationConfig:
    """DAgger's schedule and the student's supervised updates."""

    rounds: int = spec(4, range=(1, 100_000), doc="DAgger rounds (round 0 with beta0 = 1: behaviour cloning)")
    steps_per_round: int = spec(128, range=(1, 1_000_000), doc="environment steps collected per round")
    beta0: float = spec(1.0, range=(0.0, 1.0), doc="probability that the expert's action executes in round 0")
    beta_decay: float = spec(0.5, range=(0.0, 1.0), doc="beta_r = beta0 x beta_decay^r")
    student_greedy: bool = spec(True, doc="the student drives with its argmax (as evaluated), else samples")
    epochs: int = spec(2, range=(1, 1000), doc="passes over the aggregated data per round")
    minibatch_size: int = spec(1024, range=(1, 1_000_000), doc="labelled robot observations per update")
    lr: float = spec(1e-3, range=(1e-7, 1.0), doc="Adam learning rate")
    buffer_size: int = spec(200_000, range=(1, 100_000_000), doc="aggregated samples kept (the oldest dropped)")
    shield: bool = spec(False, doc="the student drives behind the action shield while collecting, so the expert labels "
                        "the states the shielded student visits (where the shield stops it, too)")
    shield_labels: bool = spec(False, doc="with shield: the expert's label projected onto the shield's admissible "
                               "classes (kept where admissible, else the nearest admissible class)")
    carry: bool = spec(False, doc="start the buffer with the samples of the DAgger stage whose policy run.init_from "
                       "names (its dagger.safetensors; same N, G and view), so that a stage does not forget the last")
    carry_from: str = spec("", doc="with carry: the dagger.safetensors whose samples start the buffer instead of the "
                           "one next to run.init_from (a student of another size, which cannot start from those "
                           "weights, still starts from those samples)")

    def beta(self, round_: int) -> float:
        return self.beta0 * self.beta_decay ** round_


class LabelBuffer:
    """Aggregated (flat observation, expert label) pairs, a ring of at most ``capacity`` samples."""

    def __init__(self, capacity: int):
        self.capacity = int(capacity)
        self.obs: dict[str, torch.Tensor] = {}
        self.labels = torch.empty(0, 2, dtype=torch.long)
        self.added = 0

    def add(self, obs: dict[str, torch.Tensor], labels: torch.Tensor) -> None:
        m = int(labels.shape[0])
        if m == 0:
            return
        if not self.obs:
            self.obs = {k: v.new_empty((0,) + tuple(v.shape[1:])) for k, v in obs.items()}
            self.labels = labels.new_empty((0, 2))
        for k, v in self.obs.items():
            if k not in obs or tuple(obs[k].shape[1:]) != tuple(v.shape[1:]):
                got = "missing" if k not in obs else f"{tuple(obs[k].shape[1:])}"
                raise ValueError(f"the labelled samples' {k} per sample is {got}, the buffer's {tuple(v.shape[1:])}: "
                                 "one buffer holds one team size, goal count and view (imitation.carry needs the "
                                 "same N, G, k_goals and k_robots as the stage it carries from)")
        self.obs = {k: torch.cat((self.obs[k], obs[k]))[-self.capacity:] for k in self.obs}
        self.labels = torch.cat((self.labels, labels))[-self.capacity:]
        self.added += m

    def __len__(self) -> int:
        return int(self.labels.shape[0])


@dataclass
class Collector:
    """One batched environment driven by a beta-mixture of expert and student, labelled by the
    expert; its observation and the expert's memory carry over from one round to the next."""

    env: BatchedEnv
    expert: Expert
    generator: torch.Generator
    obs: dict[str, torch.Tensor] | None = None
    memory: ExpertMemory | None = None
    on_step: Callable[[PrivilegedState, torch.Tensor, torch.Tensor], None] | None = None  # tests, logging
    prepare: Callable[[dict[str, torch.Tensor]], dict[str, torch.Tensor]] | None = None  # what the buffer keeps
    relabel: Callable[[dict[str, torch.Tensor], torch.Tensor], torch.Tensor] | None = None  # e.g. onto the shield

    def collect(self, student: LearnedPolicy, steps: int, beta: float, greedy: bool = True
                ) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
        """``steps`` environment steps; returns the acting robots' flat observations and labels."""
        if self.obs is None:
            self.obs, _ = self.env.reset()
        parts: list[tuple[dict[str, torch.Tensor], torch.Tensor]] = []
        for _ in range(steps):
            state = privileged_state(self.env)
            labels, self.memory = self.expert.label(state, self.memory)
            if self.relabel is not None:
                labels = self.relabel(self.obs, labels)
            with torch.no_grad():
                mine = student.act(self.obs, deterministic=greedy).actions
            take = torch.rand(labels.shape[:2], generator=self.generator, device=labels.device) < beta
            executed = torch.where(take.unsqueeze(-1), labels, mine)
            acting = self.env.acting.reshape(-1)
            flat = flatten_obs(self.obs)
            if self.prepare is not None:  # e.g. the fast network's prepared observation: ~25x fewer numbers
                flat = self.prepare(flat)
            parts.append(({k: v[acting] for k, v in flat.items()}, labels.reshape(-1, 2)[acting]))
            if self.on_step is not None:
                self.on_step(state, labels, executed)
            self.obs, *_ = self.env.step(executed)
        return ({k: torch.cat([p[0][k] for p in parts]) for k in parts[0][0]}, torch.cat([p[1] for p in parts]))


def imitation_loss(student: LearnedPolicy, obs: dict[str, torch.Tensor], labels: torch.Tensor) -> torch.Tensor:
    """Mean cross-entropy of both heads' logits (M, 2, K) against the expert's classes (M, 2)."""
    logits = student.net.actor_logits(obs)
    return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), labels.reshape(-1))


def fit(student: LearnedPolicy, buffer: LabelBuffer, cfg: ImitationConfig, optimizer: torch.optim.Optimizer,
        generator: torch.Generator) -> float:
    """``cfg.epochs`` passes over the buffer in shuffled minibatches; the mean loss of the last pass."""
    n = len(buffer)
    last = float("nan")
    for _ in range(cfg.epochs):
        order = torch.randperm(n, generator=generator)
        total, count = 0.0, 0
        for start in range(0, n, cfg.minibatch_size):
            idx = order[start:start + cfg.minibatch_size].to(buffer.labels.device)
            loss = imitation_loss(student, {k: v[idx] for k, v in buffer.obs.items()}, buffer.labels[idx])
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            total, count = total + loss.item() * len(idx), count + len(idx)
        last = total / max(count, 1)
    return last


def dagger(student: LearnedPolicy, collector: Collector, cfg: ImitationConfig, seed: int = 0,
           on_round: Callable[[dict], None] | None = None) -> list[dict]:
    """Every round of DAgger (module doc) on ``collector``'s environment; one record per round."""
    generator = torch.Generator().manual_seed(seed)
    optimizer = torch.optim.Adam(student.net.parameters(), lr=cfg.lr)
    buffer = LabelBuffer(cfg.buffer_size)
    records = []
    for r in range(cfg.rounds):
        beta = cfg.beta(r)
        obs, labels = collector.collect(student, cfg.steps_per_round, beta, cfg.student_greedy)
        with torch.no_grad():  # the student's disagreement with the expert on the states it just visited
            before = float(imitation_loss(student, obs, labels)) if len(labels) else float("nan")
            agree = float((student.net.actor_logits(obs).argmax(-1) == labels).all(-1).float().mean()) \
                if len(labels) else float("nan")
        buffer.add(obs, labels)
        loss = fit(student, buffer, cfg, optimizer, generator)
        rec = {"round": r, "beta": beta, "samples": len(labels), "buffer": len(buffer),
               "loss_on_new_states": before, "agreement_on_new_states": agree, "train_loss": loss}
        records.append(rec)
        if on_round is not None:
            on_round(rec)
    return records
