"""The any-N learned controller: :class:`~mrtanav.policies.set_network.SetActorCritic` behind the
same interface as the paper's policy (two K-way heads, argmax in evaluation, sampling in training).

One set of weights acts for every number of robots N and goals G >= N; each robot acts on its
own observation only.
"""

from __future__ import annotations

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims, flatten_obs
from mrtanav.policies.set_network import SetActorCritic, SetNetworkConfig


class SetPolicy(ActorCriticPolicy):
    """pi_theta / V_phi of the any-N network (decentralized execution, shared weights)."""

    name = "any-n"

    def __init__(self, net: SetActorCritic, generator: torch.Generator | None = None,
                 task: TaskSpec | None = None, name: str | None = None):
        self.name = name or type(self).name
        self.net, self.K = net, net.K
        self.generator = generator
        self.task = task or TaskSpec("mrta")

    @classmethod
    def build_set(cls, q: int, beams: int, K: int, cfg: SetNetworkConfig | None = None, seed: int = 0,
                  device: str | torch.device = "cpu", task: TaskSpec | None = None) -> SetPolicy:
        net = SetActorCritic(q, beams, K, cfg, seed=seed).to(device)
        gen = torch.Generator(device=device)
        gen.manual_seed(seed)
        return cls(net, gen, task)

    @torch.inference_mode()
    def _act_greedy(self, obs: Observation) -> PolicyOutput:
        """Argmax actions from pi_theta alone (evaluation); ``log_prob``, ``entropy`` and ``value``
        are None."""
        b, n = batch_dims(obs)
        return PolicyOutput(actions=self.net.actor_logits(flatten_obs(obs)).argmax(-1).view(b, n, 2))
