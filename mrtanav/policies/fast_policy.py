"""The fast any-N controller (issue 35): :class:`~mrtanav.policies.fast_network.FastActorCritic`
behind the paper policy's interface, with a rollout path that does not build autograd state.

* ``act(obs, deterministic=False)`` (PPO's rollouts) runs under ``torch.inference_mode``: both
  halves of the network in one batched pass (theta's logits to sample from, phi's value for GAE),
  then one categorical draw per head (``torch.multinomial`` on the softmax: the same distribution
  as the training forward's ``log_softmax``; tested with a seeded chi-square test);
* ``act(obs)`` (evaluation) computes theta's logits alone (:mod:`mrtanav.policies.fast_actor`:
  cached 2-D weights, fewer operations) and takes each head's argmax;
* ``compact_obs(obs)`` is what the trainer stores in the rollout buffer (the network's prepared
  observation: lidar sectors, the last frames, the local goals and robots).

One set of weights acts for every N and G; each robot acts on its own observation only.
"""

from __future__ import annotations

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.actor_critic import ActorCriticPolicy, joint_entropy, joint_log_prob
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims, flatten_obs
from mrtanav.policies.fast_actor import FastActor
from mrtanav.policies.fast_network import FastActorCritic, FastNetworkConfig


class FastPolicy(ActorCriticPolicy):
    """pi_theta / V_phi of the fast any-N network (decentralized execution, shared weights)."""

    name = "fast-any-n"

    def __init__(self, net: FastActorCritic, generator: torch.Generator | None = None,
                 task: TaskSpec | None = None, name: str | None = None):
        self.name = name or type(self).name
        self.net, self.K = net, net.K
        self.generator = generator
        self.task = task or TaskSpec("mrta")
        self.actor = FastActor(net)

    @classmethod
    def build_fast(cls, q: int, beams: int, K: int, cfg: FastNetworkConfig | None = None, seed: int = 0,
                   device: str | torch.device = "cpu", task: TaskSpec | None = None) -> FastPolicy:
        net = FastActorCritic(q, beams, K, cfg, seed=seed).to(device)
        gen = torch.Generator(device=device)
        gen.manual_seed(seed)
        return cls(net, gen, task)

    def compact_obs(self, obs: Observation) -> Observation:
        """The prepared observation (B, N, ...) the network reads (stored by rollouts)."""
        with torch.inference_mode():
            return self.net.prepare(obs)

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        if deterministic:
            return self._act_greedy(obs)
        return self._act_sample(obs)

    @torch.inference_mode()
    def _act_greedy(self, obs: Observation) -> PolicyOutput:
        """Argmax actions from pi_theta alone; ``log_prob``, ``entropy`` and ``value`` are None."""
        b, n = batch_dims(obs)
        return PolicyOutput(actions=self.actor.logits(flatten_obs(obs)).argmax(-1).view(b, n, 2))

    @torch.inference_mode()
    def _act_sample(self, obs: Observation) -> PolicyOutput:
        """A sample of both heads, its joint log-probability, the entropy and V_phi (rollouts)."""
        b, n = batch_dims(obs)
        logits, value = self.net(flatten_obs(obs))
        log_p = torch.log_softmax(logits, -1)  # (M, 2, K)
        actions = torch.multinomial(log_p.exp().view(-1, self.K), 1, generator=self.generator).view(-1, 2)
        return PolicyOutput(actions=actions.view(b, n, 2), log_prob=joint_log_prob(log_p, actions).view(b, n),
                            entropy=joint_entropy(log_p).view(b, n), value=value.view(b, n))

    @torch.inference_mode()
    def value(self, obs: Observation) -> torch.Tensor:
        """V_phi(O) (B, N), the critic half only."""
        b, n = batch_dims(obs)
        return self.net.critic_value(flatten_obs(obs)).view(b, n)
