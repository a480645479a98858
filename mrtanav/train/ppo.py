"""PPO with a multi-robot system: the paper's Algorithm 1 (Sec. 4.2) on batched rollouts.

Every robot in every environment contributes its own transitions to one shared set of weights
(centralized learning); each robot acted on its own observation only (decentralized execution).
Read top to bottom: advantages (GAE, line 9-10), the loss (lines 20-27), the update (lines 17-29).

Deviations from Algorithm 1, each also in ``docs/fidelity.md``:

* data are collected for a fixed ``rollout_steps`` per environment rather than episode by
  episode; a trajectory cut by the end of the rollout is bootstrapped with V(next observation);
* time-outs (t >= T_max) are bootstrapped with V(final observation) when
  ``bootstrap_truncated`` is on; the authors' code (and lambda-return of Alg. 1 read literally)
  treat them as terminal;
* advantages are normalised per minibatch, as in the authors' code;
* with ``value_norm`` (off in every config of the paper's network) the value loss is computed on
  returns and values standardised by running return statistics held in the network
  (``value_mean`` / ``value_var``, updated once per iteration before the epochs), MAPPO's value
  normalisation (Yu et al., "The Surprising Effectiveness of PPO in Cooperative Multi-Agent Games").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import torch

from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.train.config import PPOConfig
from mrtanav.train.rollout import RolloutBuffer


def compute_gae(reward: torch.Tensor, value: torch.Tensor, active: torch.Tensor, done: torch.Tensor,
                boot_value: torch.Tensor, last_value: torch.Tensor, gamma: float, lam: float
                ) -> tuple[torch.Tensor, torch.Tensor]:
    """GAE advantages A_t and returns R_t = A_t + V(O_t) (Alg. 1 lines 9-10), shapes (T, ...).

    delta_t = r_t + gamma * V_next - V(O_t), with V_next = V(O_{t+1}) while the stream goes on,
    ``boot_value[t]`` where it ended at t (V(final obs) for a time-out, 0 for a terminal state),
    and ``last_value`` after the last step. A_t = delta_t + gamma * lam * A_{t+1} within a stream.
    Inactive entries (a parked robot waiting) get A = 0 and break nothing: a stream always ends
    (``done``) before its robot becomes inactive.
    """
    T = reward.shape[0]
    adv = torch.zeros_like(reward)
    zero = torch.zeros_like(last_value)
    next_adv, next_value = zero, last_value
    for t in range(T - 1, -1, -1):  # selections, not products: inactive entries may hold anything
        ended = done[t]
        v_next = torch.where(ended, boot_value[t], next_value)
        delta = reward[t] + gamma * v_next - value[t]
        a = torch.where(active[t], delta + gamma * lam * torch.where(ended, zero, next_adv), zero)
        adv[t] = a
        next_adv, next_value = a, value[t]
    return adv, torch.where(active, adv + value, torch.zeros_like(adv))


@dataclass
class LossParts:
    loss: torch.Tensor
    policy_loss: torch.Tensor
    value_loss: torch.Tensor
    entropy: torch.Tensor
    approx_kl: torch.Tensor
    clip_fraction: torch.Tensor


def ppo_loss(log_prob: torch.Tensor, old_log_prob: torch.Tensor, advantage: torch.Tensor,
             value: torch.Tensor, returns: torch.Tensor, entropy: torch.Tensor,
             clip_eps: float, c1: float, c2: float) -> LossParts:
    """L = -(L^clip - c1 L^v + c2 L^e) (Alg. 1 lines 20-27), means over the samples given.

    ratio = pi_theta(a|O) / pi_theta_old(a|O) of the joint action; L^clip = mean(min(ratio A,
    clip(ratio, 1 - eps, 1 + eps) A)); L^v = mean((R - V)^2); L^e = mean entropy.
    """
    log_ratio = log_prob - old_log_prob
    ratio = log_ratio.exp()
    surrogate = torch.min(ratio * advantage, ratio.clamp(1 - clip_eps, 1 + clip_eps) * advantage)
    l_clip = surrogate.mean()
    l_v = (returns - value).pow(2).mean()
    l_e = entropy.mean()
    loss = -(l_clip - c1 * l_v + c2 * l_e)
    with torch.no_grad():
        approx_kl = ((ratio - 1) - log_ratio).mean()  # unbiased KL(old || new) estimator
        clip_fraction = ((ratio - 1).abs() > clip_eps).float().mean()
    return LossParts(loss, -l_clip, l_v, l_e, approx_kl, clip_fraction)


def explained_variance(pred: torch.Tensor, target: torch.Tensor) -> float:
    var = target.var()
    return float("nan") if var.item() == 0 else float(1 - (target - pred).var() / var)


def update_value_norm(net: torch.nn.Module, returns: torch.Tensor, decay: float) -> None:
    """Move ``net.value_mean`` / ``net.value_var`` toward the mean and variance of ``returns``
    (exponential average of the first two moments, weight ``decay`` on the old ones)."""
    if not hasattr(net, "value_mean"):
        raise ValueError("ppo.value_norm: this network has no value statistics (value_mean / value_var); "
                         "use a network that de-normalises its values (fast-any-n)")
    if returns.numel() == 0:
        return
    with torch.no_grad():
        mean = net.value_mean * decay + returns.mean() * (1 - decay)
        square = (net.value_var + net.value_mean ** 2) * decay + returns.pow(2).mean() * (1 - decay)
        net.value_mean.copy_(mean)
        net.value_var.copy_((square - mean ** 2).clamp_min(1e-4))


def reference_kl(log_prob: torch.Tensor, ref_log_prob: torch.Tensor) -> torch.Tensor:
    """KL(pi || pi_ref) estimated on the stored actions, mean of (r - 1) - log r with r = pi_ref(a) /
    pi(a) (Schulman's k3: non-negative, unbiased for a ~ pi; its gradient pulls log pi toward log pi_ref)."""
    log_r = ref_log_prob - log_prob
    return (log_r.exp() - 1 - log_r).mean()


def reference_log_probs(reference: ActorCriticPolicy, buf: RolloutBuffer, valid: torch.Tensor, actions: torch.Tensor,
                        chunk: int) -> torch.Tensor:
    """log pi_ref(a|O) of every stored sample (zeros where inactive), in ``chunk``-sized pieces."""
    out = torch.zeros(actions.shape[0], device=actions.device)
    with torch.no_grad():
        for lo in range(0, valid.numel(), chunk):
            idx = valid[lo:lo + chunk]
            out[idx] = reference.evaluate(buf.flat_obs(idx), actions[idx])[0]
    return out


def ppo_update(policy: ActorCriticPolicy, optimizer: torch.optim.Optimizer,
               buffers: RolloutBuffer | Sequence[RolloutBuffer], advantage: torch.Tensor | Sequence[torch.Tensor],
               returns: torch.Tensor | Sequence[torch.Tensor], cfg: PPOConfig,
               generator: torch.Generator, reference: ActorCriticPolicy | None = None,
               ref_coef: float = 0.0) -> dict[str, float]:
    """E epochs over shuffled minibatches of the active samples (Alg. 1 lines 17-29).

    theta_old is the acting policy: its log-probabilities were stored during collection. Each
    minibatch is split into ``microbatch_size`` chunks whose gradients are accumulated (the same
    gradient as one pass; smaller chunks stay in cache and run faster on CPU).

    Several buffers (groups of environments with different team sizes, ``env.mix``) are updated
    together: every epoch shuffles each group's samples into minibatches of its own (one team
    size per minibatch, so no padding), and the minibatches of all groups in a random order.

    With a ``reference`` and ``ref_coef`` > 0 the loss gains ref_coef x KL(pi || pi_ref)
    (:func:`reference_kl`; pi_ref's log-probabilities of the stored actions are computed once per
    update), which keeps a fine-tuned policy near the one it started from (e.g. a distilled one).
    """
    if isinstance(buffers, RolloutBuffer):
        buffers, advantage, returns = [buffers], [advantage], [returns]
    groups = []
    for buf, adv_g, ret_g in zip(buffers, advantage, returns):
        valid = buf.active.flatten().nonzero().squeeze(-1)
        flat = {k: v.flatten() for k, v in (("adv", adv_g), ("ret", ret_g), ("logp", buf.log_prob))}
        if reference is not None and ref_coef > 0:
            flat["ref_logp"] = reference_log_probs(reference, buf, valid, buf.actions.view(-1, 2),
                                                   cfg.microbatch_size)
        groups.append((buf, valid, flat, buf.actions.view(-1, 2)))
    stats = _zero_stats(cfg, reference is not None and ref_coef > 0)
    if sum(v.numel() for _, v, _, _ in groups) == 0:
        return {**stats, "explained_variance": float("nan"), "minibatches": 0}
    mbs = 0
    params = [p for group in optimizer.param_groups for p in group["params"]]
    if cfg.value_norm:
        update_value_norm(policy.net, torch.cat([flat["ret"][valid] for _, valid, flat, _ in groups]),
                          cfg.value_norm_decay)
    for _ in range(cfg.epochs):
        batches = []
        for g, (_, valid, _, _) in enumerate(groups):
            n = valid.numel()
            if n == 0:
                continue
            perm = valid[torch.randperm(n, generator=generator, device=generator.device).to(valid.device)]
            batches += [(g, perm[start:start + cfg.minibatch_size]) for start in range(0, n, cfg.minibatch_size)]
        if len(groups) > 1:
            order = torch.randperm(len(batches), generator=generator, device=generator.device).tolist()
            batches = [batches[i] for i in order]
        for g, mb in batches:
            _minibatch_step(policy, optimizer, params, groups[g], mb, cfg, stats, ref_coef)
            mbs += 1
    out: dict[str, float] = {k: float(v) / mbs for k, v in stats.items()}
    v_all = torch.cat([buf.value.flatten()[valid] for buf, valid, _, _ in groups])
    r_all = torch.cat([flat["ret"][valid] for _, valid, flat, _ in groups])
    out["explained_variance"] = explained_variance(v_all, r_all)
    out["minibatches"] = mbs
    return out


def _zero_stats(cfg: PPOConfig, ref: bool) -> dict[str, float | torch.Tensor]:
    """The loss terms an update sums: PPO's, and those of the options that are on."""
    names = ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction")
    names += ("ref_kl",) * ref + ("shield_nll",) * (cfg.shield_imitation > 0)
    return dict.fromkeys(names, 0.0)


def _minibatch_step(policy: ActorCriticPolicy, optimizer: torch.optim.Optimizer, params: list[torch.Tensor],
                    group: tuple, mb: torch.Tensor, cfg: PPOConfig, stats: dict, ref_coef: float = 0.0) -> None:
    """One optimizer step on minibatch ``mb`` of ``group`` (buffer, valid, flat tensors, actions),
    in ``microbatch_size`` chunks; the loss terms are added to ``stats`` (weighted by chunk size)."""
    buf, _, flat, actions = group
    adv = flat["adv"][mb]
    adv = (adv - adv.mean()) / (adv.std() + 1e-8) if mb.numel() > 1 else adv * 0.0
    optimizer.zero_grad(set_to_none=True)
    for lo in range(0, mb.numel(), cfg.microbatch_size):
        idx = mb[lo:lo + cfg.microbatch_size]
        if cfg.shield_imitation > 0:  # the unmasked policy's mass on the admissible classes (docs/shield.md)
            log_prob, entropy, value, log_mass = policy.evaluate_admissible(buf.flat_obs(idx), actions[idx])
        else:
            log_prob, entropy, value = policy.evaluate(buf.flat_obs(idx), actions[idx])
        ret = flat["ret"][idx]
        if cfg.value_norm:  # the loss on standardised values (the network de-normalises its output)
            std = policy.net.value_var.sqrt()
            value, ret = (value - policy.net.value_mean) / std, (ret - policy.net.value_mean) / std
        parts = ppo_loss(log_prob, flat["logp"][idx], adv[lo:lo + cfg.microbatch_size], value,
                         ret, entropy, cfg.clip_eps, cfg.c1, cfg.c2)
        weight = idx.numel() / mb.numel()
        loss = parts.loss
        if "ref_logp" in flat:
            kl = reference_kl(log_prob, flat["ref_logp"][idx])
            loss = loss + ref_coef * kl
            stats["ref_kl"] = stats["ref_kl"] + kl.detach() * weight
        if cfg.shield_imitation > 0:
            veto = -log_mass.mean()
            loss = loss + cfg.shield_imitation * veto
            stats["shield_nll"] = stats["shield_nll"] + veto.detach() * weight
        (loss * weight).backward()
        for k in stats:
            if k not in ("ref_kl", "shield_nll"):
                stats[k] = stats[k] + getattr(parts, k).detach() * weight  # no device sync
    if cfg.max_grad_norm is not None:
        torch.nn.utils.clip_grad_norm_(params, cfg.max_grad_norm)
    optimizer.step()


def learning_rate(cfg: PPOConfig, iteration: int, n_iterations: int) -> float:
    """l_r for ``iteration`` (0-based): constant (paper) or linear from lr to lr_final."""
    if cfg.lr_schedule == "constant" or n_iterations <= 1:
        return cfg.lr
    frac = min(1.0, iteration / max(1, n_iterations - 1))
    return cfg.lr + (cfg.lr_final - cfg.lr) * frac


def iterations_for(total_steps: int, robot_steps_per_iteration: int) -> int:
    return max(1, math.ceil(total_steps / robot_steps_per_iteration))
