"""ppo.ref_kl: KL(pi || pi_ref) to the frozen init_from policy keeps a fine-tuned policy near it."""

import math

import pytest
import torch

from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import reference_kl
from mrtanav.train.trainer import Trainer

SMALL = {"method": "fast-any-n", "env": {"scenario": "paper", "num_envs": 4},
         "ppo": {"rollout_steps": 16, "epochs": 2, "minibatch_size": 64, "microbatch_size": 32, "lr": 3e-3},
         "run": {"total_steps": 10**6, "seed": 4}}


def test_the_estimator_by_hand():
    logp = torch.tensor([math.log(0.5), math.log(0.2)], requires_grad=True)
    ref = torch.tensor([math.log(0.25), math.log(0.2)])
    kl = reference_kl(logp, ref)
    want = ((0.5 - 1 - math.log(0.5)) + 0.0) / 2  # r = 0.25 / 0.5, and r = 1 (no divergence)
    assert abs(float(kl.detach()) - want) < 8 * torch.finfo(torch.float32).eps
    kl.backward()
    assert logp.grad[0] > 0 and logp.grad[1] == 0  # descending it lowers log pi(a) toward log pi_ref(a)
    assert float(reference_kl(ref, ref)) == 0.0


def test_it_needs_a_reference():
    with pytest.raises(ValueError, match="ppo.ref_kl: the KL term needs a reference policy"):
        Trainer(load_train_config({**SMALL, "ppo": {**SMALL["ppo"], "ref_kl": 1.0}}))


def _distance_after_training(tmp_path, ref_kl: float) -> tuple[float, dict]:
    init = tmp_path / "init.safetensors"
    if not init.exists():
        Trainer(load_train_config(SMALL)).save_policy(init)
    cfg = load_train_config({**SMALL, "ppo": {**SMALL["ppo"], "ref_kl": ref_kl, "ref_kl_final": ref_kl},
                             "run": {**SMALL["run"], "init_from": str(init)}})
    t = Trainer(cfg)
    start = {k: v.clone() for k, v in t.policy.net.state_dict().items()}
    row = {}
    for _ in range(3):
        row = t.train_iteration()
    now = t.policy.net.state_dict()
    return sum(float((now[k] - v).pow(2).sum()) for k, v in start.items() if "policy_head" in k), row


def test_a_strong_term_keeps_the_policy_near_its_reference(tmp_path):
    free, row_free = _distance_after_training(tmp_path, 0.0)
    held, row_held = _distance_after_training(tmp_path, 50.0)
    assert "ref_kl" not in row_free and row_held["ref_kl"] >= 0
    assert held < 0.5 * free  # the actor's heads moved less than half as far
