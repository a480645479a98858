"""The interfaces every controller implements, learned or scripted.

A policy maps the observation dict of the task it runs in (tensors with leading dims (B, N))
to that task's actions: class indices (B, N, 2) for the paper's ``mrta`` task (Eq. 3-4), or
normalised (v, w) in [-1, 1] for the ``navigation`` task of the baselines. ``task`` names that
task (a :class:`~mrtanav.env.task.TaskSpec`, e.g. with the goal pre-assignment mode), so that
evaluation builds the right environment from what the policy declares, never from a hidden
attribute. Each robot acts on its own observation only (decentralized execution). Learned
policies also return the log-probability of the chosen actions, the policy entropy and the value
estimate; scripted ones leave those ``None``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import torch

from mrtanav.env.task import TaskSpec

Observation = dict[str, torch.Tensor]


@dataclass
class PolicyOutput:
    """What :meth:`Policy.act` returns; all tensors share the leading dims (B, N)."""

    actions: torch.Tensor  # (B, N, 2) int64 class indices in [0, K), or float (v, w)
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
    """Everything the rest of the package reads from a controller.

    ``name`` labels results; ``task`` is the task it acts in; ``n_goals_input`` is N_i of Eq. 14
    (how many goals the controller chooses among: None = every goal of the scenario, 1 = it is
    given its goal, so TAI = 0); ``act(obs, deterministic)``: ``deterministic=True`` is
    evaluation (argmax or mean, Sec. 4.1.2), ``False`` samples (training).
    """

    name: str
    task: TaskSpec
    n_goals_input: int | None

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput: ...


@runtime_checkable
class LearnedPolicy(Policy, Protocol):
    """A policy PPO can train: its network, sampling generator, values and differentiable scores."""

    net: torch.nn.Module
    generator: torch.Generator | None

    @property
    def device(self) -> torch.device: ...

    def value(self, obs: Observation) -> torch.Tensor: ...

    def evaluate(self, flat_obs: Observation, actions: torch.Tensor
                 ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]: ...


def batch_dims(obs: Observation) -> tuple[int, int]:
    """(B, N) of an observation dict."""
    b, n = next(iter(obs.values())).shape[:2]
    return int(b), int(n)


def flatten_obs(obs: Observation) -> Observation:
    """Merge the (B, N) leading dims into one batch dim of B*N robot observations."""
    return {k: v.flatten(0, 1) for k, v in obs.items()}  # (a view where it can be; cheaper than a reshape)
