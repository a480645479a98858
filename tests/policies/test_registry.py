"""``--policy`` names of the baselines."""

import pytest

from mrtanav.env.config import load_scenario
from mrtanav.policies.fan import FanPolicy
from mrtanav.policies.long import LongPolicy
from mrtanav.policies.orca import AssignmentORCAPolicy
from mrtanav.policies.registry import make_policy, policy_names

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
