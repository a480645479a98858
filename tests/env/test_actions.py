"""Eq. (3)-(4) mapping and refusal of bad actions (state untouched)."""

import numpy as np
import pytest
import torch

import mrtanav
from mrtanav.env import action_values


def test_eq3_eq4_mapping():
    c = action_values(torch.arange(17), 17)
    assert c[0].item() == pytest.approx(-16 / 17) and c[8].item() == 0.0 and c[16].item() == pytest.approx(16 / 17)
    assert torch.allclose(c[1:] - c[:-1], torch.full((16,), 2 / 17))


def test_action_scales(make_env):
    env = make_env([(0.0, 0.0, 0.0)], [(1.5, 1.5)], robot_v_scale=0.26, robot_w_scale=1.8)
    env.step(torch.tensor([[[16, 0]]]))
    assert env.sim.velocity[0, 0].tolist() == pytest.approx([0.26 * 16 / 17, -1.8 * 16 / 17], rel=1e-5)


@pytest.mark.parametrize("bad, match", [
    (torch.zeros(1, 2, 2, dtype=torch.long), r"shape \(2, 2, 2\)"),
    (torch.zeros(2, 2, 2), "integer class indices"),
    (torch.full((2, 2, 2), float("nan")), "integer class indices"),
    (torch.full((2, 2, 2), 17), r"\[0, 17\), got values in \[17, 17\]"),
    (torch.full((2, 2, 2), -1), r"got values in \[-1, -1\]"),
    ([[0, 1]], "integer tensor"),
])
def test_bad_actions_raise_and_leave_state(bad, match):
    env = mrtanav.make_vec_env("paper", num_envs=2, seed=0)
    env.reset()
    env.step(torch.full((2, 2, 2), 12))
    state = (env.poses, env.t.clone(), env.lidar_stack.clone(), env.generator.get_state())
    with pytest.raises(ValueError, match=match):
        env.step(bad)
    assert torch.equal(state[0], env.poses) and torch.equal(state[1], env.t)
    assert torch.equal(state[2], env.lidar_stack) and torch.equal(state[3], env.generator.get_state())


def test_numpy_actions_accepted():
    env = mrtanav.make_vec_env("paper", num_envs=1, seed=0)
    env.reset()
    env.step(np.full((1, 2, 2), 8, dtype=np.int64))
