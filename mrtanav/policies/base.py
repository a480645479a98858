"""The one interface every controller implements, learned or scripted.

A policy maps the environment's observation dict (tensors with leading dims (B, N), see
:func:`mrtanav.env.observation.build_observation`) to class indices (B, N, 2) for the linear and
angular heads (Eq. 3-4), or, for the navigation baselines (``continuous = True``, an
``assignment`` mode), to normalised (v, w) in [-1, 1] on
:class:`~mrtanav.env.navigation.NavigationVecEnv`'s observation. Each robot acts on its own
observation only (decentralized execution).
Learned policies also return the log-probability of the chosen actions under the policy, the
policy entropy and the value estimate; scripted ones leave those ``None``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import torch

Observation = dict[str, torch.Tensor]


@dataclass
class PolicyOutput:
    """What :meth:`Policy.act` returns; all tensors share the leading dims (B, N)."""

    actions: torch.Tensor  # (B, N, 2) int64 class indices in [0, K)
    log_prob: torch.Tensor | None = None  # (B, N) log pi(a | O) of the joint action (both heads)
    entropy: torch.Tensor | None = None  # (B, N) entropy of the joint action distribution
    value: torch.Tensor | None = None  # (B, N) V_phi(O)
    # what the environment receives when it differs from ``actions`` (continuous policies: the
    # sample clipped to the action box; ``actions`` keeps the unclipped sample for PPO)
    env_actions: torch.Tensor | None = None

    def to_env(self) -> torch.Tensor:
        """The actions to send to the environment."""
        return self.actions if self.env_actions is None else self.env_actions


@runtime_checkable
class Policy(Protocol):
    """``act(obs, deterministic)``: ``deterministic=True`` is evaluation (argmax, Sec. 4.1.2),
    ``False`` samples the categorical heads (training)."""

    K: int
    name: str

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput: ...


def batch_dims(obs: Observation) -> tuple[int, int]:
    """(B, N) of an observation dict."""
    b, n = next(iter(obs.values())).shape[:2]
    return int(b), int(n)


def flatten_obs(obs: Observation) -> Observation:
    """Merge the (B, N) leading dims into one batch dim of B*N robot observations."""
    b, n = batch_dims(obs)
    return {k: v.reshape((b * n,) + tuple(v.shape[2:])) for k, v in obs.items()}
