"""EvalSettings: one checked object for a comparison's shared settings; bad values refused by field."""

import dataclasses
from pathlib import Path

import pytest
import torch

from mrtanav.eval.settings import EvalSettings


@pytest.mark.parametrize("field, value, msg", [
    ("sim_hours", 0, "sim_hours must be a positive number, got 0"),
    ("sim_hours", -1.0, "sim_hours must be a positive number"),
    ("sim_hours", float("nan"), "sim_hours must be a positive number"),
    ("sim_hours", float("inf"), "sim_hours must be a positive number"),
    ("sim_hours", "1", "sim_hours must be a positive number, got '1'"),
    ("sim_hours", True, "sim_hours must be a positive number"),
    ("seeds", (), "seeds: give at least one seed"),
    ("seeds", (0, 1.5), "seeds must be integers, got 1.5"),
    ("seeds", (3, 0, 3), "seeds names 3 more than once"),
    ("seeds", 7, "seeds must be a sequence of integers, got 7"),
    ("num_envs", 0, "num_envs must be a positive integer, got 0"),
    ("num_envs", 2.0, "num_envs must be a positive integer"),
    ("threads", 0, "threads must be a positive integer or None, got 0"),
    ("device", "warp-drive", "device must be a torch device name"),
    ("device", 3, "device must be a torch device or its name, got 3"),
    ("baselines", {"fan": {}}, "baselines must be a BaselineConfig or None, got dict"),
    ("out", 3, "out must be a folder path or None, got 3"),
    ("resume", "yes", "resume must be True or False, got 'yes'"),
    ("overwrite", 1, "overwrite must be True or False"),
    ("quiet", None, "quiet must be True or False"),
    ("with_paper", "no", "with_paper must be True or False"),
    ("reference", "", "reference must be a method name"),
    ("scenario_overrides", (("T_max",),), "scenario_overrides must be (key, value) pairs"),
])
def test_bad_values_are_refused_in_one_line_naming_the_field(field, value, msg):
    with pytest.raises(ValueError) as err:
        EvalSettings(**{field: value})
    text = str(err.value)
    assert msg in text and text.startswith(field) and "\n" not in text


def test_values_are_normalised_and_frozen(tmp_path):
    s = EvalSettings(sim_hours=1, seeds=[2, 0], out=str(tmp_path), device=torch.device("cpu"),
                     scenario_overrides={"T_max": 60})
    assert s.seeds == (2, 0) and s.out == Path(tmp_path) and s.scenario_overrides == (("T_max", 60),)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.sim_hours = 2.0  # type: ignore[misc]
    assert dataclasses.replace(s, resume=True).resume and not s.resume


def test_load_applies_the_overrides():
    plain = EvalSettings().load("paper-test")
    changed = EvalSettings(scenario_overrides=(("T_max", 60),)).load("paper-test")
    assert plain.name == changed.name == "paper-test"
    assert changed.task.T_max == 60 != plain.task.T_max
    assert EvalSettings().load(plain) is plain


def test_quiet_silences_progress():
    assert EvalSettings(quiet=True).progress is False and EvalSettings(quiet=True).bar_quiet is True
    assert EvalSettings().bar_quiet is None
