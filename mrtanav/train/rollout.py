"""Batched rollout collection: T steps of B environments x N robots into preallocated tensors.

Every robot is its own trajectory stream (centralized learning, decentralized execution). A
robot's stream ends when it parks on a goal or its episode ends; steps where a parked robot waits
are inactive and carry no loss (``active`` False). For each step we also record

* ``terminal``: the stream ended in a true terminal state (goal reached, a collision ended the
  episode, or every robot parked): the next state's value is 0;
* ``boot_value``: for streams cut by the T_max time limit, V(final observation), used in GAE
  when ``bootstrap_truncated`` is on (else 0, as in the authors' code).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable
from typing import Any

import torch

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.env.rules import CAT_A, CAT_B, CAT_C
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.base import LearnedPolicy, Observation


class RolloutBuffer:
    """Tensors (T, B, N, ...) on one device, allocated once and reused every iteration."""

    def __init__(self, T: int, B: int, N: int, obs: Observation, device: torch.device,
                 action_dtype: torch.dtype = torch.long):
        self.T, self.B, self.N = T, B, N
        self.obs = {k: torch.zeros((T,) + tuple(v.shape), dtype=v.dtype, device=device) for k, v in obs.items()}
        f = dict(device=device)
        self.actions = torch.zeros(T, B, N, 2, dtype=action_dtype, **f)
        self.log_prob = torch.zeros(T, B, N, **f)
        self.value = torch.zeros(T, B, N, **f)
        self.reward = torch.zeros(T, B, N, **f)
        self.boot_value = torch.zeros(T, B, N, **f)
        self.active = torch.zeros(T, B, N, dtype=torch.bool, **f)
        self.done = torch.zeros(T, B, N, dtype=torch.bool, **f)
        self.terminal = torch.zeros(T, B, N, dtype=torch.bool, **f)
        self.last_value = torch.zeros(B, N, **f)

    def flat_obs(self, idx: torch.Tensor) -> Observation:
        """Observations of flat sample indices ``idx`` into T*B*N."""
        m = self.T * self.B * self.N
        return {k: v.view((m,) + tuple(v.shape[3:]))[idx] for k, v in self.obs.items()}


class EpisodeStats:
    """Summaries of the episodes that finished during an iteration."""

    def __init__(self) -> None:
        self.parts: dict[str, list[torch.Tensor]] = defaultdict(list)

    def add(self, ep: dict[str, torch.Tensor]) -> None:
        self.parts["return"].append(ep["return"].mean(-1))  # mean over robots
        for k in ep:  # the task's reward terms (return_<term>)
            if k.startswith("return_"):
                self.parts[k].append(ep[k].mean(-1))
        self.parts["length"].append(ep["length"].float())
        self.parts["outcome"].append(ep["outcome"])
        self.parts["category"].append(ep["category"])

    def summary(self) -> dict[str, float]:
        """Means over episodes (NaN when none finished); rates in [0, 1]."""
        if not self.parts:
            return {"episodes": 0.0}
        cat = {k: torch.cat(v) for k, v in self.parts.items()}
        out = {"episodes": float(cat["outcome"].numel())}
        out["episode_reward"] = cat["return"].mean().item()
        for k in cat:
            if k.startswith("return_"):
                out[f"episode_{k[len('return_'):]}"] = cat[k].mean().item()
        out["episode_length"] = cat["length"].mean().item()
        for name, code in (("success_rate", SUCCESS), ("collision_rate", COLLISION), ("timeout_rate", TIMEOUT)):
            out[name] = (cat["outcome"] == code).float().mean().item()
        for name, code in (("category_a_rate", CAT_A), ("category_b_rate", CAT_B), ("category_c_rate", CAT_C)):
            out[name] = (cat["category"] == code).float().mean().item()
        return out


@torch.no_grad()
def collect(env: BatchedEnv, policy: LearnedPolicy, buf: RolloutBuffer,
            obs: Observation, reward_scale: float = 1.0, bootstrap_truncated: bool = True,
            stats: tuple[EpisodeStats, ...] | None = None,
            on_step: Callable[[int], None] | None = None, veto_penalty: float = 0.0
            ) -> tuple[Observation, EpisodeStats]:
    """Run ``policy`` (sampling) for ``buf.T`` steps from ``obs``; returns the next obs and the
    finished episodes' stats (added to every collector in ``stats`` when given, else a new one).
    ``on_step(B * N)`` runs after every step (a progress bar). ``veto_penalty`` is subtracted
    from the reward of acting robots whose first choice a shielded policy vetoed (``last_vetoed``).
    A policy with ``compact_obs`` acts on, and the buffer stores, that view of each observation."""
    sinks = stats or (EpisodeStats(),)
    compact = getattr(policy, "compact_obs", None)  # what the network reads (fast-any-n), else the whole obs
    for t in range(buf.T):
        seen = obs if compact is None else compact(obs)
        for k, v in seen.items():
            buf.obs[k][t].copy_(v)
        out = policy.act(seen, deterministic=False)
        buf.actions[t], buf.log_prob[t], buf.value[t] = out.actions, out.log_prob, out.value
        obs, reward, terminated, _, info = env.step(out.to_env())
        active = info["active"]
        terminal = active & (info["reached"] | (info["collision"] > 0) | terminated.unsqueeze(-1))
        buf.reward[t] = reward * reward_scale
        vetoed = getattr(policy, "last_vetoed", None) if veto_penalty else None
        if vetoed is not None:
            buf.reward[t] -= veto_penalty * reward_scale * (vetoed & active)
        buf.active[t], buf.done[t], buf.terminal[t] = active, info["robot_done"], terminal
        buf.boot_value[t].zero_()
        if "done_envs" in info:
            for sink in sinks:
                sink.add(info["episode"])
            idx = info["done_envs"]
            cut = info["robot_done"][idx] & ~terminal[idx]  # streams cut by the time limit
            if bootstrap_truncated and bool(cut.any()):
                buf.boot_value[t, idx] = policy.value(info["final_obs"]) * cut
        if on_step is not None:
            on_step(buf.B * buf.N)
    buf.last_value = policy.value(obs)
    return obs, sinks[0]


def rollout_info(buf: RolloutBuffer) -> dict[str, Any]:
    return {"samples": int(buf.active.sum()), "robot_steps": buf.T * buf.B * buf.N}
