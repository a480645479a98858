"""The any-N network: permutation invariance, decentralization, one set of weights for any N and
G, the actor-only path, save / load."""

import pytest
import torch

from mrtanav import make_vec_env
from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.io import load_policy, save_policy
from mrtanav.policies.set_network import SetActorCritic, goal_features
from tests.tolerance import assert_paths_close


def _obs(scenario, envs=3, seed=0, steps=4, **overrides):
    """Observations after a few random steps (so the q frames differ)."""
    env = BatchedEnv(load_scenario(scenario, **overrides), envs, seed=seed)
    obs, _ = env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    for _ in range(steps):
        obs, *_ = env.step(torch.randint(0, 17, (envs, env.N, 2), generator=gen))
    return obs


def _trained_like(seed=0):
    """A network whose weights are not near their initial values (larger logits than at init)."""
    net = SetActorCritic(5, 360, 17, seed=seed)
    gen = torch.Generator().manual_seed(seed + 7)
    with torch.no_grad():
        for p in net.parameters():
            p.add_(0.05 * torch.randn(p.shape, generator=gen))
    return net


def test_goal_features_by_hand():
    frames = torch.zeros(1, 2, 2, 1)  # q = 2 frames, one goal
    frames[0, :, 0, 0] = torch.tensor([0.8, 0.5])  # distances (normalised), newest last
    frames[0, :, 1, 0] = torch.tensor([0.0, 0.5])  # headings / pi: newest = 90 degrees left
    f = goal_features(frames)[0, 0]
    want = torch.tensor([0.8, 0.5, 0.0, 0.5, 0.0, 1.0, float(torch.log(torch.tensor(0.55)))])
    assert torch.allclose(f, want, atol=1e-6)


@pytest.mark.parametrize("scenario", ["dense-4", "scale-8"])
def test_shuffling_goals_and_other_robots_permutes_nothing(scenario):
    net = _trained_like()
    f = flatten_obs(_obs(scenario))
    logits, value = net(f)
    gen = torch.Generator().manual_seed(1)
    g_perm = torch.randperm(f["o_e"].shape[-1], generator=gen)
    j_perm = torch.randperm(f["o_o"].shape[1], generator=gen)
    shuffled = {**f, "o_e": f["o_e"][..., g_perm], "o_o": f["o_o"][:, j_perm][..., g_perm]}
    logits2, value2 = net(shuffled)
    assert logits.abs().max() > 0.05  # the check is not vacuous
    assert_paths_close(logits, logits2, what="logits")  # the same sums in another order
    assert_paths_close(value, value2, what="value")
    # and the distribution does depend on which goal is where (not a constant function)
    moved = {**f, "o_e": f["o_e"].flip(-1)[..., :1].expand_as(f["o_e"]).contiguous()}
    assert not torch.allclose(net(moved)[0], logits, atol=1e-3)


def test_robot_i_depends_on_its_own_observation_only():
    """Perturbing everything robot j observes (its lidar, goal frames, time and previous action)
    leaves every other robot's logits exactly unchanged."""
    net = _trained_like()
    obs = _obs("dense-4", envs=2)
    base = SetPolicy(net).net.actor_logits(flatten_obs(obs)).view(2, 4, 2, 17)
    j = 2
    gen = torch.Generator().manual_seed(3)
    bad = {k: v.clone() for k, v in obs.items()}
    for k in ("o_l", "o_e", "o_aux"):
        bad[k][:, j] += torch.randn(bad[k][:, j].shape, generator=gen)
    out = net.actor_logits(flatten_obs(bad)).view(2, 4, 2, 17)
    others = [i for i in range(4) if i != j]
    assert torch.equal(out[:, others], base[:, others])
    assert not torch.equal(out[:, j], base[:, j])


@pytest.mark.parametrize("n, g", [(2, 2), (5, 5), (17, 17), (5, 8)])
def test_one_set_of_weights_runs_for_any_n_and_g(n, g):
    policy = SetPolicy.build_set(5, 360, 17, seed=0)
    env = make_vec_env("scale-16", 2, seed=0, n_robots=n, n_goals=g)
    obs, _ = env.reset(seed=0)
    assert obs["o_e"].shape[-1] == g and obs["o_o"].shape[2] == n - 1
    for _ in range(3):
        out = policy.act(obs, deterministic=False)
        assert out.actions.shape == (2, n, 2) and out.log_prob.shape == (2, n) and torch.isfinite(out.value).all()
        obs, *_ = env.step(out.actions)
    greedy = policy.act(obs, deterministic=True).actions
    logits, _ = policy.net(flatten_obs(obs))
    assert torch.equal(greedy, logits.argmax(-1).view(2, n, 2))  # actor-only path == full forward


def test_single_robot_has_no_other_robot_tokens():
    net = _trained_like()
    f = flatten_obs(_obs("scale-2", n_robots=1))
    assert f["o_o"].shape[1] == 0
    logits, value = net(f)
    assert torch.isfinite(logits).all() and torch.isfinite(value).all()


def test_save_load_round_trip(tmp_path):
    net = _trained_like(seed=4)
    save_policy(tmp_path / "p.safetensors", net)
    policy = load_policy(tmp_path / "p.safetensors")
    assert isinstance(policy, SetPolicy)
    f = flatten_obs(_obs("dense-3"))
    assert torch.equal(policy.net(f)[0], net(f)[0])


def test_pair_pooling_blocks_equal_the_concatenated_formula(monkeypatch):
    """u_jk = ReLU(W_u [x_jk, x_k] + b_u) pooled over j, computed as written (one concatenation,
    one product) equals the split, blocked form used in inference (several blocks, the last one
    partial) and the split, one-pass form used with autograd."""
    import torch.nn.functional as F  # noqa: N812

    net = _trained_like()
    f = flatten_obs(_obs("dense-6", envs=3))  # M = 18 robots, 5 others each
    x, y = goal_features(f["o_e"]), goal_features(f["o_o"])
    pair = torch.cat((y, x.unsqueeze(1).expand_as(y)), -1)
    u = F.relu(pair @ net.pair_fc_weight[0] + net.pair_fc_bias[0, 0])
    oracle = torch.cat((u.amax(1), u.mean(1)), -1)  # (M, G, 2d)
    monkeypatch.setattr(SetActorCritic, "PAIR_CHUNK", 4 * 5 * 6 * net.cfg.width)  # 4 robots a block: 5 blocks
    with torch.no_grad():
        blocked = net._pair_pool(x, y, slice(0, 1))[0]
    one_pass = net._pair_pool(x, y, slice(0, 1))[0]
    assert one_pass.requires_grad and not blocked.requires_grad
    assert_paths_close(blocked, oracle, what="blocked")
    assert_paths_close(one_pass, oracle, what="one pass")
    assert_paths_close(blocked, one_pass, what="blocked vs one pass")
