"""Each reward term against hand-computed values (Eq. 5-13 with the authors' normalisation)."""

import math

import pytest
import torch

from mrtanav.env.config import RewardConfig
from mrtanav.env.reward import collision_reward, other_robot_reward, progress_reward, time_reward
from tests.conftest import idx_for

D = 3.5355


def test_progress_reward_toward_goal(make_env):
    # class 9: c = (2*9 + 1)/17 - 1 = 2/17 -> v = 0.0306 m/s -> 6.12 mm per step straight at the goal
    env = make_env([(0.0, 0.0, 0.0)], [(1.0, 0.0)])
    _, r, _, _, info = env.step(torch.tensor([[[9, 8]]]))
    dd = 0.26 * 2 / 17 * 0.2
    assert info["reward_terms"]["r_d"][0, 0].item() == pytest.approx(200 * dd / D / 0.2, rel=1e-4)
    assert r[0, 0].item() == pytest.approx(200 * dd / D / 0.2 - 5 * 0.2 / 120, rel=1e-4)


def test_progress_reward_sign_clip_and_terminal():
    cfg = RewardConfig()
    d_prev = torch.tensor([1.0, 1.0, 1.0])
    d = torch.tensor([1.01, 0.9, 0.9])  # away (penalised), fast approach (clipped), reached
    reached = torch.tensor([False, False, True])
    r = progress_reward(d, d_prev, reached, 0.2, cfg)
    assert r.tolist() == pytest.approx([-200 * 0.01 / D / 0.2, 10.0, 15.0], rel=1e-5)


def test_collision_reward():
    assert collision_reward(torch.tensor([True, False]), RewardConfig()).tolist() == [-15.0, 0.0]


def test_other_robot_reward(make_env):
    # robot 0 at (0.1, 0): nearest goal (1, 0); robot 1 at (0, 1) is sqrt(2) from it.
    # robot 1: both goals sqrt(2) away, ties go to goal 0; robot 0 is 0.9 from it.
    env = make_env([(0.1, 0.0, 0.0), (0.0, 1.0, 0.0)], [(1.0, 0.0), (-1.0, 0.0)])
    _, _, _, _, info = env.step(torch.full((1, 2, 2), 8))
    r_o = info["reward_terms"]["r_o"][0]
    assert r_o[0].item() == pytest.approx(3.5 * math.log10(math.sqrt(2) / D) + 3.409, abs=1e-4)
    assert r_o[1].item() == pytest.approx(3.5 * math.log10(0.9 / D) + 3.409, abs=1e-4)


def test_other_robot_reward_is_finite_at_zero_distance():
    poses = torch.tensor([[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]])
    goals = torch.tensor([[[1.0, 0.0], [-1.0, 0.0]]])
    dist = torch.tensor([[[1.0, 1.0], [0.0, 2.0]]])
    r = other_robot_reward(poses, goals, dist, RewardConfig())
    # robot 0's nearest goal (tie -> goal 0) has robot 1 on it: floored at 0.01 m
    assert r[0, 0].item() == pytest.approx(3.5 * math.log10(0.01 / D) + 3.409, abs=1e-4)
    assert torch.isfinite(r).all()


def test_other_robot_reward_cap():
    """r_o_max = 0 keeps only the penalty: 3.5 log10(sqrt(2)/D) + 3.409 = +2.02 -> 0; near: unchanged."""
    poses = torch.tensor([[[0.1, 0.0, 0.0], [0.0, 1.0, 0.0]], [[0.1, 0.0, 0.0], [0.95, 0.05, 0.0]]])
    goals = torch.tensor([[[1.0, 0.0], [-1.0, 0.0]]] * 2)
    dist = (goals.unsqueeze(1) - poses[:, :, None, :2]).norm(dim=-1)
    free = other_robot_reward(poses, goals, dist, RewardConfig())
    capped = other_robot_reward(poses, goals, dist, RewardConfig(r_o_max=0.0))
    assert free[0, 0].item() == pytest.approx(3.5 * math.log10(math.sqrt(2) / D) + 3.409, abs=1e-4)
    assert capped[0, 0].item() == 0.0
    near = 3.5 * math.log10(math.hypot(0.05, 0.05) / D) + 3.409  # robot 1 is 7 cm from robot 0's goal
    assert capped[1, 0].item() == pytest.approx(near, abs=1e-4) and near < 0
    assert (capped <= 0).all()


def test_time_reward():
    r = time_reward(torch.tensor([0.2, 60.0, 120.0]), 120.0, RewardConfig())
    assert r.tolist() == pytest.approx([-5 * 0.2 / 120, -2.5, -15.0])


def test_rewards_never_nan_under_random_play():
    import mrtanav

    env = mrtanav.make_vec_env("random-3", num_envs=16, seed=1)
    env.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(200):
        _, r, _, _, info = env.step(torch.randint(0, 17, (16, 3, 2), generator=g))
        assert torch.isfinite(r).all()


@pytest.mark.parametrize("progress_goal, sign", [("nearest", 1.0), ("nearest_free", -1.0)])
def test_progress_toward_the_nearest_free_goal(make_env, progress_goal, sign):
    """Robot 1 parks on goal 0 at once; robot 0 then drives toward goal 0. The paper's r_d pays that
    progress (goal 0 is the nearest); ``nearest_free`` measures progress toward goal 1, the nearest
    goal nobody holds, which robot 0 is leaving: r_d < 0. The step of the switch has no jump."""
    env = make_env([(0.0, 0.0, 0.0), (0.55, 0.0, math.pi)], [(0.5, 0.0), (-1.0, 0.0)],
                   reward_progress_goal=progress_goal)
    stay = idx_for(0.0)
    _, r1, _, _, info = env.step(torch.tensor([[[16, stay], [stay, stay]]]))
    assert bool(info["reached"][0, 1])
    d = 0.052  # v_max x dt: robot 0 moved this far along +x, toward goal 0 and away from goal 1
    want = sign * 200 * d / (3.5355 * 0.2)
    assert info["reward_terms"]["r_d"][0, 0].item() == pytest.approx(max(-10.0, min(10.0, want)), rel=1e-3)
    _, _, _, _, info = env.step(torch.tensor([[[16, stay], [stay, stay]]]))
    assert info["reward_terms"]["r_d"][0, 0].item() == pytest.approx(max(-10.0, min(10.0, want)), rel=1e-3)
