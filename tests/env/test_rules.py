"""Episode rules from scripted trajectories: goal reached, parking, collision categories, timeout."""

import pytest
import torch

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.env.rules import CAT_A, CAT_B, CAT_C
from tests.conftest import const_actions

FULL, STOP = 16, 8  # class 16 -> c = 16/17 = 0.941 -> v = 0.2447 m/s; class 8 -> c = 0
V = 0.26 * 16 / 17  # m/s at class 16
STEP = V * 0.2  # 0.04894 m per control step


def _run(env, actions, max_steps=100):
    for k in range(1, max_steps + 1):
        obs, r, term, trunc, info = env.step(actions)
        if bool(term[0] | trunc[0]):
            return k, r, info
    raise AssertionError("episode did not end")


def test_goal_reached_single_robot(make_env):
    # distance 0.5 - 0.04894 k < 0.2  ->  k = 7
    env = make_env([(0.0, 0.0, 0.0)], [(0.5, 0.0)])
    k, r, info = _run(env, const_actions(env, FULL, STOP))
    assert k == 7
    ep = info["episode"]
    assert ep["outcome"].item() == SUCCESS and ep["category"].item() == 0
    assert ep["goal"].tolist() == [[0]] and ep["arrival_time_s"].item() == pytest.approx(1.4)
    # r = r_terminal + r_t; r_o = 0 with one robot
    assert r[0, 0].item() == pytest.approx(15 - 5 * 1.4 / 120, abs=1e-5)
    assert info["reward_terms"]["r_o"][0, 0].item() == 0.0


def test_parked_robot_stays_and_takes_no_actions(make_env):
    env = make_env([(0.0, 0.0, 0.0), (-1.0, -1.0, 0.0)], [(0.5, 0.0), (1.0, -1.5)])
    a = torch.tensor([[[FULL, STOP], [STOP, STOP]]])
    for _ in range(7):
        _, r, term, _, info = env.step(a)
    assert info["reached"][0].tolist() == [True, False] and not bool(term[0])
    parked_pose = env.poses[0, 0].clone()
    _, r, term, _, info = env.step(torch.tensor([[[FULL, 0], [STOP, STOP]]]))
    assert torch.equal(env.poses[0, 0], parked_pose)
    assert info["active"][0].tolist() == [False, True] and r[0, 0].item() == 0.0
    assert info["parked"][0].tolist() == [True, False]


def test_category_a_wall(make_env):
    # wall collision when the centre is within 1.1 R = 0.22 of x = 1.85: 1.5 + 0.04894 k > 1.63 -> k = 3
    env = make_env([(1.5, 0.0, 0.0)], [(-1.0, -1.0)])
    k, r, info = _run(env, const_actions(env, FULL, STOP))
    assert k == 3
    assert info["collision"][0, 0].item() == CAT_A and info["reward_terms"]["r_col"][0, 0].item() == -15
    assert info["episode"]["outcome"].item() == COLLISION and info["episode"]["category"].item() == CAT_A


def test_category_b_robot_on_goal(make_env):
    # robot 1 starts on goal 1 and parks at step 1; robot 0 closes 0.7 m to <= 2R = 0.4 at step 7
    env = make_env([(-0.2, 0.0, 0.0), (0.5, 0.0, 0.0)], [(-1.5, 1.5), (0.5, 0.0)])
    k, r, info = _run(env, torch.tensor([[[FULL, STOP], [STOP, STOP]]]))
    assert k == 7
    assert info["collision"][0].tolist() == [CAT_B, 0]
    assert info["episode"]["category"].item() == CAT_B
    assert info["episode"]["goal"].tolist() == [[-1, 1]]


def test_category_c_two_moving_robots(make_env):
    # head-on: 1.0 - 2 * 0.04894 k <= 0.4 -> k = 7; both robots collide
    env = make_env([(-0.5, 0.0, 0.0), (0.5, 0.0, torch.pi)], [(-1.5, 1.5), (1.5, -1.5)])
    k, r, info = _run(env, const_actions(env, FULL, STOP))
    assert k == 7
    assert info["collision"][0].tolist() == [CAT_C, CAT_C]
    assert info["reward_terms"]["r_col"][0].tolist() == [-15.0, -15.0]
    assert info["episode"]["category"].item() == CAT_C


def test_timeout_truncates_with_terminal_time_penalty(make_env):
    env = make_env([(0.0, 0.0, 0.0)], [(1.0, 1.0)], T_max=2.0)
    for k in range(1, 11):
        _, r, term, trunc, info = env.step(const_actions(env, STOP, STOP))
        if k == 9:
            assert info["reward_terms"]["r_t"][0, 0].item() == pytest.approx(-5 * 1.8 / 2.0)
            assert not bool(trunc[0])
    assert bool(trunc[0]) and not bool(term[0])
    assert info["reward_terms"]["r_t"][0, 0].item() == -15.0
    assert info["episode"]["outcome"].item() == TIMEOUT and info["episode"]["length"].item() == 10


def test_same_goal_claimed_once(make_env):
    # two robots reach the same goal in one step: the lower index takes it, the other collides (B)
    env = make_env([(-0.35, 0.0, 0.0), (0.35, 0.0, torch.pi)], [(0.0, 0.0), (1.5, 1.5)])
    k, r, info = _run(env, const_actions(env, FULL, STOP))
    ep = info["episode"]
    assert ep["goal"].tolist() == [[0, -1]] and ep["category"].item() == CAT_B


def test_auto_reset_returns_first_observation_of_new_episode(make_env):
    env = make_env([(1.5, 0.0, 0.0)], [(-1.0, -1.0)])
    k, r, info = _run(env, const_actions(env, FULL, STOP))
    assert env.t[0].item() == 0 and env.poses[0, 0].tolist() == pytest.approx([1.5, 0.0, 0.0])
    # the final observation shows the pre-reset pose: 3 steps of 0.04894 m toward the wall
    assert info["final_obs"]["o_aux"][0, 0, 0].item() == pytest.approx(0.6 / 120)
