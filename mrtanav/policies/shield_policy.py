"""``<policy>+shield``: any policy behind the action shield of :mod:`mrtanav.policies.shield`.

* Learned MRTA policies (the paper's network, any-N): the two K-way heads are combined into their
  joint distribution over the K x K classes, log p(a_v, a_w) = log p_v(a_v) + log p_w(a_w); the
  inadmissible classes are masked and the rest renormalised. Evaluation takes the most probable
  admissible class, training samples the masked joint, and :meth:`ShieldedPolicy.evaluate`
  gives PPO the masked joint's log-probability and entropy (invalid-action masking, Huang &
  Ontanon 2020: the policy that acted is the masked one, so the ratio stays on-policy). The
  joint is used instead of masking w given the sampled v, because the mask is over pairs.
* Every other policy (scripted, classical, Long / Fan, ``sb3:``, ONNX): its command is kept if it
  is admissible, else replaced by the admissible class nearest to it (Euclidean in normalised
  (v, w)); continuous policies get that class's (v, w) value (Eq. 3-4), discrete ones its index.
"""

from __future__ import annotations

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.base import Observation, Policy, PolicyOutput, batch_dims, flatten_obs
from mrtanav.policies.shield import ShieldCore
from mrtanav.policies.shield_tables import ShieldConfig
from mrtanav.policies.spec import SHIELD_SUFFIX as SUFFIX

MASKED = -1e9  # logit of a masked class: probability exactly 0 in float32, gradients stay finite


def joint_logits(logits: torch.Tensor) -> torch.Tensor:
    """(M, 2, K) head logits -> (M, K K) joint log-probabilities, k = a_v K + a_w."""
    log_p = torch.log_softmax(logits, -1)
    return (log_p[:, 0].unsqueeze(-1) + log_p[:, 1].unsqueeze(-2)).flatten(1)


def masked_log_probs(logits: torch.Tensor, allowed: torch.Tensor) -> torch.Tensor:
    """log pi(k) (M, K K) of the joint renormalised over ``allowed`` (M, K K); masked classes get
    ~-1e9 (probability 0)."""
    return torch.log_softmax(joint_logits(logits).masked_fill(~allowed, MASKED), -1)


def admissible_log_mass(logits: torch.Tensor, allowed: torch.Tensor) -> torch.Tensor:
    """log sum_{k allowed} pi(k) (M,) of the unmasked joint (M, 2, K) heads: <= 0, and 0 when the
    policy puts no probability on a masked class (``ppo.shield_imitation`` minimises its negative)."""
    joint = torch.log_softmax(joint_logits(logits), -1)
    return torch.logsumexp(joint.masked_fill(~allowed, MASKED), -1)


def masked_entropy(log_p: torch.Tensor) -> torch.Tensor:
    """Entropy (M,) of a masked joint from :func:`masked_log_probs` (masked terms are exactly 0)."""
    return -(log_p.exp() * log_p).sum(-1)


def nearest_allowed(values: torch.Tensor, allowed: torch.Tensor, K: int, tie: torch.Tensor | None = None
                    ) -> torch.Tensor:
    """The admissible joint class (M,) nearest to normalised commands ``values`` (M, 2); ``tie``
    (M, K K), if given, a small cost (below half a class step squared) that breaks distance ties."""
    grid = (2.0 * torch.arange(K, device=values.device, dtype=values.dtype) + 1.0) / K - 1.0
    dv = (values[:, :1] - grid).square()  # (M, K)
    dw = (values[:, 1:] - grid).square()
    cost = (dv.unsqueeze(-1) + dw.unsqueeze(-2)).flatten(1)
    if tie is not None:
        cost = cost + tie
    return cost.masked_fill(~allowed, float("inf")).argmin(-1)


def project_classes(classes: torch.Tensor, allowed: torch.Tensor, K: int) -> torch.Tensor:
    """Discrete commands ``classes`` (M, 2) onto the admissible joint classes ``allowed`` (M, K K):
    each kept where admissible, else the admissible class nearest to it (normalised (v, w))."""
    values = (2.0 * classes.float() + 1.0) / K - 1.0
    k = nearest_allowed(values, allowed, K)
    own = classes[:, 0] * K + classes[:, 1]
    k = torch.where(allowed.gather(-1, own.unsqueeze(-1)).squeeze(-1), own, k)
    return torch.stack((k // K, k % K), -1).to(classes.dtype)


def nearest_moving(first: torch.Tensor, log_p: torch.Tensor, allowed: torch.Tensor, K: int) -> torch.Tensor:
    """Deterministic choice (M,): the policy's first choice ``first`` (M,) where admissible, else the
    admissible class nearest to it in normalised (v, w), ties to the more probable, stop only where
    nothing else is admissible (stop kept is how a policy behind the shield freezes)."""
    stop = (K // 2) * K + K // 2
    moving = allowed.clone()
    moving[:, stop] = False
    pool = torch.where(moving.any(-1, keepdim=True), moving, allowed)
    values = (2.0 * torch.stack((first // K, first % K), -1).to(log_p.dtype) + 1.0) / K - 1.0
    tie = 1e-5 * (-log_p).clamp(max=100.0)  # < (1/K)^2: never outweighs a class step
    k = nearest_allowed(values, pool, K, tie)
    return torch.where(allowed.gather(-1, first.unsqueeze(-1)).squeeze(-1), first, k)


def most_probable_moving(log_p: torch.Tensor, allowed: torch.Tensor, K: int) -> torch.Tensor:
    """Deterministic choice (M,): the most probable admissible class with v != 0 where there is one,
    else the most probable turn in place (v = 0), else stop."""
    v0 = torch.zeros(K, K, dtype=torch.bool, device=log_p.device)
    v0[K // 2] = True
    v0 = v0.flatten()
    stop = (K // 2) * K + K // 2
    score = log_p + torch.where(v0, -1e3, 0.0).to(log_p.dtype)  # masked classes stay at ~-1e9
    score[:, stop] -= 1e3
    return score.masked_fill(~allowed, float("-inf")).argmax(-1)


def sample_when_vetoed(first: torch.Tensor, log_p: torch.Tensor, allowed: torch.Tensor,
                       generator: torch.Generator | None = None) -> torch.Tensor:
    """Choice (M,): the policy's first choice ``first`` where admissible, else a class sampled from
    the masked joint ``exp(log_p)`` (the distribution PPO behind the shield was trained with). A
    deterministic policy at a mask it keeps pushing against (a parked robot between it and its goal)
    otherwise repeats the same fallback every step; the draw lets it wander out of that state."""
    drawn = torch.multinomial(log_p.exp(), 1, generator=generator).squeeze(-1)
    return torch.where(allowed.gather(-1, first.unsqueeze(-1)).squeeze(-1), first, drawn)


def choose(first: torch.Tensor, log_p: torch.Tensor, allowed: torch.Tensor, K: int, mode: str,
           generator: torch.Generator | None = None) -> torch.Tensor:
    """The evaluation-time class (M,) of a learned policy behind the shield (``ShieldConfig.select``);
    deterministic except ``sample``, which draws from ``generator``."""
    if mode == "sample":
        return sample_when_vetoed(first, log_p, allowed, generator)
    if mode == "nearest":
        return nearest_moving(first, log_p, allowed, K)
    if mode == "moving":
        return most_probable_moving(log_p, allowed, K)
    return log_p.argmax(-1)


class ShieldedPolicy:
    """``inner`` with its actions restricted to the shield's admissible classes (module doc).

    ``last_vetoed`` (B, N) after each :meth:`act`: where the inner policy's own first choice was
    masked (for a training penalty and for reports)."""

    def __init__(self, inner: Policy, scenario: ScenarioConfig, cfg: ShieldConfig | None = None,
                 device: torch.device | str | None = None):
        self.inner = inner
        dev = device if device is not None else getattr(inner, "device", "cpu")
        self.core = ShieldCore(scenario, cfg, dev)
        self.K = self.core.K
        self.name = f"{inner.name}{SUFFIX}"
        self.task = inner.task
        self.n_goals_input = inner.n_goals_input
        self.learned = isinstance(inner, ActorCriticPolicy)
        self.last_vetoed: torch.Tensor | None = None

    # LearnedPolicy attributes, delegated (the trainer and checkpoints use the inner network)
    @property
    def net(self) -> torch.nn.Module:
        return self.inner.net

    @property
    def generator(self) -> torch.Generator | None:
        return self.inner.generator

    @property
    def device(self) -> torch.device:
        return self.inner.device

    def value(self, obs: Observation) -> torch.Tensor:
        return self.inner.value(obs)

    def allowed(self, obs: Observation) -> torch.Tensor:
        """(B N, K K) admissible classes of every robot."""
        return self.core.allowed(obs)

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        with torch.no_grad():
            allowed = self.core.allowed(obs)
            if self.learned:
                return self._act_learned(obs, allowed, deterministic)
            return self._act_projected(obs, allowed, deterministic)

    def _actor_logits(self, flat: Observation) -> torch.Tensor:
        net = self.inner.net
        if hasattr(net, "actor_logits"):
            return net.actor_logits(flat)
        return self.inner.actor(flat)

    def _act_learned(self, obs: Observation, allowed: torch.Tensor, deterministic: bool) -> PolicyOutput:
        b, n = batch_dims(obs)
        flat = flatten_obs(obs)
        if deterministic:
            logits, value = self._actor_logits(flat), None
        else:
            logits, value = self.inner.net(flat)
        first = joint_logits(logits).argmax(-1)
        log_p = masked_log_probs(logits, allowed)
        if deterministic:
            k = choose(first, log_p, allowed, self.K, self.core.cfg.select, self.inner.generator)
        else:
            k = torch.multinomial(log_p.exp(), 1, generator=self.inner.generator).squeeze(-1)
        self.last_vetoed = (~allowed.gather(-1, first.unsqueeze(-1))).view(b, n)
        actions = torch.stack((k // self.K, k % self.K), -1).view(b, n, 2)
        if deterministic:
            return PolicyOutput(actions=actions)
        return PolicyOutput(actions=actions, log_prob=log_p.gather(-1, k.unsqueeze(-1)).view(b, n),
                            entropy=masked_entropy(log_p).view(b, n), value=value.view(b, n))

    def _act_projected(self, obs: Observation, allowed: torch.Tensor, deterministic: bool) -> PolicyOutput:
        b, n = batch_dims(obs)
        out = self.inner.act(obs, deterministic)
        cmd = out.to_env()
        continuous = cmd.dtype.is_floating_point
        flat = cmd.reshape(-1, 2)
        values = flat.float() if continuous else (2.0 * flat.float() + 1.0) / self.K - 1.0
        self.last_vetoed = (~allowed.gather(-1, self._nearest_any(values).unsqueeze(-1))).view(b, n)
        if not continuous:  # the policy's own class where it is admissible, else the nearest admissible
            return PolicyOutput(actions=project_classes(flat, allowed, self.K).view(b, n, 2))
        k = nearest_allowed(values, allowed, self.K)
        idx = torch.stack((k // self.K, k % self.K), -1)
        vals = (2.0 * idx.to(cmd.dtype) + 1.0) / self.K - 1.0
        return PolicyOutput(actions=vals.view(b, n, 2))

    def _nearest_any(self, values: torch.Tensor) -> torch.Tensor:
        every = torch.ones(values.shape[0], self.K * self.K, dtype=torch.bool, device=values.device)
        return nearest_allowed(values, every, self.K)

    def evaluate(self, flat_obs: Observation, actions: torch.Tensor
                 ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """With gradients: the masked joint's log pi(a|O) (M,), entropy (M,) and V(O) (M,)."""
        return self.evaluate_admissible(flat_obs, actions)[:3]

    def evaluate_admissible(self, flat_obs: Observation, actions: torch.Tensor
                            ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """:meth:`evaluate` and, also with gradients, log of the *unmasked* joint's probability of
        the admissible classes (M,) (:func:`admissible_log_mass`; 0 where the policy needs no veto)."""
        if not self.learned:
            raise TypeError(f"{self.name}: only the discrete learned policies can be trained with the shield")
        with torch.no_grad():
            allowed = self.core.allowed(flat_obs)
        logits, value = self.inner.net(flat_obs)
        log_p = masked_log_probs(logits, allowed)
        k = actions[:, 0] * self.K + actions[:, 1]
        return (log_p.gather(-1, k.unsqueeze(-1)).squeeze(-1), masked_entropy(log_p), value,
                admissible_log_mass(logits, allowed))


def shielded(inner: Policy, scenario: ScenarioConfig, cfg: ShieldConfig | None = None) -> ShieldedPolicy:
    """``inner`` behind the shield for ``scenario``."""
    return ShieldedPolicy(inner, scenario, cfg)
