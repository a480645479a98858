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
    before = env.state_dict()
    with pytest.raises(ValueError, match=match):
        env.step(bad)
    after = env.state_dict()
    assert set(before) == set(after)
    assert all(torch.equal(before[k], after[k]) for k in before)  # nothing changed, RNG included


def test_numpy_actions_accepted():
    """A numpy array acts exactly like the same torch tensor (same poses, reward and observation)."""
    a, b = (mrtanav.make_vec_env("paper", num_envs=1, seed=0) for _ in range(2))
    a.reset(), b.reset()
    acts = np.array([[[16, 4], [12, 9]]], dtype=np.int64)
    obs_a, r_a, *_ = a.step(acts)
    obs_b, r_b, *_ = b.step(torch.from_numpy(acts))
    assert torch.equal(a.poses, b.poses) and torch.equal(r_a, r_b)
    assert all(torch.equal(obs_a[k], obs_b[k]) for k in obs_a)
    assert a.sim.velocity[0, 0, 0].item() == pytest.approx(0.26 * 16 / 17, rel=1e-5)  # the indices were used
