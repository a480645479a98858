"""ORCA half-planes (hand-computed cases) and the effective-centre controller in the env."""

import math

import pytest
import torch

from mrtanav.env.episode import SUCCESS
from mrtanav.env.tasks.navigation import NavigationVecEnv
from mrtanav.policies.orca import AssignmentORCAPolicy, ORCAConfig, ORCAController, det, orca_half_planes
from tests.conftest import fixed_scenario


def test_cutoff_circle_case():
    # j 4 m ahead, combined radius 1, tau 2: the truncated VO's cut-off circle is centred at (2, 0)
    # with radius 0.5; v_rel = (1, 0) lies before it: u = (1.5, 0) - (1, 0) = (0.5, 0)
    u, d = orca_half_planes(torch.tensor([4.0, 0.0]), torch.tensor([1.0, 0.0]), 1.0, 2.0, 0.2)
    assert u.tolist() == pytest.approx([0.5, 0.0]) and d.tolist() == pytest.approx([0.0, 1.0])
    point = torch.tensor([1.0, 0.0]) + 0.5 * u  # half the effort: speeds up to 1.25 m/s permitted
    assert det(d, point - torch.tensor([1.2, 0.0])) <= 0 < det(d, point - torch.tensor([1.3, 0.0]))


def test_leg_case():
    # j 2 m ahead, combined radius 1: legs at +-30 degrees; v_rel = (3, 0.5) is nearest the left leg
    v = torch.tensor([3.0, 0.5])
    u, d = orca_half_planes(torch.tensor([2.0, 0.0]), v, 1.0, 1.0, 0.2)
    assert d.tolist() == pytest.approx([math.cos(math.pi / 6), math.sin(math.pi / 6)], abs=1e-6)
    dist = abs(det(d, v).item())  # distance of v_rel from the leg line through the origin
    assert dist == pytest.approx(abs(math.cos(math.pi / 6) * 0.5 - math.sin(math.pi / 6) * 3.0), abs=1e-6)
    assert u.norm().item() == pytest.approx(dist, abs=1e-6) and (u * d).sum().item() == pytest.approx(0.0, abs=1e-6)
    # v_rel + u is the nearest point on the leg: it lies on the line through the origin along d
    assert det(d, v + u).item() == pytest.approx(0.0, abs=1e-6)
    assert (v + u).tolist() == pytest.approx([2.4665, 1.4240], abs=1e-3)  # (3 cos30 + 0.5 sin30) (cos30, sin30)


def test_overlap_uses_one_step():
    # discs overlap (0.5 m apart, radius 1): leave within dt
    u, _ = orca_half_planes(torch.tensor([0.5, 0.0]), torch.tensor([0.0, 0.0]), 1.0, 2.0, 0.2)
    # w = -p/dt = (-2.5, 0); u = (r/dt - |w|) unit(w) = (5 - 2.5) (-1, 0)
    assert u.tolist() == pytest.approx([-2.5, 0.0])


def _policy(scen, mode="index"):
    r = scen.robot
    return AssignmentORCAPolicy(mode, ORCAController(ORCAConfig(), r.v_max, r.w_max, r.v_scale, r.w_scale,
                                                     scen.task.dt))


def _run(scen, mode, steps=400):
    env = NavigationVecEnv(scen, 1, seed=0, assignment=mode)
    obs, _ = env.reset()
    pol = _policy(scen, mode)
    min_gap = float("inf")
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(pol.act(obs).to_env())
        if "done_envs" in info:
            return info["episode"], min_gap
        min_gap = min(min_gap, env.sim.robot_distances()[0, 0, 1].item())
    raise AssertionError("episode did not end")


def test_head_on_swap_is_collision_free():
    scen = fixed_scenario([(-1.2, 0.0, 0.0), (1.2, 0.0, math.pi)], [(1.2, 0.0), (-1.2, 0.0)])
    ep, gap = _run(scen, "index")
    assert ep["outcome"].item() == SUCCESS
    assert gap > 0.4  # never within 2R


def test_crossing_paths_collision_free():
    scen = fixed_scenario([(-1.2, -1.2, 0.785), (1.2, -1.2, 2.356)], [(1.2, 1.2), (-1.2, 1.2)])
    ep, gap = _run(scen, "index")
    assert ep["outcome"].item() == SUCCESS and gap > 0.4


def test_does_not_drive_into_a_wall_and_parked_robots_stand_still():
    scen = fixed_scenario([(1.57, 0.0, 0.0), (0.0, 1.0, 0.0)], [(-1.0, 0.0), (0.0, 1.0)])
    pol = _policy(scen)
    obs = {"s_pose": torch.tensor([[[1.57, 0.0, 0.0], [0.0, 1.0, 0.0]]]), "s_vel": torch.zeros(1, 2, 2),
           "s_goal": torch.tensor([[[1.8, 0.5], [0.0, 1.0]]]), "s_parked": torch.tensor([[0.0, 1.0]]),
           "s_bounds": torch.tensor([-1.85, 1.85, -1.85, 1.85]).expand(1, 2, 4)}
    a = pol.act(obs).actions
    # facing the wall 0.28 m away, goal beyond it: it may turn but must not move forward
    assert a[0, 0, 0].item() == pytest.approx(0.0, abs=1e-6)
    assert a[0, 1].abs().max().item() == 0.0


def test_far_robots_beyond_max_neighbors_change_nothing():
    """With more than max_neighbors other robots only the nearest constrain a robot; robots far away
    (here 20 m) constrain nothing anyway, so the commands equal those computed with all robots."""
    g = torch.Generator().manual_seed(0)
    near = (torch.rand(1, 4, 2, generator=g) * 2 - 1)  # 4 robots within 2 m of each other
    far = torch.stack((torch.full((8,), 20.0) + torch.arange(8.0), torch.full((8,), 20.0)), -1).unsqueeze(0)
    xy = torch.cat((near, far), 1)
    pose = torch.cat((xy, (torch.rand(1, 12, 1, generator=g) * 2 - 1) * math.pi), -1)
    vel = torch.cat((torch.full((1, 12, 1), 0.2), torch.zeros(1, 12, 1)), -1)
    goal = pose[..., :2] + torch.tensor([1.0, 0.5])
    parked = torch.zeros(1, 12, dtype=torch.bool)
    bounds = torch.tensor([[-40.0, 40.0, -40.0, 40.0]])
    common = dict(v_max=0.26, w_max=1.82, v_scale=0.26, w_scale=1.8, dt=0.2)
    everyone = ORCAController(ORCAConfig(max_neighbors=64), **common)(pose, vel, goal, parked, bounds)
    nearest = ORCAController(ORCAConfig(max_neighbors=3), **common)(pose, vel, goal, parked, bounds)
    assert torch.equal(everyone[:, :4], nearest[:, :4])
    alone = ORCAController(ORCAConfig(max_neighbors=1), **common)(pose, vel, goal, parked, bounds)
    assert not torch.equal(alone[:, :4], everyone[:, :4])  # dropping near robots does change commands
