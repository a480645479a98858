"""A BenchMARL-trained actor scored by mrtanav: exported to safetensors or read from the run's
checkpoint (``torch.load(weights_only=True)``, nothing unpickled), it acts as BenchMARL's own
policy does, through ``make_policy("benchmarl:FILE")`` and ``mrtanav eval --policy benchmarl:FILE``."""

import dataclasses
import json
import pickle

import pytest
import torch
from benchmarl.algorithms import MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig
from safetensors.torch import save_file
from torchrl.envs.utils import ExplorationType, set_exploration_type

from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.integrations.benchmarl import (
    BenchMARLPolicy,
    MRTABenchMARLTask,
    export_policy,
    load_benchmarl_policy,
)
from mrtanav.integrations.gymnasium import vector_to_obs
from mrtanav.integrations.torchrl import MRTATorchRLEnv
from mrtanav.policies.registry import make_policy


def _config(out) -> ExperimentConfig:
    cfg = ExperimentConfig.get_from_yaml()
    cfg.prefer_continuous_actions = False
    cfg.max_n_frames, cfg.on_policy_collected_frames_per_batch, cfg.on_policy_n_envs_per_worker = 200, 200, 4
    cfg.on_policy_minibatch_size, cfg.on_policy_n_minibatch_iters = 100, 1
    cfg.evaluation, cfg.render, cfg.loggers, cfg.save_folder = False, False, ["csv"], str(out)
    cfg.checkpoint_at_end = True
    return cfg


def _experiment(cfg: ExperimentConfig, activation: type = torch.nn.Tanh) -> Experiment:
    mlp = MlpConfig.get_from_yaml()
    mlp.num_cells, mlp.activation_class = [32], activation
    return Experiment(task=MRTABenchMARLTask.PAPER.get_task(config={"scenario": "paper"}),
                      algorithm_config=MappoConfig.get_from_yaml(), model_config=mlp, critic_model_config=mlp,
                      seed=0, config=cfg)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One 200-frame MAPPO iteration on ``paper`` (MLP [32], Tanh), checkpointed at its end."""
    out = tmp_path_factory.mktemp("benchmarl")
    exp = _experiment(_config(out))
    exp.run()
    (checkpoint,) = out.rglob("checkpoint_*.pt")
    return exp, export_policy(exp, out / "actor.safetensors"), checkpoint


def _benchmarl_actions(exp, obs: torch.Tensor) -> torch.Tensor:
    """BenchMARL's own deterministic joint classes (B, N) for flat observations (B, N, D)."""
    from tensordict import TensorDict

    td = TensorDict({"agents": TensorDict({"observation": obs}, batch_size=obs.shape[:2])}, batch_size=obs.shape[:1])
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        return exp.policy(td)["agents", "action"]


def _observations(seed: int = 0) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
    """Six worlds' first observations: the task's dict (6, N, ...) and BenchMARL's flat (6, N, D)."""
    env = MRTATorchRLEnv("paper", num_envs=6, seed=seed)
    flat = env.reset()["agents", "observation"]
    b, n, d = flat.shape
    obs = {k: v.reshape((b, n) + tuple(v.shape[1:])) for k, v in vector_to_obs(flat.reshape(b * n, d),
                                                                                 env.dict_space).items()}
    return obs, flat


@pytest.mark.parametrize("which", ["exported", "checkpoint"])
def test_the_loaded_actor_acts_as_benchmarl_does(run, which):
    exp, exported, checkpoint = run
    policy = load_benchmarl_policy(exported if which == "exported" else checkpoint, load_scenario("paper"))
    assert isinstance(policy, BenchMARLPolicy) and "Tanh" in policy.description
    obs, flat = _observations()
    joint = _benchmarl_actions(exp, flat)
    k = policy.K
    actions = policy.act(obs).actions
    assert actions.shape == (6, 2, 2) and actions.dtype == torch.long
    assert torch.equal(actions[..., 0] * k + actions[..., 1], joint)
    torch.manual_seed(0)
    sampled = policy.act(obs, deterministic=False).actions
    assert bool(((sampled >= 0) & (sampled < k)).all())


def test_one_network_per_robot(tmp_path):
    """``share_policy_params=False``: BenchMARL stacks one actor per robot; each robot gets its own."""
    cfg = _config(tmp_path)
    cfg.share_policy_params = False
    exp = _experiment(cfg, torch.nn.ReLU)  # not trained: its random networks differ per robot
    policy = load_benchmarl_policy(export_policy(exp, tmp_path / "actor.safetensors"), load_scenario("paper"))
    assert policy.layers[0][0].shape == (2, 32, 1843) and "ReLU" in policy.description
    obs, flat = _observations(1)
    actions = policy.act(obs).actions
    assert torch.equal(actions[..., 0] * policy.K + actions[..., 1], _benchmarl_actions(exp, flat))


def test_make_policy_names_benchmarl_files(run):
    _, exported, checkpoint = run
    policy, about = make_policy(f"benchmarl:{checkpoint}", load_scenario("paper"))
    assert isinstance(policy, BenchMARLPolicy) and "BenchMARL" in about and "checkpoint" in about
    _, about = make_policy(f"benchmarl:{exported}+shield", load_scenario("paper"))
    assert "action shield" in about


@pytest.mark.slow
def test_eval_scores_a_benchmarl_run(run, tmp_path):
    _, exported, _ = run
    out = tmp_path / "eval"
    assert main(["eval", "--policy", f"benchmarl:{exported}", "--scenario", "paper", "--sim-hours", "0.005",
                 "--envs", "2", "--out", str(out)]) == 0
    res = json.loads((out / "results.json").read_text())
    assert res["method"] == "actor" and res["episodes"] >= 0


def test_refusals(run, tmp_path):
    exp, exported, checkpoint = run
    with pytest.raises(ValueError, match="scenario scale-4 gives 1963"):  # trained on N = 2 robots: D differs
        load_benchmarl_policy(exported, load_scenario("scale-4"))
    evil = tmp_path / "evil.pt"
    evil.write_bytes(pickle.dumps(Experiment))  # a pickled class: weights_only refuses it, nothing runs
    with pytest.raises(ValueError, match="weights_only=True"):
        load_benchmarl_policy(evil, load_scenario("paper"))
    alone = tmp_path / "run" / "checkpoints" / "checkpoint_1.pt"  # a checkpoint without its run's hparams text
    alone.parent.mkdir(parents=True)
    alone.write_bytes(checkpoint.read_bytes())
    with pytest.raises(ValueError, match="export_policy"):
        load_benchmarl_policy(alone, load_scenario("paper"))
    other = tmp_path / "other.safetensors"
    save_file({"layers.0.weight": torch.zeros(2, 2)}, str(other), metadata={"format": "something-else"})
    with pytest.raises(ValueError, match="not an actor written by"):
        load_benchmarl_policy(other, load_scenario("paper"))
    with pytest.raises(ValueError, match="no such file"):
        make_policy(f"benchmarl:{tmp_path / 'missing.pt'}", load_scenario("paper"))
    exp_cfg = exp.model_config
    exp.model_config = dataclasses.replace(exp_cfg, norm_class=torch.nn.LayerNorm)
    try:
        with pytest.raises(ValueError, match="no norm"):
            export_policy(exp, tmp_path / "x.safetensors")
    finally:
        exp.model_config = exp_cfg
