"""An example integration in one file: the batched env behind a NumPy step API (the shape some
frameworks without torch expect: ``reset() -> obs``, ``step(a) -> (obs, reward, done, info)``,
every value a NumPy array). It uses only the public env API; nothing else is edited for it."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from mrtanav.env import BatchedEnv, load_scenario


class NumpyMRTAEnv:
    """B worlds x N robots of a bundled scenario, NumPy in and out (auto-reset)."""

    def __init__(self, scenario: str = "paper-test", num_envs: int = 1, seed: int = 0):
        self.env = BatchedEnv(load_scenario(scenario), num_envs, seed=seed)

    def reset(self) -> dict[str, np.ndarray]:
        obs, _ = self.env.reset()
        return {k: v.numpy() for k, v in obs.items()}

    def step(self, actions: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(torch.as_tensor(actions))
        done = (terminated | truncated).numpy()
        return {k: v.numpy() for k, v in obs.items()}, reward.numpy(), done, {"active": info["active"].numpy()}
