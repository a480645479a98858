"""Observation values for hand-placed poses (Sec. 4.1.1) and frame stacking."""

import math

import pytest
import torch

D = 3.5355


def test_observation_values_and_stack(make_env):
    env = make_env([(0.0, 0.0, math.pi / 2), (1.0, 1.5, 0.0)], [(1.0, 0.0), (-1.0, 1.0)])
    obs, _ = env.reset()
    assert obs["o_e"].shape == (1, 2, 5, 2, 2) and obs["o_o"].shape == (1, 2, 1, 5, 2, 2)
    assert obs["o_l"].shape == (1, 2, 5, 360) and obs["o_aux"].shape == (1, 2, 3)
    # frames before the episode are zeros; the newest is last
    assert torch.count_nonzero(obs["o_e"][0, :, :4]) == 0 and torch.count_nonzero(obs["o_l"][0, :, :4]) == 0
    e0 = obs["o_e"][0, 0, -1]  # robot 0 facing +y: goal 0 to its right, goal 1 ahead-left
    assert e0[0].tolist() == pytest.approx([1 / D, math.sqrt(2) / D], abs=1e-5)
    assert e0[1].tolist() == pytest.approx([-0.5, 0.25], abs=1e-5)
    e1 = obs["o_e"][0, 1, -1]  # robot 1 at (1, 1.5) facing +x
    assert e1[0].tolist() == pytest.approx([1.5 / D, math.hypot(2, 0.5) / D], abs=1e-5)
    assert e1[1].tolist() == pytest.approx([-0.5, math.atan2(-0.5, -2) / math.pi], abs=1e-5)
    # o_o of robot 0 is robot 1's own goal frame and vice versa
    assert torch.equal(obs["o_o"][0, 0, 0], obs["o_e"][0, 1])
    assert torch.equal(obs["o_o"][0, 1, 0], obs["o_e"][0, 0])
    # lidar / 3.5: robot 0's beam 0 looks at +y: wall 1.85 + 0.064 away
    assert obs["o_l"][0, 0, -1, 0].item() == pytest.approx(1.914 / 3.5, abs=1e-5)
    assert obs["o_aux"][0].tolist() == [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]

    old = obs["o_e"].clone()
    obs, _, _, _, _ = env.step(torch.tensor([[[8, 12], [8, 8]]]))
    assert torch.equal(obs["o_e"][0, :, 3], old[0, :, 4])  # stack shifted by one frame
    assert obs["o_aux"][0, 0].tolist() == pytest.approx([0.2 / 120, 0.0, 25 / 17 - 1], abs=1e-6)
    # observations handed out before are never modified by later steps
    before = {k: v.clone() for k, v in obs.items()}
    env.step(torch.tensor([[[16, 8], [16, 8]]]))
    assert all(torch.equal(before[k], obs[k]) for k in obs)


def test_observations_lie_in_the_declared_space(make_env):
    import mrtanav

    env = mrtanav.make_vec_env("paper", num_envs=2, seed=0)
    obs, _ = env.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(50):
        obs, *_ = env.step(torch.randint(0, 17, (2, 2, 2), generator=g))
    space = env.single_observation_space
    for b in range(2):
        for i in range(2):
            assert space.contains({k: v[b, i].numpy() for k, v in obs.items()})


def test_single_robot_has_empty_other_view():
    import mrtanav

    env = mrtanav.make_vec_env("random-1", num_envs=3, seed=0)
    obs, _ = env.reset()
    assert obs["o_o"].shape == (3, 1, 0, 5, 2, 1)
    _, r, _, _, info = env.step(torch.full((3, 1, 2), 8))
    assert torch.all(info["reward_terms"]["r_o"] == 0)


def test_parked_robot_frames_collapse_to_its_current_view(make_env):
    """Pins a deliberate deviation (docs/fidelity.md, "parking"): after a robot parks, the others
    keep seeing its goal frames computed from its (fixed) pose, so within q steps all q frames of
    it in their o_o are copies of its current view; the authors froze the frames from before."""
    from tests.conftest import idx_for

    env = make_env([(0.0, 0.0, 0.0), (-1.0, 1.2, 0.0)], [(0.35, 0.0), (-1.5, -1.2)], lidar_noise_std=0.0)
    go, spin = torch.tensor([[[16, idx_for(0.0)], [idx_for(0.0), 16]]]), torch.tensor([[[8, 8], [8, 16]]])
    obs = None
    for _ in range(10):  # robot 0 drives into its goal disc; robot 1 turns on the spot
        obs, _, _, _, info = env.step(go)
        if bool(info["reached"][0, 0]):
            break
    assert bool(info["reached"][0, 0]) and not bool(info["reached"][0, 1])
    approach = obs["o_o"][0, 1, 0].clone()  # robot 1's view of robot 0: (q, 2, G), newest last
    assert not torch.equal(approach[0], approach[-1])  # the frames still show the approach
    for _ in range(5):  # q = 5 more steps
        obs, _, _, _, info = env.step(spin)
    view = obs["o_o"][0, 1, 0]
    assert all(torch.equal(view[k], view[-1]) for k in range(5))
    d = math.hypot(env.sim.poses[0, 0, 0].item() - 0.35, env.sim.poses[0, 0, 1].item())
    assert view[-1, 0, 0].item() == pytest.approx(d / D, abs=1e-6) and d < 0.2
