"""Real-robot effects, each checked by hand: actuation latency, acceleration limits, lidar dropouts,
pose noise, and the <world>-realistic variants."""

import math

import pytest
import torch

from mrtanav.env.config import REALISTIC, load_scenario
from mrtanav.env.observation import goal_frame, goal_polar
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.eval.splits import check_validation, family_of
from mrtanav.sim.lidar import readings

STOP = 8  # class 8 of 17: c = (2 * 8 + 1) / 17 - 1 = 0


def _env(seed=0, num_envs=4, **overrides):
    return BatchedEnv(load_scenario("paper-test", **overrides), num_envs=num_envs, seed=seed)


def _actions(b, n, k, gen):
    return torch.randint(0, 17, (k, b, n, 2), generator=gen)


def test_latency_delays_the_command_by_exactly_one_period():
    late, now = _env(latency_steps=1), _env()
    late.reset(seed=1)
    now.reset(seed=1)
    acts = _actions(4, 2, 6, torch.Generator().manual_seed(0))
    stop = torch.full((4, 2, 2), STOP)
    now.step(stop)  # what the late robot runs in its first period: nothing issued yet
    late.step(acts[0])
    assert torch.equal(late.sim.poses, now.sim.poses)
    for k in range(1, 6):  # from then on, period k runs command k - 1
        now.step(acts[k - 1])
        late.step(acts[k])
        assert torch.equal(late.sim.poses, now.sim.poses), k


def test_latency_state_resumes_exactly():
    env = _env(latency_steps=2)
    env.reset(seed=3)
    acts = _actions(4, 2, 6, torch.Generator().manual_seed(1))
    for k in range(3):
        env.step(acts[k])
    state = env.state_dict()
    assert state["env.cmd_queue"].shape == (4, 2, 2, 2)
    twin = _env(latency_steps=2)
    twin.load_state_dict(state)
    for k in range(3, 6):
        env.step(acts[k])
        twin.step(acts[k])
    assert torch.equal(env.sim.poses, twin.sim.poses)
    assert "env.cmd_queue" not in _env().reset() and "env.cmd_queue" not in _started(_env()).state_dict()


def _started(env):
    env.reset(seed=0)
    return env


def test_acceleration_limits_cap_the_change_per_period():
    env = _env(lin_acc_max=0.5, ang_acc_max=2.0)  # dt 0.2 s: at most 0.1 m/s and 0.4 rad/s per period
    env.reset(seed=0)
    full = torch.full((4, 2, 2), 16)  # c = 33/17 - 1: v and w near their maxima
    v_cmd = ((2 * 16 + 1) / 17 - 1) * 0.26
    w_cmd = min(((2 * 16 + 1) / 17 - 1) * 1.8, 1.82)
    expect_v, expect_w = [0.1, 0.2, v_cmd], [0.4, 0.8, 1.2]
    for k in range(3):
        env.step(full)
        vel = env.sim.velocity[env.parked_goal < 0]
        assert torch.allclose(vel[:, 0], torch.tensor(min(expect_v[k], v_cmd)), atol=1e-6), k
        assert torch.allclose(vel[:, 1], torch.tensor(min(expect_w[k], w_cmd)), atol=1e-6), k


def test_dropout_rate_within_a_binomial_ci():
    p = 0.1
    env = _env(num_envs=64, lidar_dropout=p, lidar_noise_std=0.0)
    env.reset(seed=5)
    rmax = env.cfg.lidar.range_max
    exact = readings(env.sim.scan_hits(), torch.zeros(1), 0.0, env.cfg.lidar.range_min, rmax)
    got = env.sim.scan(env.generator)
    changed = got != exact
    assert torch.all(got[changed] == rmax)  # a lost reading reads range_max, nothing else changes
    real = exact < rmax
    n, k = int(real.sum()), int((changed & real).sum())
    half = 3.29 * math.sqrt(p * (1 - p) / n)  # 99.9% normal interval of a binomial rate
    assert n > 30_000 and abs(k / n - p) < half, (k / n, half)


def test_pose_noise_enters_the_observation_not_the_rules():
    sigma = 0.05
    noisy, clean = _env(num_envs=64, pose_noise_std=sigma), _env(num_envs=64)
    noisy.reset(seed=2)
    clean.reset(seed=2)
    acts = _actions(64, 2, 5, torch.Generator().manual_seed(2))
    errs = []
    for k in range(5):
        _, r_noisy, *_ = noisy.step(acts[k])
        _, r_clean, *_ = clean.step(acts[k])
        assert torch.equal(noisy.sim.poses, clean.sim.poses) and torch.equal(r_noisy, r_clean)  # true poses
        errs.append(noisy.obs_poses - noisy.sim.poses)
        d, h = goal_polar(noisy.obs_poses, noisy.schedule.goals)
        assert torch.equal(noisy.stacks["goal"][:, :, -1], goal_frame(d, h, noisy.cfg.observation))
    e = torch.cat(errs).reshape(-1, 3)
    assert e[:, :2].std().item() == pytest.approx(sigma, rel=0.08) and abs(e[:, :2].mean().item()) < 0.005
    assert e[:, 2].abs().max() < 1e-5  # yaw_noise_std 0 (up to the rounding of the angle wrap)


def test_realistic_variant_of_every_world():
    s = load_scenario("stage2-realistic")
    assert s.name == "stage2-realistic" and s.geometry.circles == load_scenario("stage2").geometry.circles
    assert (s.realism.latency_steps, s.realism.pose_noise_std, s.lidar.dropout) == (1, 0.02, 0.02)
    assert (s.robot.lin_acc_max, s.robot.ang_acc_max) == (REALISTIC["robot"]["lin_acc_max"], 3.2)
    plain = load_scenario("stage2")
    assert (plain.realism.latency_steps, plain.lidar.dropout, plain.robot.lin_acc_max) == (0, 0.0, None)
    assert family_of("stage2-realistic") == family_of("stage2") == "worlds"
    with pytest.raises(ValueError, match="test-only"):
        check_validation("stage2-realistic", 12345)
    with pytest.raises(ValueError, match="unknown scenario 'nope'"):
        load_scenario("nope-realistic")
