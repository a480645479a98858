import pytest

from mrtanav.env.config import load_scenario
from mrtanav.utils.config import ConfigError


def test_unknown_key_is_named():
    with pytest.raises(ConfigError, match=r"unknown key 'lidar.noise_sd'.*noise_std"):
        load_scenario({"lidar": {"noise_sd": 0.0}})


def test_wrong_type_is_named():
    with pytest.raises(ConfigError, match=r"task.K: expected an integer, got 'x'"):
        load_scenario("paper", K="x")


def test_out_of_range_is_named():
    with pytest.raises(ConfigError, match=r"n_robots: 129 is out of range; allowed \[1, 128\]"):
        load_scenario("random", n_robots=129)
    with pytest.raises(ConfigError, match=r"lidar.noise_std: -1.0 is out of range"):
        load_scenario("paper", lidar_noise_std=-1.0)


def test_bad_choice_is_named():
    with pytest.raises(ConfigError, match=r"goals.mode: 'grid' is not allowed; choose one of"):
        load_scenario("paper", goals_mode="grid")


def test_overrides_flat_and_section():
    s = load_scenario("paper", lidar_noise_std=0.0, T_max=60, E_g=7)
    assert s.lidar.noise_std == 0.0 and s.task.T_max == 60.0 and s.goals.E_g == 7


def test_unknown_override_and_scenario():
    with pytest.raises(ConfigError, match="unknown override 'speed_of_light'"):
        load_scenario("paper", speed_of_light=1)
    with pytest.raises(ConfigError, match="unknown scenario 'nope'"):
        load_scenario("nope")


def test_cross_field_validation():
    with pytest.raises(ConfigError, match="starts.poses: 2 poses given, n_robots is 3"):
        load_scenario("paper", n_robots=3)
    with pytest.raises(ConfigError, match="range_min"):
        load_scenario("paper", lidar_range_min=4.0)
