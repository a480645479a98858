"""The paper's networks: layer arithmetic, parameter counts, initialisation, Eq. 3-4 end to end."""

import math

import pytest
import torch
import torch.nn.functional as F  # noqa: N812

from mrtanav.env.tasks.mrta import action_values
from mrtanav.policies import ActorCriticPolicy, NetworkConfig, PaperActorCritic
from tests.conftest import fixed_scenario
from tests.tolerance import assert_paths_close


def _obs(m, n=2, q=5, beams=360, seed=0):
    g = torch.Generator().manual_seed(seed)
    return {"o_l": torch.rand(m, q, beams, generator=g), "o_o": torch.rand(m, n - 1, q, 2, n, generator=g),
            "o_e": torch.rand(m, q, 2, n, generator=g), "o_aux": torch.rand(m, 3, generator=g)}


def _reference_trunk(net, obs, i):
    """The same layers written with nn.functional.conv1d / plain matmuls (Fig. 1-2)."""
    m, q = obs["o_l"].shape[:2]
    w1 = net.conv1_weight[i].T.reshape(32, 5, q).permute(0, 2, 1)  # (out, in, k)
    h = F.relu(F.conv1d(obs["o_l"], w1, net.conv1_bias[i, 0], stride=2))
    w2 = net.conv2_weight[i].T.reshape(32, 3, 32).permute(0, 2, 1)
    h = F.relu(F.conv1d(h, w2, net.conv2_bias[i, 0], stride=2))
    h = F.relu(h.transpose(1, 2).reshape(m, -1) @ net.laser_fc_weight[i] + net.laser_fc_bias[i, 0])
    n_other = obs["o_o"].shape[1]
    o = F.relu(obs["o_o"].reshape(m, n_other, -1) @ net.other_fc_weight[i] + net.other_fc_bias[i, 0])
    x = torch.cat((h, o.reshape(m, -1), obs["o_e"].reshape(m, -1), obs["o_aux"]), 1)
    return F.relu(x @ net.trunk_fc_weight[i] + net.trunk_fc_bias[i, 0])


@pytest.mark.parametrize("n,beams", [(2, 360), (3, 360), (2, 41)])
def test_trunk_equals_conv1d_reference(n, beams):
    net = PaperActorCritic(n, 5, beams, 17, seed=3)
    with torch.no_grad():  # non-zero biases so that they are checked too
        for p in net.parameters():
            p.add_(0.01 * torch.randn(p.shape, generator=torch.Generator().manual_seed(p.numel())))
    obs = _obs(4, n=n, beams=beams)
    h = net.trunk(obs)
    for i in range(2):
        assert_paths_close(h[i], _reference_trunk(net, obs, i), what=f"trunk {i}")
    logits, value = net(obs)
    assert_paths_close(logits, (h[0] @ net.policy_head_weight + net.policy_head_bias).view(4, 2, 17), what="logits")
    assert_paths_close(value, (h[1] @ net.value_head_weight + net.value_head_bias).squeeze(-1), what="value")


def test_parameter_counts_match_the_authors_network():
    """docs/authors-code.md 7.4: with the code's laser layer of 256 each trunk has 805,632 weights,
    the actor 814,370 and the critic 805,889."""
    net = PaperActorCritic(2, 5, 360, 17, NetworkConfig(laser_width=256))
    total = sum(p.numel() for p in net.parameters())
    assert total == 814_370 + 805_889
    heads = net.policy_head_weight.numel() + net.policy_head_bias.numel()
    assert heads == 256 * 34 + 34
    # the paper's 128-wide laser layer: per trunk 832 + 3,104 + 360,576 + 672 + 47,104 = 412,288
    assert sum(p.numel() for p in PaperActorCritic(2, 5, 360, 17).parameters()) == 2 * 412_288 + 8_738 + 257


def test_orthogonal_initialisation_gains():
    net = PaperActorCritic(2, 5, 360, 17, seed=0)
    for name in ("conv1", "conv2", "laser_fc", "other_fc", "trunk_fc"):
        w = getattr(net, f"{name}_weight")
        for i in range(2):
            m = w[i].T.double()  # (out, in)
            gram = m @ m.T if m.shape[0] <= m.shape[1] else m.T @ m
            torch.testing.assert_close(gram, 2.0 * torch.eye(gram.shape[0], dtype=torch.float64), atol=1e-5, rtol=0)
        assert torch.count_nonzero(getattr(net, f"{name}_bias")) == 0
        assert not torch.equal(w[0], w[1]), "policy and value networks must have separate weights"
    head = net.policy_head_weight.double()
    for k in range(2):  # each head: orthonormal rows scaled by 0.01
        rows = head[:, 17 * k:17 * (k + 1)].T
        torch.testing.assert_close(rows @ rows.T, 1e-4 * torch.eye(17, dtype=torch.float64), atol=1e-9, rtol=0)
    assert abs(net.value_head_weight.norm().item() - 1.0) < 1e-6


def test_flops_per_sample():
    net = PaperActorCritic(2, 5, 360, 17)
    per_trunk = 178 * 25 * 32 + 88 * 96 * 32 + 2816 * 128 + 20 * 32 + 183 * 256
    fwd = 2 * per_trunk + 256 * 35
    assert net.flops_per_sample(backward=False) == 2 * fwd
    assert net.flops_per_sample() == 2 * (3 * fwd - 2 * 178 * 25 * 32)


def test_sampling_log_prob_entropy_and_argmax():
    policy = ActorCriticPolicy.build(2, 5, 360, 17, seed=0)
    net = policy.net
    with torch.no_grad():  # uniform heads: every joint action has probability 1/K^2
        net.policy_head_weight.zero_()
        net.policy_head_bias.zero_()
    obs = {k: v.view(2, 2, *v.shape[1:]) for k, v in _obs(4).items()}
    out = policy.act(obs, deterministic=False)
    torch.testing.assert_close(out.log_prob, torch.full((2, 2), -2 * math.log(17)))
    torch.testing.assert_close(out.entropy, torch.full((2, 2), 2 * math.log(17)))
    policy.generator.manual_seed(5)
    a1 = policy.act(obs, deterministic=False).actions
    policy.generator.manual_seed(5)
    assert torch.equal(a1, policy.act(obs, deterministic=False).actions)
    with torch.no_grad():
        net.policy_head_bias[12] = 5.0  # linear head -> class 12
        net.policy_head_bias[17 + 3] = 5.0  # angular head -> class 3
    assert policy.act(obs, deterministic=True).actions.eq(torch.tensor([12, 3])).all()


def test_eq_3_4_through_the_policy_and_env():
    """argmax class 12 / 3 -> c = 25/17 - 1 = 0.470588, 7/17 - 1 = -0.588235 (Eq. 3-4) -> v = 0.26 c,
    w = 1.8 c; the robot's pose after one 0.2 s step follows the exact arc."""
    from mrtanav.env import MRTAVecEnv

    env = MRTAVecEnv(fixed_scenario([(0.0, 0.0, 0.0)], [(1.5, 1.5)]), num_envs=1, seed=0)
    obs, _ = env.reset()
    policy = ActorCriticPolicy.build(1, 5, 360, 17, seed=0)
    with torch.no_grad():
        policy.net.policy_head_weight.zero_()
        policy.net.policy_head_bias.zero_()
        policy.net.policy_head_bias[12] = 9.0
        policy.net.policy_head_bias[17 + 3] = 9.0
    a = policy.act(obs).actions
    assert a.tolist() == [[[12, 3]]]
    c = action_values(a, 17)
    torch.testing.assert_close(c, torch.tensor([[[25 / 17 - 1, 7 / 17 - 1]]]))
    env.step(a)
    v, w = 0.26 * (25 / 17 - 1), 1.8 * (7 / 17 - 1)
    th = w * 0.2
    expect = torch.tensor([v / w * math.sin(th), v / w * (1 - math.cos(th)), th])
    torch.testing.assert_close(env.poses[0, 0], expect, atol=1e-5, rtol=0)
