"""Fan et al.'s hybrid controller: switching rule, PID, safe policy."""

import math

import pytest
import torch

from mrtanav.env.tasks.navigation import NavigationVecEnv
from mrtanav.policies.fan import PID, RL, SAFE, FanConfig, FanPolicy, hybrid_mode, pid_actions
from mrtanav.policies.long import LongPolicy
from tests.conftest import fixed_scenario


def test_switches_at_the_configured_distances():
    cfg = FanConfig(r_safe=0.4, r_risk=1.0)
    d_min = torch.tensor([1.01, 0.99, 0.99, 0.41, 0.39, 0.39, 0.5])
    d_g = torch.tensor([3.0, 3.0, 0.99, 2.0, 2.0, 0.3, 0.5])
    # free (> r_risk): PID; near: RL; goal closer than the obstacle: PID; very near: SAFE;
    # very near but the goal is nearer still: PID; goal exactly as near as the obstacle: PID
    assert hybrid_mode(d_min, d_g, cfg).tolist() == [PID, RL, PID, RL, SAFE, PID, PID]
    cfg2 = FanConfig(r_safe=0.2, r_risk=0.6)
    assert hybrid_mode(torch.tensor([0.7, 0.5, 0.3, 0.19]), torch.tensor([2.0] * 4), cfg2).tolist() == \
        [PID, RL, RL, SAFE]


def test_config_refuses_r_safe_above_r_risk():
    with pytest.raises(ValueError, match="r_safe"):
        FanConfig(r_safe=1.0, r_risk=0.5)


def test_pid_hand_values():
    cfg = FanConfig(k_v=1.0, k_w=2.0, turn_in_place=math.pi / 3)
    o_g = torch.tensor([[2.0, 0.0], [0.1, 0.0], [1.0, 0.5], [1.0, -1.2]])
    a = pid_actions(o_g, cfg, v_scale=0.26, w_scale=1.8)
    assert a[0].tolist() == pytest.approx([1.0, 0.0])  # far, straight ahead: full speed
    assert a[1].tolist() == pytest.approx([0.1 / 0.26, 0.0], abs=1e-6)  # slows to k_v d near the goal
    assert a[2].tolist() == pytest.approx([math.cos(0.5), 1.0 / 1.8], abs=1e-6)  # v scaled by cos error
    assert a[3].tolist() == pytest.approx([0.0, -1.0], abs=1e-6)  # 1.2 rad > 60 deg: turn on the spot


def test_pid_drives_to_the_goal_in_free_space():
    scen = fixed_scenario([(-1.0, -1.0, 2.5), (1.5, 1.5, 0.0)], [(0.8, 0.6), (1.5, -1.5)])
    env = NavigationVecEnv(scen, 1, seed=0)
    obs, _ = env.reset()
    fan = FanPolicy(LongPolicy.build(seed=0), scen.observation.lidar_norm, scen.robot.v_scale,
                    scen.robot.w_scale, FanConfig(r_safe=0.0, r_risk=0.0))  # d_min > 0 always: PID only
    reached = False
    for _ in range(200):
        obs, r, term, trunc, info = env.step(fan.act(obs).to_env())
        assert (fan.last_mode == PID).all()
        if info["reached"][0, 0]:
            reached = True
            break
    assert reached, "PID did not reach a goal 2.4 m away in free space within 40 s"


def test_safe_policy_caps_speed_and_rl_is_long_unchanged():
    scen = fixed_scenario([(-1.0, -1.0, 0.0), (1.5, 1.5, 0.0)], [(0.8, 0.6), (1.5, -1.5)])
    env = NavigationVecEnv(scen, 1, seed=0)
    obs, _ = env.reset()
    long = LongPolicy.build(seed=0)
    with torch.no_grad():
        long.net.mean.bias.copy_(torch.tensor([5.0, 0.0]))  # Long alone would drive at ~full speed
    fan = FanPolicy(long, scen.observation.lidar_norm, 0.26, 1.8, FanConfig(r_safe=10.0, r_risk=10.0,
                                                                            safe_v_max=0.3))
    obs["o_g"][..., 0] = 20.0  # goal farther than everything: never PID
    out = fan.act(obs).actions
    assert (fan.last_mode == SAFE).all() and out[..., 0].max() <= 0.3 + 1e-6
    fan.cfg = FanConfig(r_safe=0.0, r_risk=10.0)
    out = fan.act(obs).actions
    assert (fan.last_mode == RL).all() and torch.equal(out, long.act(obs).to_env())
