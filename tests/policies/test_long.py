"""Long et al.'s network and Gaussian policy."""

import math

import pytest
import torch

from mrtanav.policies.io import load_policy, save_policy
from mrtanav.policies.long import LongActorCritic, LongPolicy, gaussian_entropy, gaussian_log_prob
from tests.tolerance import assert_paths_close


def obs(b=2, n=2, seed=0):
    g = torch.Generator().manual_seed(seed)
    return {"o_z": torch.rand(b, n, 3, 360, generator=g) - 0.5, "o_g": torch.rand(b, n, 2, generator=g),
            "o_v": torch.rand(b, n, 2, generator=g), "s_pose": torch.zeros(b, n, 3)}


def test_layers_and_parameter_count():
    net = LongActorCritic(360)
    # 360 beams -> 179 -> 90 positions x 32 channels = 2880 into FC 256 (Long: 4096 for 512 beams)
    assert net.actor["fc1"].in_features == 2880 and net.actor["fc2"].in_features == 260
    trunk = (3 * 32 * 5 + 32) + (32 * 32 * 3 + 32) + (2880 * 256 + 256) + (260 * 128 + 128)
    assert sum(p.numel() for p in net.parameters()) == 2 * trunk + (128 * 2 + 2) + (128 + 1) + 2


def test_gaussian_maths_matches_torch_distributions():
    mean = torch.tensor([[0.3, -0.2], [0.9, 0.5]])
    log_std = torch.tensor([-0.5, 0.1])
    a = torch.tensor([[0.1, 0.4], [1.3, -0.7]])
    ref = torch.distributions.Normal(mean, log_std.exp())
    assert_paths_close(gaussian_log_prob(a, mean, log_std), ref.log_prob(a).sum(-1), what="log-prob")
    assert_paths_close(gaussian_entropy(log_std, 2), ref.entropy().sum(-1), what="entropy")
    # hand value: entropy of N(0, 1) per dim is 0.5 log(2 pi e) = 1.4189
    assert gaussian_entropy(torch.zeros(2), 1).item() == pytest.approx(2 * 1.4189385, abs=1e-6)


def test_squashed_means_lie_in_the_box_linear_ones_are_clipped():
    o = obs()
    sq = LongPolicy.build(seed=1, squash=True)
    det = sq.act(o, deterministic=True)
    assert det.actions[..., 0].min() >= 0 and det.actions[..., 0].max() <= 1
    assert det.actions[..., 1].abs().max() <= 1
    assert torch.equal(det.to_env(), det.actions)
    lin = LongPolicy.build(seed=1)
    with torch.no_grad():
        lin.net.mean.bias.copy_(torch.tensor([1.5, -2.0]))  # means outside the box
    sent = lin.act(o, deterministic=True).to_env()
    assert torch.allclose(sent[..., 0], torch.ones(2, 2)) and torch.allclose(sent[..., 1], -torch.ones(2, 2))


def test_samples_clipped_for_the_env():
    pol = LongPolicy.build(seed=1)
    o = obs()
    with torch.no_grad():
        pol.net.log_std.fill_(1.0)  # wide: samples leave the box
    out = pol.act(o, deterministic=False)
    sent = out.to_env()
    assert (out.actions[..., 0] < 0).any() or (out.actions[..., 0] > 1).any()
    assert sent[..., 0].min() >= 0 and sent[..., 0].max() <= 1 and sent[..., 1].abs().max() <= 1
    # PPO scores the unclipped sample
    lp, ent, v = pol.evaluate({k: t.reshape(4, *t.shape[2:]) for k, t in o.items()}, out.actions.view(4, 2))
    assert_paths_close(lp, out.log_prob.view(4), what="log-prob")
    assert_paths_close(v, out.value.view(4), what="value")
    assert ent[0].item() == pytest.approx(2 * (1.0 + 0.5 * math.log(2 * math.pi * math.e)), abs=1e-5)


def test_sampling_is_seeded():
    a = LongPolicy.build(seed=3).act(obs(), deterministic=False).actions
    b = LongPolicy.build(seed=3).act(obs(), deterministic=False).actions
    assert torch.equal(a, b)


def test_save_load_round_trip(tmp_path):
    pol = LongPolicy.build(seed=5)
    save_policy(tmp_path / "long.safetensors", pol.net)
    back = load_policy(tmp_path / "long.safetensors")
    assert isinstance(back, LongPolicy) and back.n_goals_input == 1
    o = obs()
    assert torch.equal(back.act(o).actions, pol.act(o).actions)
