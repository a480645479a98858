"""PPO behind the action shield: masked joint logits (invalid-action masking)."""

from __future__ import annotations

import math

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.shield_policy import ShieldedPolicy, joint_logits, masked_entropy, masked_log_probs
from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import ppo_loss
from mrtanav.train.trainer import Trainer
from tests.tolerance import assert_paths_close

K = 17


def test_masked_classes_get_zero_probability() -> None:
    g = torch.Generator().manual_seed(0)
    logits = torch.randn(64, 2, K, generator=g) * 3
    allowed = torch.rand(64, K * K, generator=g) < 0.3
    allowed[:, 0] = True
    log_p = masked_log_probs(logits, allowed)
    p = log_p.exp()
    assert torch.all(p[~allowed] == 0)
    assert torch.allclose(p.sum(-1), torch.ones(64), atol=1e-5)
    # on the admissible classes it is the factored joint renormalised: p(k) = p_v p_w / sum
    joint = joint_logits(logits).exp()
    want = torch.where(allowed, joint, 0.0)
    assert torch.allclose(p, want / want.sum(-1, keepdim=True), atol=1e-6)
    # unmasked, the joint's entropy is the sum of the heads' (the unshielded policy's)
    every = torch.ones_like(allowed)
    heads = -(torch.log_softmax(logits, -1).exp() * torch.log_softmax(logits, -1)).sum(-1).sum(-1)
    assert torch.allclose(masked_entropy(masked_log_probs(logits, every)), heads, atol=1e-4)


def _policy() -> tuple[ShieldedPolicy, dict]:
    scen = load_scenario("paper-test")
    inner = ActorCriticPolicy.build(2, 5, 360, K, seed=0)
    env = BatchedEnv(scen, num_envs=3, seed=0)
    obs, _ = env.reset(seed=0)
    return ShieldedPolicy(inner, scen), obs


def test_one_allowed_class_gives_a_finite_loss_and_gradient() -> None:
    policy, obs = _policy()
    flat = flatten_obs(obs)
    m = flat["o_l"].shape[0]
    only = torch.zeros(m, K * K, dtype=torch.bool)
    only[:, 5 * K + 11] = True
    policy.core.allowed = lambda o: only  # the shield leaves exactly one class
    out = policy.act(obs, deterministic=False)
    assert torch.all(out.actions.view(-1, 2) == torch.tensor([5, 11]))
    assert torch.allclose(out.log_prob, torch.zeros_like(out.log_prob), atol=1e-6)
    log_prob, entropy, value = policy.evaluate(flat, out.actions.view(-1, 2))
    assert torch.allclose(log_prob, torch.zeros(m), atol=1e-6) and torch.allclose(entropy, torch.zeros(m), atol=1e-6)
    parts = ppo_loss(log_prob, out.log_prob.view(-1), torch.randn(m), value, torch.randn(m), entropy, 0.2, 0.5, 0.01)
    parts.loss.backward()
    assert math.isfinite(float(parts.loss.detach()))
    grads = [p.grad for p in policy.net.parameters() if p.grad is not None]
    assert grads and all(torch.isfinite(gr).all() for gr in grads)


def test_sampling_and_evaluate_agree_with_the_shield() -> None:
    """Sampled actions are admissible, and evaluate() reproduces the stored log-probabilities."""
    policy, obs = _policy()
    allowed = policy.allowed(obs)
    out = policy.act(obs, deterministic=False)
    k = out.actions.view(-1, 2)
    assert torch.all(allowed.gather(-1, (k[:, 0] * K + k[:, 1]).unsqueeze(-1)))
    log_prob, _, _ = policy.evaluate(flatten_obs(obs), k)
    assert torch.allclose(log_prob, out.log_prob.view(-1), atol=1e-5)


def test_trainer_with_shield_key(tmp_path) -> None:
    cfg = load_train_config({"method": "mrta", "env": {"scenario": "paper", "num_envs": 2},
                             "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "shield": True,
                                     "shield_penalty": 1.0},
                             "run": {"total_steps": 32, "seed": 0}})
    trainer = Trainer(cfg)
    assert isinstance(trainer.policy, ShieldedPolicy)
    row = trainer.train_iteration()
    assert math.isfinite(float(row["policy_loss"]))
    buf = trainer.buffer
    acts = buf.actions.view(-1, 2)
    obs = {k: v.view((-1,) + tuple(v.shape[3:])) for k, v in buf.obs.items()}
    allowed = trainer.policy.allowed(obs)
    assert torch.all(allowed.gather(-1, (acts[:, 0] * K + acts[:, 1]).unsqueeze(-1)))


def test_admissible_log_mass_by_hand_and_its_gradient() -> None:
    from mrtanav.policies.shield_policy import admissible_log_mass

    g = torch.Generator().manual_seed(3)
    logits = torch.randn(5, 2, K, generator=g) * 2
    allowed = torch.rand(5, K * K, generator=g) < 0.4
    allowed[:, 0] = True
    p_v, p_w = torch.softmax(logits[:, 0], -1).double(), torch.softmax(logits[:, 1], -1).double()
    mass = torch.stack([sum(p_v[m, k // K] * p_w[m, k % K] for k in range(K * K) if allowed[m, k])
                        for m in range(5)])  # the factored joint summed over the admissible pairs, by loop
    got = admissible_log_mass(logits, allowed)
    assert_paths_close(got.exp(), mass, what="admissible mass")  # probabilities: magnitude <= 1
    assert (mass < 0.9).all()  # the mask removes real probability (not a vacuous check)
    assert_paths_close(admissible_log_mass(logits, torch.ones_like(allowed)).exp(), torch.ones(5),
                       what="every class admissible: mass 1")
    # a gradient step on -log mass moves probability onto the admissible classes
    x = logits.clone().requires_grad_(True)
    (-admissible_log_mass(x, allowed).sum()).backward()
    with torch.no_grad():
        after = admissible_log_mass(x - 0.5 * x.grad, allowed)
    assert torch.all(after > got)


def test_shield_imitation_needs_the_shield_and_trains(tmp_path) -> None:
    import pytest

    from mrtanav.utils.config import ConfigError

    base = {"method": "mrta", "env": {"scenario": "paper", "num_envs": 2},
            "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "shield_imitation": 1.0},
            "run": {"total_steps": 32, "seed": 0}}
    with pytest.raises(ConfigError, match="ppo.shield_imitation: 1.0 needs ppo.shield: true"):
        load_train_config(base)
    cfg = load_train_config({**base, "ppo": {**base["ppo"], "shield": True}})
    row = Trainer(cfg).train_iteration()
    assert math.isfinite(float(row["shield_nll"])) and float(row["shield_nll"]) >= 0.0


def test_the_optional_loss_terms_reach_tensorboard_not_the_csv(tmp_path) -> None:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from mrtanav.train.logger import COLUMNS, TrainLogger

    log = TrainLogger(tmp_path, 100, 0, 0, quiet=True)
    for it, nll in ((1, 0.7), (2, 0.4)):
        log.log({"iteration": it, "robot_steps": 50 * it, "shield_nll": nll, "ref_kl": 0.01, "success_rate": 0.5})
    log.close()
    acc = EventAccumulator(str(tmp_path / "tb"))
    acc.Reload()
    assert [round(e.value, 6) for e in acc.Scalars("train/shield_nll")] == [0.7, 0.4]
    assert len(acc.Scalars("train/ref_kl")) == 2
    header = (tmp_path / "progress.csv").read_text().splitlines()[0].split(",")
    assert tuple(header) == COLUMNS  # one header for every run, so a resumed run appends to it
