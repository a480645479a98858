"""Navigation env (pre-assigned goals, continuous actions, Long et al.'s observation and reward)."""

import math

import pytest
import torch

from mrtanav.env.episode import SUCCESS
from mrtanav.env.tasks.navigation import NavigationRewardConfig, NavigationVecEnv, navigation_reward
from tests.conftest import fixed_scenario
from tests.tolerance import assert_paths_close


def make(starts, goals, assignment="index", **kw):
    env = NavigationVecEnv(fixed_scenario(starts, goals), 1, seed=0, assignment=assignment, **kw)
    obs, info = env.reset()
    return env, obs, info


def test_reward_hand_computed():
    cfg = NavigationRewardConfig()
    d_prev = torch.tensor([[1.0, 1.0, 1.0, 1.0]])
    d = torch.tensor([[0.9, 0.15, 1.02, 0.95]])
    reached = torch.tensor([[False, True, False, False]])
    collided = torch.tensor([[False, False, True, False]])
    w = torch.tensor([[0.5, 0.0, 0.0, -1.0]])
    r = navigation_reward(d, d_prev, reached, collided, w, cfg)
    # 2.5 * 0.1; arrival 15; 2.5 * -0.02 - 15; 2.5 * 0.05 - 0.1 * 1.0 (|w| 1.0 > 0.7)
    assert r.tolist()[0] == pytest.approx([0.25, 15.0, -0.05 - 15.0, 0.125 - 0.1], abs=1e-6)


def test_assignment_modes_pick_the_expected_goals():
    starts = [(-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)]
    goals = [(1.2, 0.5), (-1.2, 0.5)]  # index pairing crosses the arena, the optimum does not
    _, _, info = make(starts, goals, "index")
    assert info["assigned"].tolist() == [[0, 1]]
    _, _, info = make(starts, goals, "hungarian")
    assert info["assigned"].tolist() == [[1, 0]]
    _, _, info = make(starts, goals, "minmax")
    assert info["assigned"].tolist() == [[1, 0]]


def test_observation_polar_goal_velocity_and_frames():
    env, obs, _ = make([(0.0, 0.0, math.pi / 2), (-1.5, -1.5, 0.0)], [(1.0, 1.0), (-1.5, 1.5)])
    # robot 0 faces +y; its goal (1, 1) is at distance sqrt 2, 45 degrees to the right
    assert obs["o_g"][0, 0].tolist() == pytest.approx([math.sqrt(2), -math.pi / 4], abs=1e-5)
    assert obs["o_g"][0, 1].tolist() == pytest.approx([3.0, math.pi / 2], abs=1e-5)
    assert obs["o_v"].abs().max() == 0
    # a new episode repeats its first scan in all three frames (Long et al.'s code)
    assert obs["o_z"].shape == (1, 2, 3, 360)
    assert torch.equal(obs["o_z"][0, :, 0], obs["o_z"][0, :, 2])
    assert obs["o_z"].min() >= -0.5 and obs["o_z"].max() <= 0.5
    first = obs["o_z"][0, :, 2].clone()
    obs, *_ = env.step(torch.tensor([[[1.0, 0.5], [0.5, -1.0]]]))
    assert obs["o_v"][0].flatten().tolist() == pytest.approx([0.26, 0.9, 0.13, -1.8], abs=1e-6)
    assert torch.equal(obs["o_z"][0, :, 1], first) and torch.equal(obs["o_z"][0, :, 0], first)
    assert not torch.equal(obs["o_z"][0, :, 2], first)
    assert obs["s_goal"][0].flatten().tolist() == pytest.approx([1.0, 1.0, -1.5, 1.5])


def test_robot_parks_only_on_its_assigned_goal():
    # robot 0 drives straight over goal 1 (assigned to robot 1) on its way to goal 0
    env, obs, _ = make([(-1.0, 0.0, 0.0), (0.0, -1.5, 0.0)], [(1.0, 0.0), (0.0, 0.0)])
    drive = torch.tensor([[[1.0, 0.0], [0.0, 0.0]]])
    for _ in range(25):  # 25 x 0.052 m = 1.3 m: from x = -1 to x = 0.3, right across goal 1's disc
        obs, r, term, trunc, info = env.step(drive)
        assert not info["reached"][0, 0], "robot 0 parked on a goal that is not its own"
    assert obs["s_pose"][0, 0, 0].item() == pytest.approx(0.3, abs=1e-3)  # past the disc x in [-0.2, 0.2]
    for _ in range(40):
        obs, r, term, trunc, info = env.step(drive)
        if info["reached"][0, 0]:
            break
    assert info["reached"][0, 0] and info["goal"][0, 0] == 0
    assert r[0, 0].item() == pytest.approx(15.0)


def test_episode_return_is_long_reward_and_success_ends():
    env, obs, _ = make([(-1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], [(-0.5, 0.0), (1.5, 1.0)])
    total = torch.zeros(2)
    for _ in range(30):
        obs, r, term, trunc, info = env.step(torch.tensor([[[1.0, 0.0], [1.0, 0.0]]]))
        total += r[0]
        if "done_envs" in info:
            break
    ep = info["episode"]
    assert ep["outcome"].item() == SUCCESS
    assert_paths_close(ep["return"][0], total, what="episode return vs summed rewards")
    # progress 2.5 x (0.5 - 0.2-ish remaining) + 15: between 15.5 and 16.25
    assert 15.5 < total[0].item() < 16.3


@pytest.mark.parametrize("bad, match", [
    (torch.zeros(1, 2, 2, dtype=torch.long), "float"),
    (torch.full((1, 2, 2), float("nan")), "finite"),
    (torch.full((1, 2, 2), 1.5), r"\[-1, 1\]"),
    (torch.zeros(1, 3, 2), "shape"),
])
def test_bad_continuous_actions_refused_without_state_change(bad, match):
    env, obs, _ = make([(-1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], [(-0.5, 0.0), (1.5, 1.0)])
    before = env.state_dict()
    with pytest.raises(ValueError, match=match):
        env.step(bad)
    after = env.state_dict()
    assert all(torch.equal(before[k], after[k]) for k in before)


def test_state_dict_round_trip_continues_identically():
    scen = fixed_scenario([(-1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], [(1.0, 0.0), (-1.0, 1.0)])
    a = NavigationVecEnv(scen, 3, seed=4, assignment="hungarian")
    a.reset(seed=4)
    act = torch.tensor([[0.7, 0.3], [0.5, -0.2]]).expand(3, 2, 2)
    for _ in range(5):
        a.step(act)
    b = NavigationVecEnv(scen, 3, seed=99, assignment="hungarian")
    b.load_state_dict(a.state_dict())
    for _ in range(5):
        oa, ra, *_ = a.step(act)
        ob, rb, *_ = b.step(act)
        assert torch.equal(ra, rb) and all(torch.equal(oa[k], ob[k]) for k in oa)


def test_bad_arguments_refused():
    scen = fixed_scenario([(-1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], [(1.0, 0.0), (-1.0, 1.0)])
    with pytest.raises(ValueError, match="assignment"):
        NavigationVecEnv(scen, 1, assignment="auction")
    with pytest.raises(ValueError, match="frames"):
        NavigationVecEnv(scen, 1, frames=9)


def test_final_observation_is_a_navigation_observation_of_the_last_state():
    scen = fixed_scenario([(-1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], [(0.5, 0.0), (1.5, -1.0)], T_max=2.0)
    env = NavigationVecEnv(scen, 2, seed=0)
    obs, _ = env.reset()
    for _ in range(10):  # T_max = 2 s = 10 steps: a time-out
        obs, r, term, trunc, info = env.step(torch.tensor([[0.5, 0.3], [0.0, 0.0]]).expand(2, 2, 2))
    assert trunc.all() and sorted(info["final_obs"]) == sorted(obs)
    fin = info["final_obs"]
    assert torch.equal(fin["s_pose"], info["final_poses"])
    # robot 1 never moved: its goal (1.5, -1) stays at distance hypot(0.5, 2) from (1, 1)
    assert fin["o_g"][0, 1, 0].item() == pytest.approx(math.hypot(0.5, 2.0), abs=1e-5)
    assert fin["o_v"][0, 0].tolist() == pytest.approx([0.13, 0.54], abs=1e-6)
    assert not torch.equal(fin["s_pose"], obs["s_pose"])  # obs is already the next episode's start


def test_public_constructor():
    import mrtanav

    env = mrtanav.make_nav_env("paper-test", num_envs=3, seed=0, assignment="minmax", lidar_noise_std=0.0)
    obs, info = env.reset()
    assert obs["o_z"].shape == (3, 2, 3, 360) and env.task.assignment == "minmax"
    assert info["assigned"].sort(-1).values.tolist() == [[0, 1]] * 3  # a permutation per world
