"""The learned controller: the paper's networks behind the :class:`~mrtanav.policies.base.Policy`
interface, plus the distribution maths PPO needs.

The two heads are independent K-way categoricals (Sec. 4.1.2), so the joint action
a = (a_v, a_w) has log pi(a|O) = log p_v(a_v) + log p_w(a_w) and entropy H = H_v + H_w.
Training samples both heads; evaluation takes each head's argmax, through the actor-only
forward of :mod:`mrtanav.policies.inference` (no value network, no log-probabilities: only the
actions are returned).
"""

from __future__ import annotations

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims, flatten_obs
from mrtanav.policies.inference import PaperActor, fast_inference_enabled
from mrtanav.policies.networks import NetworkConfig, PaperActorCritic


def joint_log_prob(log_p: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
    """log pi(a|O) (M,) from head log-probabilities (M, 2, K) and actions (M, 2)."""
    return log_p.gather(-1, actions.unsqueeze(-1)).squeeze(-1).sum(-1)


def joint_entropy(log_p: torch.Tensor) -> torch.Tensor:
    """Entropy (M,) of the joint action distribution: sum of the two heads' entropies."""
    return -(log_p.exp() * log_p).sum(-1).sum(-1)


class ActorCriticPolicy:
    """pi_theta / V_phi acting for every robot on its own observation (decentralized execution).

    ``generator`` seeds the categorical sampling (``deterministic=False``); the network is shared
    by all robots (one set of weights, centralized learning).
    """

    name = "mrta-ppo"
    n_goals_input: int | None = None  # it sees every goal (N_i = G)

    def __init__(self, net: PaperActorCritic, generator: torch.Generator | None = None,
                 task: TaskSpec | None = None, name: str | None = None):
        self.name = name or type(self).name
        self.net, self.K = net, net.K
        self.generator = generator
        self.task = task or TaskSpec("mrta")
        self.actor = PaperActor(net)

    @classmethod
    def build(cls, n_robots: int, q: int, beams: int, K: int, cfg: NetworkConfig | None = None,
              seed: int = 0, device: str | torch.device = "cpu", n_goals: int | None = None,
              task: TaskSpec | None = None) -> ActorCriticPolicy:
        net = PaperActorCritic(n_robots, q, beams, K, cfg, seed=seed, n_goals=n_goals).to(device)
        gen = torch.Generator(device=device)
        gen.manual_seed(seed)
        return cls(net, gen, task)

    @property
    def device(self) -> torch.device:
        return self.net.policy_head_bias.device

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        if deterministic and fast_inference_enabled():
            return self._act_greedy(obs)
        return self._act_full(obs, deterministic)

    @torch.inference_mode()
    def _act_greedy(self, obs: Observation) -> PolicyOutput:
        """Argmax actions from pi_theta alone (evaluation). The argmax of the logits is that of the
        softmax, so nothing else is computed: ``log_prob``, ``entropy`` and ``value`` are None."""
        b, n = batch_dims(obs)
        return PolicyOutput(actions=self.actor(flatten_obs(obs)).argmax(-1).view(b, n, 2))

    @torch.no_grad()
    def _act_full(self, obs: Observation, deterministic: bool) -> PolicyOutput:
        b, n = batch_dims(obs)
        logits, value = self.net(flatten_obs(obs))
        log_p = torch.log_softmax(logits, -1)  # (M, 2, K)
        if deterministic:
            actions = log_p.argmax(-1)
        else:
            probs = log_p.exp().reshape(-1, self.K)
            actions = torch.multinomial(probs, 1, generator=self.generator).view(-1, 2)
        return PolicyOutput(actions=actions.view(b, n, 2), log_prob=joint_log_prob(log_p, actions).view(b, n),
                            entropy=joint_entropy(log_p).view(b, n), value=value.view(b, n))

    @torch.no_grad()
    def value(self, obs: Observation) -> torch.Tensor:
        """V_phi(O) (B, N)."""
        b, n = batch_dims(obs)
        return self.net(flatten_obs(obs))[1].view(b, n)

    def evaluate(self, flat_obs: Observation, actions: torch.Tensor
                 ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """With gradients: log pi(a|O) (M,), entropy (M,) and V(O) (M,) of flat samples."""
        logits, value = self.net(flat_obs)
        log_p = torch.log_softmax(logits, -1)
        return joint_log_prob(log_p, actions), joint_entropy(log_p), value
