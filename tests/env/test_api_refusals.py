"""Refusals of BatchedEnv's Python API (issue 38, item 4): unknown reset options and non-finite
snapshots raise ValueError naming the argument, and leave the environment exactly as it was."""

import pytest
import torch

from mrtanav.env.checks import check_reset_options
from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.utils.state import check_finite


def _stepped(seed: int = 0) -> BatchedEnv:
    env = BatchedEnv(load_scenario("paper"), 2, "cpu", seed=seed)
    env.reset(seed=seed)
    g = torch.Generator().manual_seed(seed)
    for _ in range(5):
        env.step(torch.randint(0, 17, (2, 2, 2), generator=g))
    return env


def _same(a: dict[str, torch.Tensor], b: dict[str, torch.Tensor]) -> bool:
    return set(a) == set(b) and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("options, match", [
    ({"bogus": 1}, r"reset options has unknown key\(s\) 'bogus'; allowed: none"),
    ({"seed": 3, "bogus": 1}, r"'bogus', 'seed'"),
    ("reset", "reset options must be None or a dict, got str"),
])
def test_reset_refuses_options_and_changes_nothing(options, match):
    env = _stepped()
    before = env.state_dict()
    with pytest.raises(ValueError, match=match):
        env.reset(options=options)
    assert _same(before, env.state_dict())


def test_reset_with_no_options_is_unchanged():
    a, b, c = (BatchedEnv(load_scenario("paper"), 2, "cpu", seed=1) for _ in range(3))
    oa, _ = a.reset(seed=4)
    ob, _ = b.reset(seed=4, options=None)
    oc, _ = c.reset(seed=4, options={})
    assert all(torch.equal(oa[k], ob[k]) and torch.equal(oa[k], oc[k]) for k in oa)


def test_allowed_options_are_named():
    assert check_reset_options({"x": 1}, allowed=("x",)) == {"x": 1}
    with pytest.raises(ValueError, match="allowed: 'x'"):
        check_reset_options({"y": 1}, allowed=("x",))


@pytest.mark.parametrize("key, value", [("sim.poses", float("nan")), ("sim.poses", float("inf")),
                                        ("env.start_poses", float("-inf"))])
def test_load_state_dict_refuses_non_finite_before_any_change(key, value):
    env = _stepped()
    state = env.state_dict()
    assert key in state and state[key].is_floating_point()
    state[key].view(-1)[0] = value
    target = _stepped(seed=7)
    before = target.state_dict()
    with pytest.raises(ValueError, match=rf"entry '{key}' holds 1 non-finite value\(s\) \(NaN or inf\)"):
        target.load_state_dict(state)
    assert _same(before, target.state_dict())


def test_load_state_dict_refuses_non_finite_on_a_fresh_env():
    state = _stepped().state_dict()
    state["sim.poses"] = torch.full_like(state["sim.poses"], float("nan"))
    fresh = BatchedEnv(load_scenario("paper"), 2, "cpu", seed=3)
    with pytest.raises(ValueError, match="'sim.poses'"):
        fresh.load_state_dict(state)
    with pytest.raises(RuntimeError, match="call reset"):  # refused before the reset a fresh env makes
        fresh.state_dict()


def test_load_state_dict_refuses_non_tensors_and_still_restores_finite_snapshots():
    env = _stepped()
    state = env.state_dict()
    with pytest.raises(ValueError, match="entry 'env.t' must be a tensor, got list"):
        env.load_state_dict({**state, "env.t": [0, 0]})
    with pytest.raises(ValueError, match="must be a dict of tensors"):
        check_finite("env", [1, 2])
    other = _stepped(seed=9)
    other.load_state_dict(state)
    assert _same(state, other.state_dict())
