"""Mixed team sizes in one run (env.mix): validation, robot-step counts, bit-exact resume."""

import tempfile

import pytest
import torch

from mrtanav.policies.any_n import SetPolicy
from mrtanav.train.checkpoint import read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer
from mrtanav.utils.config import ConfigError

MIX = {"method": "any-n",
       "env": {"scenario": "dense-3", "num_envs": 2, "mix": [{"scenario": "scale-2", "num_envs": 3},
                                                           {"scenario": "dense-4", "num_envs": 1,
                                                            "overrides": {"T_max": 30.0}}]},
       "ppo": {"rollout_steps": 6, "epochs": 2, "minibatch_size": 16, "microbatch_size": 8, "lr": 1e-3},
       "set_network": {"width": 16},
       "run": {"total_steps": 10_000, "seed": 5}}


def _state(trainer):
    return {k: v.clone() for k, v in trainer.policy.net.state_dict().items()}


def test_groups_and_robot_steps():
    t = Trainer(load_train_config(MIX))
    assert [(e.cfg.name, e.B, e.N) for e in t.envs] == [("dense-3", 2, 3), ("scale-2", 3, 2), ("dense-4", 1, 4)]
    assert t.envs[2].cfg.task.T_max == 30.0 and t.envs[0].cfg.task.T_max == 120.0
    assert isinstance(t.policy, SetPolicy)
    assert t.robot_steps_per_iteration == 6 * (2 * 3 + 3 * 2 + 1 * 4)
    before = _state(t)
    row = t.train_iteration()
    assert row["robot_steps"] == 96 and row["samples"] <= 96
    assert {"group0_dense-3_success_rate", "group1_scale-2_success_rate", "group2_dense-4_success_rate"} <= set(row)
    assert any(not torch.equal(before[k], v) for k, v in t.policy.net.state_dict().items())
    rec = t.cfg.resolved()
    assert [s["name"] for s in rec.resolved_mix] == ["scale-2", "dense-4"]
    assert rec.resolved_mix[1]["task"]["T_max"] == 30.0


@pytest.mark.slow
def test_resume_is_bit_identical():
    a = Trainer(load_train_config(MIX))
    a.train_iteration()
    snap = a.snapshot()
    with tempfile.TemporaryDirectory() as d:
        a.save(f"{d}/c.safetensors", snap)
        b = Trainer(load_train_config(MIX))
        b.restore(read_checkpoint(f"{d}/c.safetensors"))
    assert any(k.startswith("mix2.") for k in snap.env) and not any(k.startswith("mix3.") for k in snap.env)
    a.train_iteration()
    b.train_iteration()
    sa, sb = _state(a), _state(b)
    assert all(torch.equal(sa[k], sb[k]) for k in sa)


def test_mix_is_refused_for_a_fixed_n_network():
    with pytest.raises(ConfigError, match="env.mix: method 'mrta' has a network of fixed N"):
        load_train_config({**MIX, "method": "mrta"})


def test_mix_keys_are_validated():
    bad = {**MIX, "env": {**MIX["env"], "mix": [{"scenario": "scale-2", "num_env": 3}]}}
    with pytest.raises(ConfigError, match=r"unknown key 'env.mix\[0\].num_env'"):
        load_train_config(bad)
    bad = {**MIX, "env": {**MIX["env"], "mix": [{"scenario": "scale-2", "overrides": {"q": 3}}]}}
    with pytest.raises(ConfigError, match=r"env.mix\[0\].*\(q, beams, K\)"):
        load_train_config(bad)
