"""A method is one file (tests/policies/example_method.py): named by the grammar, built by the
registry, evaluated by the protocol, with nothing else edited."""

import pytest

from mrtanav.env import load_scenario
from mrtanav.eval.run import evaluate
from mrtanav.policies.methods import METHODS
from mrtanav.policies.registry import make_policy, parse
from tests.policies import example_method  # noqa: F401  (registers the method)


@pytest.fixture(autouse=True, scope="module")
def _registered():
    yield
    del METHODS["creep"]  # leave the registry as the other tests expect it


def test_the_grammar_names_the_new_method_and_its_modes():
    assert parse("creep").method == "creep" and parse("creep").mode is None
    fast = parse("creep-fast+shield")
    assert (fast.method, fast.mode, fast.shield, fast.base) == ("creep", "fast", True, "creep-fast")
    assert parse("creep-warp").file == "creep-warp"  # not a mode of the method: a file name


def test_registry_builds_it_fully_constructed_and_the_protocol_runs_it(tmp_path):
    scenario = load_scenario("paper-test")
    policy, about = make_policy("creep-fast", scenario)
    assert policy.name == "creep-fast" and policy.speed == 1.0 and about.startswith("example:")
    shielded, _ = make_policy("creep+shield", scenario)
    assert shielded.name == "creep+shield"
    res = evaluate("creep-fast", "paper-test", 0.02, tmp_path / "ev", num_envs=4)
    assert res["episodes"] > 0 and res["method"] == "creep-fast"


def test_an_unknown_mode_is_refused_naming_the_choices():
    with pytest.raises(ValueError, match="neither a built-in name"):
        make_policy("creep-warp", load_scenario("paper-test"))
