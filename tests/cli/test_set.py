"""--set key=value on train (config values) and eval (scenario overrides), validated like YAML."""

import json

import pytest

from mrtanav.cli import main
from mrtanav.train.config import apply_sets, load_train_config, parse_set, read_train_config_data
from mrtanav.utils.config import ConfigError


def test_sets_change_nested_config_values():
    data = apply_sets(read_train_config_data("fast"), ["ppo.lr=3e-4", "env.num_envs=16", "run.seed=7",
                                                       "env.overrides.T_max=60"])
    cfg = load_train_config(data)
    assert cfg.ppo.lr == 3e-4 and cfg.env.num_envs == 16 and cfg.run.seed == 7 and cfg.scenario().task.T_max == 60.0
    assert load_train_config("fast").ppo.lr != 3e-4  # the bundled file is untouched


def test_bad_sets_are_refused_naming_the_key():
    assert parse_set("ppo.bootstrap_truncated=false") == ("ppo.bootstrap_truncated", False)
    with pytest.raises(ConfigError, match="expected key=value"):
        parse_set("ppo.lr")
    with pytest.raises(ConfigError, match="ppo.lr.x: ppo.lr is not a section"):
        apply_sets(read_train_config_data("fast"), ["ppo.lr.x=1"])
    with pytest.raises(ConfigError, match="ppo.learning_rate"):
        load_train_config(apply_sets(read_train_config_data("fast"), ["ppo.learning_rate=1e-3"]))
    with pytest.raises(ConfigError, match="ppo.lr"):
        load_train_config(apply_sets(read_train_config_data("fast"), ["ppo.lr=fast"]))


def test_eval_set_overrides_the_scenario_and_renames_it(tmp_path, capsys):
    out = tmp_path / "ev"
    assert main(["eval", "--policy", "nearest-goal", "--sim-hours", "0.005", "--envs", "2", "--out", str(out),
                 "--quiet", "--set", "T_max=20", "--set", "lidar_noise_std=0"]) == 0
    r = json.loads((out / "results.json").read_text())
    assert r["scenario"] == "paper-test[T_max=20,lidar_noise_std=0]" and r["split"]["family"] is None
    assert main(["eval", "--policy", "nearest-goal", "--out", str(tmp_path / "bad"), "--set", "T_maxx=3"]) == 2
    assert "unknown override 'T_maxx'" in capsys.readouterr().err
    assert not (tmp_path / "bad" / "results.json").exists()
