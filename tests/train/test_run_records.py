"""Run records hold resolved values; resume compares them; old checkpoints are refused clearly;
baseline settings come from YAML like every other config."""

import pytest
import torch
import yaml

from mrtanav.env.config import load_scenario
from mrtanav.policies.io import load_policy
from mrtanav.policies.registry import load_baseline_config, make_policy
from mrtanav.train.checkpoint import CHECKPOINT_NAME, read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.run import TrainError, train
from mrtanav.utils.config import ConfigError, to_dict
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

TINY = {"env": {"scenario": "paper", "num_envs": 2, "overrides": {"T_max": 30}},
        "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16}, "run": {"total_steps": 32}}


def test_config_yaml_holds_the_resolved_scenario(tmp_path):
    train(TINY, tmp_path / "r", quiet=True, tensorboard=False)
    rec = yaml.safe_load((tmp_path / "r" / "config.yaml").read_text())
    want = to_dict(load_scenario("paper", T_max=30))
    assert rec["resolved_scenario"] == want and rec["resolved_scenario"]["task"]["T_max"] == 30.0
    assert load_train_config(rec).resolved_scenario == want  # the record loads back as a config
    policy_cfg = yaml.safe_load(read_tensors(tmp_path / "r" / "policy.safetensors", "mrtanav-policy-v2")[1]["config"])
    assert policy_cfg["resolved_scenario"] == want


def test_a_record_whose_scenario_no_longer_resolves_is_refused():
    rec = load_train_config(TINY).resolved()
    data = to_dict(rec)
    data["resolved_scenario"]["task"]["T_max"] = 99.0
    with pytest.raises(ConfigError, match=r"resolved_scenario.task.T_max: recorded 99.0 vs now 30.0"):
        load_train_config(data)


def test_resume_compares_resolved_values(tmp_path):
    train(TINY, tmp_path / "r", quiet=True, tensorboard=False)
    other = {**TINY, "env": {**TINY["env"], "overrides": {"T_max": 31}}}
    with pytest.raises(TrainError, match="T_max: checkpoint 30.0 vs given 31.0"):
        train(other, tmp_path / "r", steps=64, resume=True, quiet=True, tensorboard=False)


def test_an_old_checkpoint_is_refused_with_a_clear_message(tmp_path):
    train(TINY, tmp_path / "r", quiet=True, tensorboard=False)
    tensors, meta = read_tensors(tmp_path / "r" / CHECKPOINT_NAME, "mrtanav-checkpoint-v3")
    meta = {k: v for k, v in meta.items() if k not in ("format", "sha256")}
    write_tensors(tmp_path / "old.safetensors", tensors, meta, "mrtanav-checkpoint-v1")
    with pytest.raises(TensorFileError, match="older mrtanav.*--init-from"):
        read_checkpoint(tmp_path / "old.safetensors")
    net = load_policy(tmp_path / "old.safetensors").net  # its weights still load
    assert all(torch.equal(v, tensors[f"model/{k}"]) for k, v in net.state_dict().items())


def test_baseline_settings_from_yaml(tmp_path):
    f = tmp_path / "b.yaml"
    f.write_text("orca:\n  time_horizon: 3.5\nfan:\n  r_safe: 0.5\n")
    cfg = load_baseline_config(f)
    assert cfg.orca.time_horizon == 3.5 and cfg.fan.r_safe == 0.5
    pol, _ = make_policy("hungarian-orca", load_scenario("paper-test"), baselines=cfg)
    assert pol.controller.cfg.time_horizon == 3.5
    fan, _ = make_policy("fan", load_scenario("paper-test"), baselines=cfg)
    assert fan.cfg.r_safe == 0.5
    f.write_text("orca:\n  horizon: 3\n")
    with pytest.raises(ConfigError, match="unknown key 'orca.horizon'"):
        load_baseline_config(f)


@pytest.mark.parametrize("name", ["config.yaml", "long/config.yaml"])
def test_shipped_configs_carry_their_resolved_scenario(name):
    from mrtanav.pretrained import POLICY_FILE

    cfg = load_train_config(yaml.safe_load((POLICY_FILE.parent / name).read_text()))
    assert cfg.resolved_scenario == to_dict(cfg.scenario())  # load_train_config also refuses a drifted one
