"""The Gymnasium adapter: checkers, and the episode contract computed by hand."""

import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from mrtanav.integrations.gymnasium import MRTAJointEnv, MRTAVectorEnv, check_vector_env, vector_to_obs
from tests.conftest import fixed_scenario, idx_for


@pytest.mark.slow
def test_vector_env_passes_the_checker_flat_and_dict():
    check_vector_env(lambda: MRTAVectorEnv("paper", num_worlds=3, seed=0), steps=300)
    check_vector_env(lambda: MRTAVectorEnv("paper", num_worlds=2, seed=1, flatten=False), steps=300)


def test_joint_view_passes_gymnasiums_check_env():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(MRTAJointEnv("paper", seed=0), skip_render_check=True)
    assert not [str(w.message) for w in caught]


def test_flat_observation_is_the_dict_in_order():
    env = MRTAVectorEnv("paper", num_worlds=2, seed=3)
    flat, _ = env.reset(seed=3)
    obs = env.env.observe()
    back = vector_to_obs(__import__("torch").as_tensor(flat), env.dict_space)
    for k, v in obs.items():
        np.testing.assert_array_equal(back[k].numpy(), v.reshape((4,) + tuple(v.shape[2:])).numpy())


def test_parked_robot_waits_with_dead_steps_until_its_world_resets():
    # robot 0 starts 0.1 m from goal 0 (radius 0.2): it parks on the first step; robot 1 stands still
    scen = fixed_scenario([(-1.0, 0.0, 0.0), (1.5, 1.5, 0.0)], [(-0.9, 0.0), (-1.5, -1.5)], T_max=2.0)
    env = MRTAVectorEnv(scen, num_worlds=1, seed=0)
    env.reset(seed=0)
    stop = np.full((2, 2), idx_for(0.0))
    obs, rew, term, trunc, info = env.step(stop)
    assert term.tolist() == [True, False] and trunc.tolist() == [False, False]
    assert info["active"].tolist() == [True, True] and rew[0] > 0  # the arrival reward
    assert info["_final_obs"].tolist() == [True, False]
    np.testing.assert_array_equal(info["final_obs"][0], obs[0])  # its world goes on: the robot waits
    parked = env.env.poses[0, 0].clone()
    steps = int(round(2.0 / 0.2))
    for _ in range(2, steps):  # dead steps: no reward, no flags, action ignored
        act = stop.copy()
        act[0] = 0  # class 0 (full reverse, full turn) for the parked robot: ignored
        obs, rew, term, trunc, info = env.step(act)
        assert info["active"].tolist() == [False, True]
        assert rew[0] == 0 and not term[0] and not trunc[0]
        assert env.env.poses[0, 0].tolist() == parked.tolist()  # it did not move
        assert "final_obs" not in info
    obs, rew, term, trunc, info = env.step(stop)  # T_max: robot 1 is truncated, the world resets
    assert trunc.tolist() == [False, True] and term.tolist() == [False, False]
    assert info["active"].tolist() == [False, True] and info["_final_obs"].tolist() == [False, True]
    assert info["final_info"]["episode"]["l"][1] == steps and info["final_info"]["episode"]["r"][0] == 0
    assert not np.array_equal(info["final_obs"][1], obs[1])  # obs is the next episode's first
    obs, rew, term, trunc, info = env.step(stop)
    assert info["active"].tolist() == [True, True]  # both act again in the new episode


def test_gym_make_gives_the_joint_view_and_passes_check_env():
    import gymnasium

    env = gymnasium.make("mrtanav/MRTA-v0", scenario="paper-test")  # registered when this module is imported
    assert isinstance(env.unwrapped, MRTAJointEnv) and env.unwrapped.scenario.name == "paper-test"
    assert env.action_space.shape == (4,)  # flat MultiDiscrete([K] * 2N): what single-agent libraries take
    check_env(env.unwrapped, skip_render_check=True)
    # naming the module in the id works without importing it first
    named = gymnasium.make("mrtanav.integrations.gymnasium:mrtanav/MRTA-v0", scenario="paper-test")
    a, _ = env.reset(seed=4)
    b, _ = named.reset(seed=4)
    np.testing.assert_array_equal(a, b)


def test_joint_actions_flat_or_per_robot_are_the_same():
    flat_env, pair_env = MRTAJointEnv("paper-test", seed=0), MRTAJointEnv("paper-test", seed=0)
    flat_env.reset(seed=2)
    pair_env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(5):
        act = rng.integers(0, 17, size=4)
        np.testing.assert_array_equal(flat_env.step(act)[0], pair_env.step(act.reshape(2, 2))[0])
    with pytest.raises(ValueError, match=r"action must have shape \(4,\) or \(2, 2\)"):
        flat_env.step(np.zeros(3, int))


def test_make_vec_counts_worlds():
    import gymnasium

    venv = gymnasium.make_vec("mrtanav/MRTA-v0", num_envs=3, scenario="paper-test", seed=0)
    assert isinstance(venv, MRTAVectorEnv) and venv.num_envs == 3 * 2 and venv.B == 3
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (6, venv.single_observation_space.shape[0])
    with pytest.raises(ValueError, match="counts worlds"):
        gymnasium.make_vec("mrtanav/MRTA-v0", num_envs=0, scenario="paper-test")
