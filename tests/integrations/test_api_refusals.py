"""Refusals of the Gymnasium, TorchRL and PettingZoo adapters (issue 38, item 4): float or bool
actions, a list of seeds, reset options and a non-bool ``flatten`` raise ValueError naming the
argument; a refused call leaves the batched env's state unchanged."""

import numpy as np
import pytest
import torch
from tensordict import TensorDict

from mrtanav.integrations.gymnasium import MRTAJointEnv, MRTAVectorEnv, make_vector_env
from mrtanav.integrations.pettingzoo import MRTAParallelEnv
from mrtanav.integrations.torchrl import MRTATorchRLEnv


def _same(a: dict[str, torch.Tensor], b: dict[str, torch.Tensor]) -> bool:
    return set(a) == set(b) and all(torch.equal(a[k], b[k]) for k in a)


@pytest.fixture
def vec() -> MRTAVectorEnv:
    env = MRTAVectorEnv("paper", num_worlds=2, seed=0)
    env.reset(seed=0)
    env.step(np.full((4, 2), 12, np.int64))
    return env


@pytest.mark.parametrize("actions, match", [
    (np.full((4, 2), 3.0), "actions must be integer class indices.*float64"),
    (np.full((4, 2), 3.7), "actions must be integer class indices.*float64"),
    (np.ones((4, 2), bool), "actions must be integer class indices.*bools"),
    ([[True, 1]] * 4, "actions must be integer class indices, got bools"),
    (torch.full((4, 2), 3.0), "actions must be integer class indices"),
])
def test_vector_env_refuses_float_and_bool_actions(vec, actions, match):
    before = vec.env.state_dict()
    with pytest.raises(ValueError, match=match):
        vec.step(actions)
    assert _same(before, vec.env.state_dict())


def test_vector_env_integer_actions_are_unchanged():
    a, b = MRTAVectorEnv("paper", num_worlds=2, seed=0), MRTAVectorEnv("paper", num_worlds=2, seed=0)
    a.reset(seed=3)
    b.reset(seed=3)
    act = np.random.default_rng(0).integers(0, 17, (4, 2))
    out_a, out_b = a.step(act), b.step(act.astype(np.int32).tolist())
    assert np.array_equal(out_a[0], out_b[0]) and np.array_equal(out_a[1], out_b[1])


@pytest.mark.parametrize("seed", [[1, 2, 3], [1, 2, 3, 4], (5,), np.arange(4)])
def test_vector_env_refuses_a_list_of_seeds(vec, seed):
    before = vec.env.state_dict()
    with pytest.raises(ValueError, match="seed must be None or one integer.*share one generator"):
        vec.reset(seed=seed)
    assert _same(before, vec.env.state_dict())


def test_reset_options_are_refused_everywhere(vec):
    before = vec.env.state_dict()
    with pytest.raises(ValueError, match=r"reset options has unknown key\(s\) 'bogus'"):
        vec.reset(options={"bogus": 1})
    assert _same(before, vec.env.state_dict())
    with pytest.raises(ValueError, match="'bogus'"):
        MRTAJointEnv("paper", seed=0).reset(options={"bogus": 1})
    vec.reset(seed=1, options={})  # no options, or an empty dict, are fine


@pytest.mark.parametrize("flatten", ["no", 0, None])
def test_flatten_must_be_a_bool(flatten):
    with pytest.raises(ValueError, match="flatten must be True or False"):
        MRTAVectorEnv("paper", num_worlds=1, flatten=flatten)
    with pytest.raises(ValueError, match="flatten must be True or False"):
        make_vector_env(1, "paper", flatten=flatten)


@pytest.mark.parametrize("action", [np.full(4, 3.0), np.full(4, 3.7), np.zeros(4, bool)])
def test_joint_env_refuses_float_and_bool_actions(action):
    env = MRTAJointEnv("paper", seed=0)
    env.reset(seed=0)
    before = env.env.state_dict()
    with pytest.raises(ValueError, match="action must be integer class indices"):
        env.step(action)
    assert _same(before, env.env.state_dict())


@pytest.mark.parametrize("dtype, value", [(torch.float32, 3.7), (torch.float64, 3.0), (torch.bool, True)])
def test_torchrl_refuses_float_and_bool_actions(dtype, value):
    env = MRTATorchRLEnv("paper", num_envs=2, seed=0)
    env.reset()
    before = env.env.state_dict()
    td = TensorDict({"agents": TensorDict({"action": torch.full((2, 2), value, dtype=dtype)}, batch_size=(2, 2))},
                    batch_size=(2,))
    with pytest.raises(ValueError, match=r"\('agents', 'action'\) must be integer class indices"):
        env.step(td)
    assert _same(before, env.env.state_dict())


@pytest.mark.parametrize("act", [[3.0, 1.0], [3.7, 1], [True, 1], np.array([1, 0], bool)])
def test_pettingzoo_refuses_float_and_bool_actions(act):
    env = MRTAParallelEnv("paper", seed=0)
    env.reset(seed=0)
    before = env.env.state_dict()
    with pytest.raises(ValueError, match="action of robot_0 must be 2 integers"):
        env.step({"robot_0": act, "robot_1": [8, 8]})
    assert _same(before, env.env.state_dict())


def test_pettingzoo_reset_options_are_accepted_and_change_nothing():
    """The documented exception: PettingZoo's own parallel_api_test resets with options={"options": 1},
    so MRTAParallelEnv accepts any options and ignores them (the reset is that of no options)."""
    a, b = MRTAParallelEnv("paper", seed=0), MRTAParallelEnv("paper", seed=0)
    obs_a, _ = a.reset(seed=5, options={"bogus": 1})
    obs_b, _ = b.reset(seed=5)
    def equal(x, y):  # noqa: ANN001, ANN202 - nested dicts of arrays
        if isinstance(x, dict):
            return x.keys() == y.keys() and all(equal(x[k], y[k]) for k in x)
        return np.array_equal(x, y)

    assert equal(obs_a, obs_b) and _same(a.env.state_dict(), b.env.state_dict())
