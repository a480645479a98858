"""ORCA with obstacles, by hand: the obstacle line of a cylinder and of a box, a mover as a
non-cooperative agent, and the baseline in the complex worlds."""

import pytest
import torch

from mrtanav.policies.orca import ORCAConfig, ORCAController
from tests.tolerance import assert_paths_close

CFG = ORCAConfig()
R_EFF = CFG.radius + CFG.D + CFG.margin  # 0.29 m
TAU = CFG.time_horizon_obst  # 0.6 s


def _ctrl():
    return ORCAController(CFG, 0.26, 1.82, 0.26, 1.8, 0.2)


def _viol(e, cand, circles=None, boxes=None, ve=None):
    e = torch.tensor([[e]], dtype=torch.float32)
    cand = torch.tensor([[cand]], dtype=torch.float32)
    ve = torch.zeros_like(e) if ve is None else torch.tensor([[ve]], dtype=torch.float32)
    c = None if circles is None else torch.tensor([circles], dtype=torch.float32)
    b = None if boxes is None else torch.tensor([boxes], dtype=torch.float32)
    return _ctrl().obstacle_violation(e, ve, cand, c, b)[0, 0]


def test_obstacle_line_of_a_cylinder_by_hand():
    # E at the origin, a cylinder r 0.2 at (0.5, 0): surface 0.3 m away, normal (-1, 0). Permitted:
    # 0.3 + 0.6 (v . n) >= 0.29, i.e. v_x <= 0.01 / 0.6; violation = (0.29 - 0.3) / 0.6 + v_x
    v = _viol([0.0, 0.0], [[0.1, 0.0], [0.0, 0.1], [-0.1, 0.0]], circles=[[0.5, 0.0, 0.2, 0.0, 0.0]])
    assert torch.allclose(v, torch.tensor([0.1 - 0.01 / 0.6, -0.01 / 0.6, -0.1 - 0.01 / 0.6]), atol=1e-6)


def test_obstacle_line_of_a_box_by_hand():
    # a box x in [0.4, 0.6], y in [-1, 1]: nearest point (0.4, 0.2) from E = (0, 0.2), normal (-1, 0)
    v = _viol([0.0, 0.2], [[0.2, 0.0], [0.2, 0.5]], boxes=[[0.5, 0.0, 0.1, 1.0]])
    expect = (R_EFF - 0.4) / TAU + 0.2  # sliding along the wall (v_y) costs nothing
    assert torch.allclose(v, torch.tensor([expect, expect]), atol=1e-6)
    # past the box's corner (0.4, 1.0): the nearest point is the corner, the normal points at E
    v = _viol([0.1, 1.4], [[0.3, -0.4]], boxes=[[0.5, 0.0, 0.1, 1.0]])
    n = torch.tensor([-0.3, 0.4]) / 0.5
    assert v.item() == pytest.approx((R_EFF - 0.5) / TAU - float(torch.tensor([0.3, -0.4]) @ n), abs=1e-6)


def test_empty_slots_constrain_nothing():
    v = _viol([0.0, 0.0], [[0.26, 0.0]], circles=[[0.3, 0.0, 0.0, 0.0, 0.0]], boxes=[[1e4, 1e4, 0.0, 0.0]])
    assert v.item() == float("-inf")


def test_a_mover_is_avoided_alone():
    # a mover 0.6 m ahead coming at 0.2 m/s: driving at it violates its half-plane, turning away does not
    v = _viol([0.0, 0.0], [[0.2, 0.0], [0.0, 0.2], [0.0, -0.2]], circles=[[0.6, 0.0, 0.12, -0.2, 0.0]])
    assert v[0] > 0 and min(v[1], v[2]) < v[0]


def test_orca_does_not_enter_an_obstacle():
    ctrl = _ctrl()
    pose = torch.tensor([[[0.0, 0.0, 0.0]]])
    goal = torch.tensor([[[2.0, 0.0]]])
    bounds = torch.tensor([[-3.0, 3.0, -3.0, 3.0]])
    circles = torch.tensor([[[0.55, 0.0, 0.2, 0.0, 0.0]]])  # straight ahead, 0.35 - D from E's surface
    out = ctrl(pose, torch.zeros(1, 1, 2), goal, torch.zeros(1, 1, dtype=torch.bool), bounds, circles, None)
    free = ctrl(pose, torch.zeros(1, 1, 2), goal, torch.zeros(1, 1, dtype=torch.bool), bounds)
    assert free[0, 0, 0] > 0.9 and out[0, 0, 0] * 0.26 <= 0.06 / TAU + 1e-3  # only what the line permits


def test_wavefront_distances_by_hand_and_the_detour_around_a_wall():
    from mrtanav.policies.planner import WavefrontPlanner, distance_fields
    from mrtanav.sim.config import ArenaConfig

    free = torch.ones(1, 3, 4, dtype=torch.bool)
    free[0, 1, 1] = False  # one blocked cell
    d = distance_fields(free, torch.tensor([[0, 0]]))[0]
    s2 = 2 ** 0.5
    assert d[0].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert d[1, 1] == float("inf") and d[1, 0] == 1.0 and d[2, 2].item() == pytest.approx(1 + 2 * s2 - s2 + 1)
    # a wall from y = -1.85 to 1.0 at x = 0 between a robot at (-1, -1) and its goal at (1, -1):
    # the shortest path goes up and over the wall's end, so the robot is sent up, not straight right
    plan = WavefrontPlanner(ArenaConfig(), margin=0.3)
    wall = torch.tensor([[[0.0, -0.425, 0.05, 1.425]]])
    dirs = plan.directions(torch.tensor([[[-1.0, -1.0]]]), torch.tensor([[[1.0, -1.0]]]), None, wall)
    assert dirs[0, 0, 1] > 0.7  # mostly +y
    open_dirs = WavefrontPlanner(ArenaConfig(), margin=0.3).directions(
        torch.tensor([[[-1.0, -1.0]]]), torch.tensor([[[1.0, -1.0]]]), None, torch.zeros(1, 0, 4))
    assert open_dirs[0, 0, 0] > 0.9  # no wall: toward the goal (to the centre of the next cell)


def test_box_lines_batched_equal_one_robot_at_a_time():
    # B = 2 worlds, N = 3 robots, 2 boxes, 4 candidates: each (world, robot) row must equal the
    # same computation done alone (a shape slip between N and the box count is caught here)
    g = torch.Generator().manual_seed(0)
    e = torch.rand(2, 3, 2, generator=g) * 2 - 1
    cand = torch.rand(2, 3, 4, 2, generator=g) * 0.4 - 0.2
    boxes = torch.tensor([[[0.5, 0.0, 0.1, 0.8], [-0.6, 0.5, 0.3, 0.1]],
                          [[0.0, -0.7, 0.4, 0.1], [1e4, 1e4, 0.0, 0.0]]])
    ctrl = _ctrl()
    batched = ctrl.obstacle_violation(e, torch.zeros_like(e), cand, None, boxes)
    for b in range(2):
        for i in range(3):
            one = ctrl.obstacle_violation(e[b:b + 1, i:i + 1], torch.zeros(1, 1, 2), cand[b:b + 1, i:i + 1],
                                          None, boxes[b:b + 1])
            assert_paths_close(batched[b, i], one[0, 0], what=f"world {b} robot {i}")
