"""Scripted controllers that use only a robot's own observation (decentralized)."""

from __future__ import annotations

import torch


class RandomPolicy:
    """Uniformly random class indices for both heads."""

    def __init__(self, K: int = 17, seed: int | None = None, device: str | torch.device = "cpu"):
        self.K = K
        self.generator = torch.Generator(device=device)
        if seed is not None:
            self.generator.manual_seed(seed)

    def act(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        b, n = obs["o_aux"].shape[:2]
        return torch.randint(0, self.K, (b, n, 2), generator=self.generator, device=obs["o_aux"].device)


class NearestGoalPolicy:
    """Turn toward the nearest goal in the newest o_e frame and drive when roughly facing it.

    A baseline for demos and tests, not the paper's method: it allocates nothing (two robots may
    pick the same goal) and avoids nothing.
    """

    def __init__(self, K: int = 17, heading_norm: float = torch.pi, gain: float = 2.0):
        self.K, self.heading_norm, self.gain = K, heading_norm, gain

    def _index(self, c: torch.Tensor) -> torch.Tensor:
        """Inverse of Eq. (3)-(4): value in [-1, 1] -> nearest class index."""
        return ((c.clamp(-1, 1) + 1) * self.K / 2 - 0.5).round().long().clamp(0, self.K - 1)

    def act(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        frame = obs["o_e"][:, :, -1]  # (B, N, 2, G): newest distances and headings
        k = frame[:, :, 0].argmin(-1, keepdim=True)
        heading = torch.gather(frame[:, :, 1], -1, k).squeeze(-1) * self.heading_norm  # radians
        w = (self.gain * heading / torch.pi).clamp(-1, 1)
        v = torch.cos(heading).clamp_min(0.0) ** 4
        return torch.stack((self._index(v), self._index(w)), -1)
