"""BenchMARL's MAPPO on our task: a short seeded run on an easy setting improves the greedy policy
against its untrained self, and a tiny experiment on the paper scenario writes its CSV logs.

How the learning check was sized (seeded runs on the easy setting of ``_easy_world``; "greedy" is
``_greedy_reward_per_step``, 400 steps; "flipped" negates the GAE advantage, a wrong-signed learner):

* BenchMARL's MAPPO defaults (MLP [256, 256] Tanh, lambda 0.9, no advantage normalisation) with
  lr 1e-3, 1200 frames per batch, 8 envs, minibatch 400 x 4 iters, 36,000 frames (72 s): did not
  learn (its evaluation return -319 -> -343).
* MLP [64] Tanh, gamma 0.99, lambda 0.95, lr 1e-3, 512 frames per batch (8 envs x 64 steps),
  minibatch 256 x 8 iters (4 epochs), advantages normalised per minibatch, 6144 frames (11-17 s):
  seed 0 -2.655 -> -1.588, seed 1 -3.088 -> -1.908, seed 2 -4.032 -> -1.772, seed 3 -1.908 -> -1.980;
  12,288 frames: seeds 0/1/2 -> -1.562 / -1.807 / -1.333. Flipped, 6144 frames: seed 0 -> -3.379,
  seed 1 -> -2.378, seed 2 -> -3.582 (a bad untrained policy, e.g. seed 2's, which collides often,
  can be "improved" by a wrong-signed learner too: hence the absolute bound below as well).
* The same without advantage normalisation (BenchMARL's MAPPO as it is), 6144 frames: seed 0 -> -1.951,
  seed 2 -> -1.841; 12,288 frames: seed 0 -> -2.392, seed 1 -> -1.761.
* 8192 frames (17-28 s on the loaded 2-core machine), normalised: seed 0 -2.655 -> -1.920, seed 1
  -3.088 -> -1.891, seed 3 -1.908 -> -1.712; not normalised: seed 0 -> -1.623, seed 1 -> -3.611,
  seed 3 -> -1.633; flipped, normalised: seed 0 -> -4.526, seed 2 -> -2.693; flipped, not normalised: seed 0 -> -2.637,
  seed 1 -> -3.960, seed 2 -> -3.261.
* Variants at 6144 frames: 16 iters (8 epochs): seed 1 -> -1.451, seed 3 -> -1.991; lr 3e-3: seed 1
  -> -2.324, seed 3 -> -1.096; 256 frames per batch, minibatch 128: seed 1 -> -1.734, seed 3 -> -3.342.
"""

import pytest
import torch
import yaml
from benchmarl.algorithms import MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig
from torchrl.envs.utils import ExplorationType, set_exploration_type

from mrtanav.env.config import load_scenario
from mrtanav.integrations.benchmarl import MRTABenchMARLTask
from mrtanav.integrations.torchrl import MRTATorchRLEnv
from mrtanav.utils.config import to_dict


def _easy_world(tmp_path) -> str:
    """One robot, one random goal, 30 s episodes (the setting SB3's PPO learns in tests/integrations/test_sb3.py)."""
    world = tmp_path / "easy.yaml"
    world.write_text(yaml.safe_dump({**to_dict(load_scenario("scale-2", n_robots=1, n_goals=1, T_max=30.0)),
                                     "name": "easy"}))
    return str(world)


def _greedy_reward_per_step(policy, world: str, steps: int = 400) -> float:
    """The mean reward per robot-step of the policy's deterministic actions on 8 seeded worlds."""
    env = MRTATorchRLEnv(world, num_envs=8, seed=123)
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.rollout(steps, policy, break_when_any_done=False)
    return float(td["next", "agents", "reward"].sum()) / (steps * 8 * env.N)


def _config(tmp_path, frames: int, frames_per_batch: int, n_envs: int, minibatch: int, iters: int
            ) -> ExperimentConfig:
    cfg = ExperimentConfig.get_from_yaml()
    cfg.prefer_continuous_actions = False
    cfg.max_n_frames, cfg.on_policy_collected_frames_per_batch = frames, frames_per_batch
    cfg.on_policy_n_envs_per_worker = n_envs
    cfg.on_policy_minibatch_size, cfg.on_policy_n_minibatch_iters = minibatch, iters
    cfg.evaluation, cfg.render, cfg.loggers, cfg.save_folder = False, False, ["csv"], str(tmp_path)
    cfg.checkpoint_at_end = False
    return cfg


@pytest.mark.slow
def test_mappo_learns_on_an_easy_setting(tmp_path):
    """8192 seeded frames of MAPPO raise the greedy reward per step by at least 0.5 and to at least
    -2.2 (seed 0: -2.655 -> -1.920; the module docstring has the runs behind these numbers). No
    update gives exactly +0; a wrong-signed one ends below -2.3 in every run there, and on seed 0
    it does not improve at all."""
    world = _easy_world(tmp_path)
    cfg = _config(tmp_path, frames=8192, frames_per_batch=512, n_envs=8, minibatch=256, iters=8)
    cfg.lr, cfg.gamma = 1e-3, 0.99
    algo = MappoConfig.get_from_yaml()
    algo.lmbda = 0.95
    mlp = MlpConfig.get_from_yaml()
    mlp.num_cells = [64]
    exp = Experiment(task=MRTABenchMARLTask.PAPER.get_task(config={"scenario": world}), algorithm_config=algo,
                     model_config=mlp, critic_model_config=mlp, seed=0, config=cfg)
    exp.losses["agents"].normalize_advantage = True  # per minibatch, as SB3's PPO does
    before = _greedy_reward_per_step(exp.policy, world)
    exp.run()
    after = _greedy_reward_per_step(exp.policy, world)
    print(f"BenchMARL MAPPO greedy reward per step: {before:.3f} -> {after:.3f}")
    assert exp.total_frames == 8192 and exp.n_iters_performed == 16
    assert after >= before + 0.5
    assert after >= -2.2


def test_mappo_experiment_writes_csv_logs(tmp_path):
    cfg = _config(tmp_path, frames=200, frames_per_batch=200, n_envs=4, minibatch=100, iters=1)
    task = MRTABenchMARLTask.PAPER.get_task(config={"scenario": "paper"})
    exp = Experiment(task=task, algorithm_config=MappoConfig.get_from_yaml(), model_config=MlpConfig.get_from_yaml(),
                     critic_model_config=MlpConfig.get_from_yaml(), seed=0, config=cfg)
    before = [p.clone() for p in exp.policy.parameters()]
    exp.run()
    assert exp.total_frames == 200 and exp.n_iters_performed == 1
    assert any(not torch.equal(a, b) for a, b in zip(before, exp.policy.parameters()))  # MAPPO updated it
    assert list(tmp_path.rglob("*.csv"))
