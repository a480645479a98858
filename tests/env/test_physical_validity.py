"""Scenarios that cannot be simulated honestly are refused when they load, naming the key."""

import pytest

from mrtanav.env.config import load_scenario
from mrtanav.utils.config import ConfigError


def _world(**over):
    base = {"name": "w", "n_robots": 2, "starts": {"mode": "fixed", "poses": [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]},
            "goals": {"mode": "fixed", "positions": [[0.0, 1.0], [0.0, -1.0]]}}
    for key, value in over.items():
        section, _, field = key.partition("__")
        base[section] = {**base.get(section, {}), field: value} if field else value
    return base


def test_the_reference_world_loads():
    assert load_scenario(_world()).n_robots == 2


@pytest.mark.parametrize("poses, match", [
    ([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], r"starts.poses\[0\] and \[1\] are 0 m apart"),
    ([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0]], r"0.4 m apart, inside the collision distance robot_factor x R = 0.4 m"),
    ([[-1.84, 0.0, 0.0], [1.0, 0.0, 0.0]], r"starts.poses\[0\]: \(-1.84, 0\) is 0.01 m from a wall"),
])
def test_starts_inside_the_collision_distance_are_refused(poses, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(_world(starts__poses=poses))


def test_a_start_next_to_a_static_obstacle_is_refused():
    geometry = {"circles": [[-1.0, 0.25, 0.1]]}  # surface 0.15 m from robot 0: inside 1.1 x 0.2 m
    with pytest.raises(ConfigError, match=r"starts.poses\[0\]: \(-1, 0\) is 0.15 m from a wall or obstacle"):
        load_scenario(_world(geometry=geometry))


def test_movers_outside_the_arena_or_too_fast_are_refused():
    mover = {"radius": 0.1, "position": [50.0, 50.0], "velocity": [0.1, 0.0]}
    with pytest.raises(ConfigError, match=r"geometry.movers\[0\].position: \(50, 50\) is outside the free arena"):
        load_scenario(_world(geometry={"movers": [mover]}))
    loop = {"radius": 0.1, "mode": "waypoints", "waypoints": [[0.0, 0.5], [9.0, 0.5]]}
    with pytest.raises(ConfigError, match=r"geometry.movers\[0\].waypoints\[1\]: \(9, 0.5\) is outside"):
        load_scenario(_world(geometry={"movers": [loop]}))
    fast = {**mover, "position": [0.0, 0.5], "velocity": [1e30, 0.0]}
    with pytest.raises(ConfigError, match=r"geometry.movers\[0\].velocity: 1e\+30 m/s; moving obstacles are limited"):
        load_scenario(_world(geometry={"movers": [fast]}))
