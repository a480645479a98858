"""Training the fast any-N network (issue 35): mixed team sizes, prepared observations in the
rollout buffer, value normalisation, bit-exact resume; the paper network's configs are untouched."""

import tempfile

import pytest
import torch

from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.train.checkpoint import read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import update_value_norm
from mrtanav.train.trainer import Trainer

FAST = {"method": "fast-any-n",
        "env": {"scenario": "paper-train", "num_envs": 3, "mix": [{"scenario": "dense-4", "num_envs": 1}]},
        "ppo": {"rollout_steps": 6, "epochs": 2, "minibatch_size": 16, "microbatch_size": 16, "lr": 1e-3,
                "value_norm": True, "value_norm_decay": 0.5},
        "fast_network": {"width": 8, "hidden": 16, "laser_width": 16, "k_goals": 3, "k_robots": 2},
        "run": {"total_steps": 10_000, "seed": 5}}


def _state(trainer):
    return {k: v.clone() for k, v in trainer.policy.net.state_dict().items()}


def test_trains_on_prepared_observations_with_value_norm():
    t = Trainer(load_train_config(FAST))
    assert isinstance(t.policy, FastPolicy)
    assert set(t.buffer.obs) == {"o_s", "o_e", "o_o", "o_aux"} and t.buffer.obs["o_s"].shape[-2:] == (2, 36)
    assert t.buffers[1].obs["o_e"].shape[-1] == 3 and t.buffers[1].obs["o_o"].shape[3] == 2  # local view
    before = _state(t)
    row = t.train_iteration()
    assert row["robot_steps"] == 6 * (3 * 2 + 1 * 4)
    net = t.policy.net
    assert float(net.value_var) != 1.0 and float(net.value_mean) != 0.0  # the statistics moved
    assert any(not torch.equal(before[k], v) for k, v in net.state_dict().items() if k.endswith("weight"))
    assert all(torch.isfinite(torch.tensor(float(row[k]))) for k in ("policy_loss", "value_loss"))


def test_resume_is_bit_identical():
    a = Trainer(load_train_config(FAST))
    a.train_iteration()
    with tempfile.TemporaryDirectory() as d:
        a.save(f"{d}/c.safetensors")
        b = Trainer(load_train_config(FAST))
        b.restore(read_checkpoint(f"{d}/c.safetensors"))
    a.train_iteration()
    b.train_iteration()
    sa, sb = _state(a), _state(b)
    assert all(torch.equal(sa[k], sb[k]) for k in sa)


def test_value_norm_statistics_and_refusal():
    class Net(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.register_buffer("value_mean", torch.zeros(()))
            self.register_buffer("value_var", torch.ones(()))

    net, ret = Net(), torch.tensor([1.0, 3.0, 5.0, 7.0])
    update_value_norm(net, ret, 0.0)  # no memory: exactly the batch's mean and variance
    assert float(net.value_mean) == 4.0 and abs(float(net.value_var) - 5.0) < 1e-6
    update_value_norm(net, ret * 0 + 4.0, 0.5)
    assert float(net.value_mean) == 4.0 and abs(float(net.value_var) - 2.5) < 1e-6
    with pytest.raises(ValueError, match="value_norm"):
        update_value_norm(torch.nn.Linear(1, 1), ret, 0.9)
    assert not load_train_config("fast").ppo.value_norm and not load_train_config("paper").ppo.value_norm
