"""PPO learns: one robot, one goal, empty arena; trained success rate >> random's (printed)."""

import time

import pytest
import torch

from mrtanav.env import MRTAVecEnv
from mrtanav.env.episode import SUCCESS
from mrtanav.policies import RandomPolicy
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer

# Random start and goal each episode in the empty paper arena. 40 lidar beams instead of 360 keep
# the test quick (the network adapts its convolution lengths); everything else is the paper's.
CONFIG = {
    "env": {"scenario": "random-1", "num_envs": 16, "overrides": {"lidar_beams": 40, "T_max": 30.0}},
    "ppo": {"rollout_steps": 64, "epochs": 4, "minibatch_size": 256, "microbatch_size": 256, "lr": 1e-3,
            "c1": 0.5, "max_grad_norm": 0.5, "reward_scale": 0.1, "lam": 0.95, "adam_eps": 1e-5},
    "run": {"total_steps": 80 * 1024, "seed": 0},
}


def _success_rate(policy, scenario, deterministic=True, envs=32, steps=300, seed=123) -> tuple[float, int]:
    env = MRTAVecEnv(scenario, num_envs=envs, seed=seed)
    obs, _ = env.reset()
    outcomes = []
    for _ in range(steps):
        obs, _, _, _, info = env.step(policy.act(obs, deterministic=deterministic).actions)
        if "episode" in info:
            outcomes.append(info["episode"]["outcome"])
    out = torch.cat(outcomes)
    return float((out == SUCCESS).float().mean()), int(out.numel())


@pytest.mark.slow
def test_trained_policy_beats_random():
    cfg = load_train_config(CONFIG)
    trainer = Trainer(cfg)
    t0 = time.perf_counter()
    while trainer.counters.iteration < trainer.n_iterations:
        trainer.train_iteration()
    wall = time.perf_counter() - t0
    scenario = cfg.scenario()
    trained, n_trained = _success_rate(trainer.policy, scenario)
    rand, n_rand = _success_rate(RandomPolicy(scenario.task.K, seed=0), scenario)
    print(f"\nlearning test: {trainer.counters.robot_steps} robot-steps in {wall:.1f} s; success rate "
          f"trained (argmax) {trained:.2f} over {n_trained} episodes, random {rand:.2f} over {n_rand}")
    assert trained >= 0.8
    assert trained >= rand + 0.5
