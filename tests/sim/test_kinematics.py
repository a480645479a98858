import math

import pytest
import torch

from mrtanav.sim import GeometryConfig, LidarConfig, RobotConfig, Simulator, unicycle_step


def _sim(**robot):
    s = Simulator(1, 1, RobotConfig(**robot), LidarConfig(noise_std=0.0), GeometryConfig())
    s.reset_envs(torch.tensor([True]), torch.zeros(1, 1, 3))
    return s


def test_straight_line():
    s = _sim()
    s.step(torch.tensor([[0.2]]), torch.tensor([[0.0]]), 0.2)
    assert s.poses[0, 0].tolist() == pytest.approx([0.04, 0.0, 0.0], abs=1e-7)


def test_turn_in_place():
    s = _sim()
    s.step(torch.tensor([[0.0]]), torch.tensor([[1.5]]), 0.2)
    assert s.poses[0, 0].tolist() == pytest.approx([0.0, 0.0, 0.3], abs=1e-6)


def test_arc_is_exact_and_substeps_agree():
    # v = 0.2 m/s, w = 1 rad/s for 1 s from the origin: x = v/w sin(1), y = v/w (1 - cos(1))
    pose = unicycle_step(torch.zeros(3), torch.tensor(0.2), torch.tensor(1.0), 1.0)
    assert pose.tolist() == pytest.approx([0.2 * math.sin(1), 0.2 * (1 - math.cos(1)), 1.0], abs=1e-6)
    s = _sim(substeps=7)
    for _ in range(5):
        s.step(torch.tensor([[0.2]]), torch.tensor([[1.0]]), 0.2)
    assert s.poses[0, 0].tolist() == pytest.approx([0.2 * math.sin(1), 0.2 * (1 - math.cos(1)), 1.0], abs=1e-5)


def test_commands_are_clipped_to_waffle_limits():
    s = _sim()
    s.step(torch.tensor([[5.0]]), torch.tensor([[-9.0]]), 0.2)
    assert s.velocity[0, 0].tolist() == pytest.approx([0.26, -1.82])


def test_acceleration_limit_ramps_velocity():
    s = _sim(lin_acc_max=0.5, substeps=4)  # explicit: the default is 2
    s.step(torch.tensor([[0.26]]), torch.tensor([[0.0]]), 0.2)
    # 4 sub-steps of 0.05 s at 0.5 m/s^2: v = 0.025, 0.05, 0.075, 0.1 -> x = 0.05 * 0.25
    assert s.velocity[0, 0, 0].item() == pytest.approx(0.1)
    assert s.poses[0, 0, 0].item() == pytest.approx(0.0125, abs=1e-6)


def test_frozen_robots_do_not_move():
    s = _sim()
    s.step(torch.tensor([[0.2]]), torch.tensor([[1.0]]), 0.2, frozen=torch.tensor([[True]]))
    assert s.poses[0, 0].tolist() == [0.0, 0.0, 0.0]


def test_no_tunnelling_through_a_thin_wall_or_robot():
    # a 0.15 m thick wall at x = 1 and full speed toward it for 10 s: the robot stops at its body
    geo = GeometryConfig(boxes=[(1.0, 0.0, 0.075, 1.0)])
    s = Simulator(1, 1, RobotConfig(), LidarConfig(noise_std=0.0), geo)
    s.reset_envs(torch.tensor([True]), torch.zeros(1, 1, 3))
    for _ in range(50):
        s.step(torch.tensor([[0.26]]), torch.tensor([[0.0]]), 0.2)
    x = s.poses[0, 0, 0].item()
    assert 0.925 - 0.15 - 0.027 < x < 0.925 - 0.15 and s.velocity[0, 0, 0].item() == 0.0
    # two robots driving into each other stop with their discs touching, never passing
    s = Simulator(1, 2, RobotConfig(), LidarConfig(noise_std=0.0), GeometryConfig())
    s.reset_envs(torch.tensor([True]), torch.tensor([[[-0.5, 0.0, 0.0], [0.5, 0.0, math.pi]]]))
    for _ in range(50):
        s.step(torch.full((1, 2), 0.26), torch.zeros(1, 2), 0.2)
    gap = (s.poses[0, 1, 0] - s.poses[0, 0, 0]).item()
    assert 0.3 - 1e-6 <= gap < 0.3 + 0.053  # stops before a 2 x 0.026 m sub-step would overlap
