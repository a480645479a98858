"""Rollout bookkeeping and the update: parked robots are masked out of the loss."""

import torch

from mrtanav.env import MRTAVecEnv
from mrtanav.train.config import load_train_config
from mrtanav.train.ppo import compute_gae, ppo_update
from mrtanav.train.rollout import RolloutBuffer, collect
from mrtanav.train.trainer import Trainer
from tests.conftest import fixed_scenario

SMALL = {"env": {"scenario": "paper", "num_envs": 3},
         "ppo": {"rollout_steps": 12, "epochs": 2, "minibatch_size": 16, "microbatch_size": 8},
         "run": {"total_steps": 3 * 12 * 3 * 2}}


def test_parked_robot_is_inactive_and_its_stream_is_terminal():
    # robot 0 starts 5 cm from goal 0 and parks on the first step; robot 1 is far from goal 1
    scen = fixed_scenario([(0.0, 0.0, 0.0), (-1.2, -1.2, 0.0)], [(0.05, 0.0), (1.2, 1.2)])
    env = MRTAVecEnv(scen, num_envs=2, seed=0)
    obs, _ = env.reset()
    cfg = load_train_config({**SMALL, "run": {"total_steps": 100}})
    trainer = Trainer(cfg)
    buf = RolloutBuffer(6, 2, 2, obs, torch.device("cpu"))
    collect(env, trainer.policy, buf, obs)
    assert buf.active[0].all()
    assert buf.terminal[0, :, 0].all() and buf.done[0, :, 0].all()
    assert not buf.active[1:, :, 0].any()  # parked: no actions, no loss
    assert buf.active[:, :, 1].all() and not buf.done[:, :, 1].any()
    assert (buf.reward[1:, :, 0] == 0).all()


def _update_after_poisoning(poison: float):
    trainer = Trainer(load_train_config(SMALL))
    buf = trainer.buffer
    collect(trainer.env, trainer.policy, buf, trainer.obs)
    buf.active[::2, 0, 1] = False  # pretend robot 1 of env 0 was parked on every other step
    for v in buf.obs.values():
        v[::2, 0, 1] = poison
    buf.actions[::2, 0, 1] = 0
    buf.reward[::2, 0, 1] = poison
    buf.value[::2, 0, 1] = poison
    buf.log_prob[::2, 0, 1] = poison
    buf.done[::2, 0, 1] = False
    buf.done[1::2, 0, 1] = True  # streams end before each inactive step
    adv, ret = compute_gae(buf.reward, buf.value, buf.active, buf.done, buf.boot_value, buf.last_value, 0.98, 0.92)
    stats = ppo_update(trainer.policy, trainer.optimizer, buf, adv, ret, trainer.cfg.ppo, trainer.shuffle)
    return trainer.policy.net.state_dict(), stats


def test_inactive_entries_never_reach_the_loss():
    w_nan, stats = _update_after_poisoning(float("nan"))
    w_big, _ = _update_after_poisoning(1e6)
    assert all(torch.isfinite(v).all() for v in w_nan.values())
    assert all(torch.equal(w_nan[k], w_big[k]) for k in w_nan)
    assert stats["minibatches"] == 2 * -(-(12 * 3 * 2 - 6) // 16)  # E x ceil(active / minibatch)


def test_iteration_changes_weights_and_reports_every_column():
    trainer = Trainer(load_train_config(SMALL))
    before = {k: v.clone() for k, v in trainer.policy.net.state_dict().items()}
    row = trainer.train_iteration()
    after = trainer.policy.net.state_dict()
    assert any(not torch.equal(before[k], after[k]) for k in before)
    assert row["iteration"] == 1 and row["robot_steps"] == 12 * 3 * 2
    for key in ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "explained_variance",
                "learning_rate", "samples_per_s"):
        assert key in row
    assert 0 < row["entropy"] <= 2 * torch.log(torch.tensor(17.0)).item() + 1e-4
