"""BenchMARL runs its MAPPO on our task (a short seeded experiment, CSV logs written)."""

import torch
from benchmarl.algorithms import MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig

from mrtanav.env.benchmarl_task import MRTATask


def test_mappo_experiment_runs_on_the_mrta_task(tmp_path):
    cfg = ExperimentConfig.get_from_yaml()
    cfg.prefer_continuous_actions = False
    cfg.max_n_frames = cfg.on_policy_collected_frames_per_batch = 200
    cfg.on_policy_n_envs_per_worker = 4
    cfg.on_policy_minibatch_size, cfg.on_policy_n_minibatch_iters = 100, 1
    cfg.evaluation, cfg.render, cfg.loggers, cfg.save_folder = False, False, ["csv"], str(tmp_path)
    cfg.checkpoint_at_end = False
    task = MRTATask.PAPER.get_task(config={"scenario": "paper"})
    exp = Experiment(task=task, algorithm_config=MappoConfig.get_from_yaml(), model_config=MlpConfig.get_from_yaml(),
                     critic_model_config=MlpConfig.get_from_yaml(), seed=0, config=cfg)
    before = [p.clone() for p in exp.policy.parameters()]
    exp.run()
    assert exp.total_frames == 200 and exp.n_iters_performed == 1
    assert any(not torch.equal(a, b) for a, b in zip(before, exp.policy.parameters()))  # MAPPO updated it
    assert list(tmp_path.rglob("*.csv"))
