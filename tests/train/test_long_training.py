"""Training Long et al.'s policy with the same PPO machinery: runs, resumes exactly, ships."""

import math

import pytest
import torch

from mrtanav.policies.io import load_policy
from mrtanav.policies.long import LongPolicy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.run import train
from mrtanav.train.trainer import Trainer

PER_IT = 8 * 2 * 2
SMALL = {"method": "long", "env": {"scenario": "paper-train", "num_envs": 2, "assignment": "hungarian"},
         "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3},
         "run": {"total_steps": 4 * PER_IT, "checkpoint_every": 2, "seed": 1}}


def test_bundled_long_config_builds_the_navigation_task():
    """The bundled config really trains Long's network in the navigation task with Long's reward
    (the constants recalled in docs/baselines-reference.md), not just a YAML that parses."""
    t = Trainer(load_train_config("long"))
    task = t.env.task
    assert task.name == "navigation" and task.assignment == "index" and t.method.continuous
    r = task.reward_cfg
    assert (r.r_arrival, r.w_g, r.r_collision, r.w_w, r.w_threshold) == (15.0, 2.5, -15.0, -0.1, 0.7)
    assert isinstance(t.policy, LongPolicy) and t.policy.task.name == "navigation"
    assert set(t.obs) >= {"o_z", "o_g", "o_v"} and t.obs["o_z"].shape[2] == 3


def test_iteration_updates_the_gaussian_policy():
    t = Trainer(load_train_config(SMALL))
    assert isinstance(t.policy, LongPolicy) and t.buffer.actions.dtype == torch.float32
    before = {k: v.clone() for k, v in t.policy.net.state_dict().items()}
    row = t.train_iteration()
    assert all(math.isfinite(float(row[k])) for k in ("policy_loss", "value_loss", "entropy", "approx_kl"))
    assert not torch.equal(before["log_std"], t.policy.net.log_std.detach())


@pytest.mark.slow
def test_resume_is_bit_identical_and_policy_loads(tmp_path):
    train(SMALL, tmp_path / "full", quiet=True, tensorboard=False)
    train(SMALL, tmp_path / "split", steps=2 * PER_IT, quiet=True, tensorboard=False)
    train(SMALL, tmp_path / "split", resume=True, quiet=True, tensorboard=False)
    assert read_checkpoint(tmp_path / "split" / CHECKPOINT_NAME).counters.iteration == 4
    a = load_policy(tmp_path / "full" / "policy.safetensors")
    b = load_policy(tmp_path / "split" / "policy.safetensors")
    assert isinstance(a, LongPolicy)
    for k, v in a.net.state_dict().items():
        assert torch.equal(v, b.net.state_dict()[k]), k


def test_init_from_with_excluded_heads(tmp_path):
    first = Trainer(load_train_config(SMALL))
    first.save_policy(tmp_path / "p.safetensors")
    cfg = {**SMALL, "run": {**SMALL["run"], "seed": 9, "init_from": str(tmp_path / "p.safetensors"),
                            "init_exclude": ["mean."]}}
    second = Trainer(load_train_config(cfg))
    fresh = Trainer(load_train_config({**SMALL, "run": {**SMALL["run"], "seed": 9}}))
    a, b, c = first.policy.net.state_dict(), second.policy.net.state_dict(), fresh.policy.net.state_dict()
    assert torch.equal(b["actor.fc1.weight"], a["actor.fc1.weight"])  # carried over
    assert torch.equal(b["mean.weight"], c["mean.weight"])  # left at the fresh initialisation
    assert not torch.equal(b["mean.weight"], a["mean.weight"])
    bad = {**cfg, "run": {**cfg["run"], "init_exclude": ["nosuch."]}}
    with pytest.raises(ValueError, match="match no parameter"):
        Trainer(load_train_config(bad))
