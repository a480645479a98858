"""The PettingZoo adapter passes PettingZoo's conformance test and renders."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import mrtanav


@pytest.mark.parametrize("scenario", ["paper", "random-3", "random-1"])
def test_parallel_api(scenario):
    env = mrtanav.make_parallel_env(scenario, seed=0)
    parallel_api_test(env, num_cycles=700)


def test_agents_leave_when_parked_and_bad_actions_refused():
    env = mrtanav.make_parallel_env("paper", seed=0, lidar_noise_std=0.0)
    obs, _ = env.reset(seed=0)
    assert env.agents == ["robot_0", "robot_1"] and obs["robot_0"]["o_l"].shape == (5, 360)
    with pytest.raises(ValueError, match="2 integers"):
        env.step({"robot_0": np.array([1.5, 2.0]), "robot_1": np.array([8, 8])})
    with pytest.raises(ValueError, match="not live"):
        env.step({"robot_7": np.array([8, 8])})


def test_rgb_render():
    env = mrtanav.make_parallel_env("stage2", seed=0, render_mode="rgb_array")
    env.reset(seed=0)
    env.step({a: np.array([14, 9]) for a in env.agents})
    img = env.render()
    assert img.shape == (480, 480, 3) and img.dtype == np.uint8
    assert img.std() > 10  # not a blank canvas
    env.close()


def test_official_seed_test_passes():
    # two environments, same seed, same sampled actions: identical observations, rewards and infos
    # (an episode record with "no arrival" as NaN would compare unequal to itself)
    from pettingzoo.test import parallel_seed_test

    parallel_seed_test(lambda: mrtanav.make_parallel_env("paper", seed=0), num_cycles=300)


def test_no_arrival_is_none_not_nan():
    env = mrtanav.make_parallel_env("paper", seed=0, T_max=2.0)  # the episode times out before any arrival
    env.reset(seed=0)
    episode = None
    while episode is None:
        _, _, _, _, infos = env.step({a: np.array([8, 8]) for a in env.agents})
        episode = next((i["episode"] for i in infos.values() if "episode" in i), None)
    assert episode["arrival_time_s"] == [None, None]
