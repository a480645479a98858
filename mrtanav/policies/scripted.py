"""Scripted controllers that use only a robot's own observation (decentralized)."""

from __future__ import annotations

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims


def value_to_index(c: torch.Tensor, K: int) -> torch.Tensor:
    """Inverse of Eq. (3)-(4): value in [-1, 1] -> nearest class index in [0, K)."""
    return ((c.clamp(-1, 1) + 1) * K / 2 - 0.5).round().long().clamp(0, K - 1)


class RandomPolicy:
    """Uniformly random class indices for both heads (seeded; ignores ``deterministic``)."""

    name = "random"
    n_goals_input = 1  # it sees no goal, so it allocates nothing: TAI = 0 (Eq. 14)
    task = TaskSpec("mrta")

    def __init__(self, K: int = 17, seed: int | None = None, device: str | torch.device = "cpu"):
        self.K = K
        self.generator = torch.Generator(device=device)
        if seed is not None:
            self.generator.manual_seed(seed)

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        b, n = batch_dims(obs)
        dev = obs["o_aux"].device
        actions = torch.randint(0, self.K, (b, n, 2), generator=self.generator, device=self.generator.device)
        return PolicyOutput(actions=actions.to(dev))


class NearestGoalPolicy:
    """Turn toward the nearest goal in the newest o_e frame and drive when roughly facing it.

    A baseline for demos and tests, not the paper's method: it allocates nothing (two robots may
    pick the same goal) and avoids nothing.
    """

    name = "nearest-goal"
    n_goals_input: int | None = None
    task = TaskSpec("mrta")

    def __init__(self, K: int = 17, heading_norm: float = torch.pi, gain: float = 2.0):
        self.K, self.heading_norm, self.gain = K, heading_norm, gain

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        frame = obs["o_e"][:, :, -1]  # (B, N, 2, G): newest distances and headings
        k = frame[:, :, 0].argmin(-1, keepdim=True)
        heading = torch.gather(frame[:, :, 1], -1, k).squeeze(-1) * self.heading_norm  # radians
        w = (self.gain * heading / torch.pi).clamp(-1, 1)
        v = torch.cos(heading).clamp_min(0.0) ** 4
        actions = torch.stack((value_to_index(v, self.K), value_to_index(w, self.K)), -1)
        return PolicyOutput(actions=actions)
