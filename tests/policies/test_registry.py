"""``--policy`` names of the baselines."""

import importlib

import pytest

from mrtanav.env.config import load_scenario
from mrtanav.policies.fan import FanPolicy
from mrtanav.policies.long import LongPolicy
from mrtanav.policies.orca import AssignmentORCAPolicy
from mrtanav.policies.registry import SPEC_LOADERS, make_policy, parse, policy_names
from mrtanav.policies.spec import FRAMEWORKS

SCEN = load_scenario("paper-test")


@pytest.mark.parametrize("name, mode", [("hungarian-orca", "hungarian"), ("minmax-orca", "minmax"),
                                        ("greedy-orca", "greedy"), ("index-orca", "index")])
def test_classical_pipelines(name, mode):
    pol, about = make_policy(name, SCEN)
    assert isinstance(pol, AssignmentORCAPolicy) and pol.task.options["assignment"] == mode and pol.name == name
    assert "PRIVILEGED" in about and pol.n_goals_input == 1


@pytest.mark.parametrize("name, cls, mode", [("long", LongPolicy, "index"), ("long-minmax", LongPolicy, "minmax"),
                                             ("fan", FanPolicy, "index"), ("fan-hungarian", FanPolicy, "hungarian")])
def test_learned_baselines_use_the_shipped_long_policy(name, cls, mode):
    pol, about = make_policy(name, SCEN)
    assert isinstance(pol, cls) and pol.task.options["assignment"] == mode and pol.name == name
    assert pol.n_goals_input == 1
    assert mode in about


@pytest.mark.parametrize("name", ["long-auction", "fan-", "orca", "bogus-orca"])
def test_unknown_names_refused(name):
    with pytest.raises(ValueError, match="neither a built-in name"):
        make_policy(name, SCEN)


def test_names_listed():
    assert {"long", "fan", "hungarian-orca", "minmax-orca", "greedy-orca"} <= set(policy_names())


@pytest.mark.parametrize("text, framework, file, shield", [
    ("sb3:runs/model.zip", "sb3", "runs/model.zip", False),
    ("benchmarl:run/checkpoints/checkpoint_200.pt+shield", "benchmarl", "run/checkpoints/checkpoint_200.pt", True),
    ("benchmarl:actor.safetensors", "benchmarl", "actor.safetensors", False),
    ("C:/runs/policy.safetensors", None, "C:/runs/policy.safetensors", False),  # not a framework prefix: a file
    ("runs/policy.safetensors", None, "runs/policy.safetensors", False),
])
def test_framework_files_parse(text, framework, file, shield):
    spec = parse(text)
    assert (spec.framework, spec.file, spec.shield, spec.method) == (framework, file, shield, None)
    assert spec.sb3 is (framework == "sb3")  # the old flag, kept as a property


def test_every_framework_prefix_has_a_loader_and_is_in_the_help():
    from mrtanav.cli.common import POLICY_HELP

    assert set(SPEC_LOADERS) == set(FRAMEWORKS)
    for prefix, (module, attr, _, extra) in SPEC_LOADERS.items():
        assert getattr(importlib.import_module(module), attr) and extra
        assert f"{prefix}:FILE" in POLICY_HELP


def test_a_missing_framework_file_is_named(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        make_policy(f"benchmarl:{tmp_path / 'none.pt'}", SCEN)
