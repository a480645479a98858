"""The fast any-N network (issue 35): the sampling path draws from the training forward's
distribution, the local observation, permutation invariance, decentralization, save / load."""

import pytest
import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.fast_network import FastActorCritic, FastNetworkConfig, assignment_share, local_view, share_prior
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.io import load_policy, save_policy
from tests.tolerance import assert_paths_close

SHARE_ULPS = round(1 / 1e-3)  # shares at tau = 1e-3 from two orders of the same sums (see below)


def _obs(scenario, envs=3, seed=0, steps=4):
    """Observations after a few random steps (so the frames differ)."""
    env = BatchedEnv(load_scenario(scenario), envs, seed=seed)
    obs, _ = env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    for _ in range(steps):
        obs, *_ = env.step(torch.randint(0, 17, (envs, env.N, 2), generator=gen))
    return obs


def _trained_like(cfg=None, seed=0):
    """Weights away from their initial values (logits of a few units)."""
    net = FastActorCritic(5, 360, 17, cfg, seed=seed)
    gen = torch.Generator().manual_seed(seed + 7)
    with torch.no_grad():
        for p in net.parameters():
            p.add_(0.2 * torch.randn(p.shape, generator=gen))
    return net


def test_sampling_path_draws_from_the_training_distribution():
    """Seeded chi-square test per head: counts of 20,000 draws of the rollout path against the
    probabilities of the training forward (with autograd); and the stored log-probabilities equal
    the training forward's exactly enough to be PPO's theta_old."""
    net = _trained_like()
    policy = FastPolicy(net, torch.Generator().manual_seed(3))
    one = {k: v[:1, :1] for k, v in _obs("paper").items()}
    draws = 20_000
    many = {k: v.expand(draws, *v.shape[1:]).contiguous() for k, v in one.items()}
    out = policy.act(many, deterministic=False)
    log_prob, _, value = policy.evaluate(flatten_obs(many), out.actions.view(-1, 2).clone())
    assert_paths_close(out.log_prob.flatten(), log_prob.detach(), what="log pi")
    assert_paths_close(out.value.flatten(), value.detach(), what="value")
    probs = torch.softmax(net(flatten_obs(one))[0], -1)[0].detach().double()  # (2, K)
    assert probs.max() > 0.2  # not a uniform (vacuous) distribution
    for head in range(2):
        counts = torch.bincount(out.actions.view(-1, 2)[:, head], minlength=17).double()
        expected = probs[head] * draws
        keep = expected >= 5  # the usual validity rule; rare classes pooled into one cell
        obs_c = torch.cat((counts[keep], counts[~keep].sum().view(1)))
        exp_c = torch.cat((expected[keep], expected[~keep].sum().view(1)))
        if exp_c[-1] < 5:
            obs_c, exp_c = obs_c[:-1], exp_c[:-1]
        chi2 = float(((obs_c - exp_c) ** 2 / exp_c).sum())
        dof = obs_c.numel() - 1
        assert chi2 < dof + 6 * (2 * dof) ** 0.5, (head, chi2, dof)  # ~p < 1e-6 under the null


def test_greedy_is_the_argmax_of_the_training_forward():
    net = _trained_like()
    obs = _obs("dense-4")
    logits = net(flatten_obs(obs))[0].detach()
    acts = FastPolicy(net).act(obs).actions.view(-1, 2)
    margin = logits.topk(2, -1).values.diff(dim=-1).abs().squeeze(-1)
    clear = margin > 1e-4
    assert clear.any() and torch.equal(acts[clear], logits.argmax(-1)[clear])


def test_local_view_covering_every_goal_and_robot_is_the_full_observation():
    f = flatten_obs(_obs("scale-8"))
    g, n1 = f["o_e"].shape[-1], f["o_o"].shape[1]
    for kg, kr in ((0, 0), (g, n1), (g + 3, n1 + 5)):
        o_e, o_o, _ = local_view(f["o_e"], f["o_o"], kg, kr)
        assert o_e is f["o_e"] and o_o is f["o_o"]
    full = _trained_like()
    cover = _trained_like(FastNetworkConfig(k_goals=g, k_robots=n1))
    assert torch.equal(full(f)[0], cover(f)[0]) and torch.equal(full(f)[1], cover(f)[1])


def test_local_view_keeps_the_nearest_goals_and_robots():
    f = flatten_obs(_obs("scale-8"))
    o_e, o_o, _ = local_view(f["o_e"], f["o_o"], 3, 2)
    d = f["o_e"][:, -1, 0, :]
    assert torch.allclose(o_e[:, -1, 0, :], d.sort(-1).values[:, :3])
    lb = (f["o_o"][:, :, -1, 0, :] - d.unsqueeze(1)).abs().amax(-1)  # (M, N-1) lower bounds
    nearest = lb.argsort(-1)[:, :2]
    for m in range(f["o_e"].shape[0]):
        goals = d[m].argsort()[:3]
        want = f["o_o"][m][nearest[m]][..., goals]
        assert torch.equal(o_o[m], want)


def test_free_first_reads_the_nearest_goals_no_other_robot_holds():
    """By hand: 6 goals at robot i's distances 0.1 .. 0.6, goals 0 and 1 held by other robot 2 (which
    is the farthest by the lower bound, so k_robots = 1 drops it: occupancy is read before that)."""
    g, n1, f = 6, 3, 2
    o_e = torch.zeros(1, f, 2, g)
    o_e[:, :, 0] = torch.tensor([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    o_o = torch.ones(1, n1, f, 2, g)  # other robots 1 (normalised) from every goal
    o_o[:, 0, :, 0] = o_e[:, :, 0] + 0.05  # robot 0 is near robot i (lower bound 0.05)
    o_o[:, 2, :, 0] = torch.tensor([0.01, 0.02, 3.0, 3.0, 3.0, 3.0])  # robot 2 is parked on goal 0, near 1
    near_e, _, _ = local_view(o_e, o_o, 3, 1)
    free_e, free_o, _ = local_view(o_e, o_o, 3, 1, free_first=True)
    assert near_e[0, -1, 0].tolist() == pytest.approx([0.1, 0.2, 0.3])
    assert free_e[0, -1, 0].tolist() == pytest.approx([0.3, 0.4, 0.5])
    assert free_o.shape == (1, 1, f, 2, 3) and free_o[0, 0, -1, 0].tolist() == pytest.approx([0.35, 0.45, 0.55])
    # fewer free goals than k: the held ones fill the view, nearest first
    o_o[:, 2, :, 0] = torch.tensor([0.01, 0.02, 0.0, 0.01, 3.0, 3.0])
    free_e, _, _ = local_view(o_e, o_o, 3, 1, free_first=True)
    assert free_e[0, -1, 0].tolist() == pytest.approx([0.5, 0.6, 0.1])
    # k covering every goal: the full observation, whatever the rank
    full_e, _, _ = local_view(o_e, o_o, g, 0, free_first=True)
    assert full_e is o_e


@pytest.mark.parametrize("scenario", ["dense-4", "scale-8"])
def test_shuffling_goals_and_other_robots_changes_nothing(scenario):
    for cfg in (None, FastNetworkConfig(k_goals=3, k_robots=2),
                FastNetworkConfig(k_goals=3, k_robots=2, goal_rank="free_first"),
                FastNetworkConfig(k_goals=3, k_robots=2, goal_rank="free_first", assign="sinkhorn", assign_attend=1.0),
                FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0, assign_view="local")):
        net = _trained_like(cfg)
        f = flatten_obs(_obs(scenario))
        logits, value = net(f)
        gen = torch.Generator().manual_seed(1)
        g_perm = torch.randperm(f["o_e"].shape[-1], generator=gen)
        j_perm = torch.randperm(f["o_o"].shape[1], generator=gen)
        shuffled = {**f, "o_e": f["o_e"][..., g_perm], "o_o": f["o_o"][:, j_perm][..., g_perm]}
        logits2, value2 = net(shuffled)
        assert logits.abs().max() > 0.05
        assert_paths_close(logits, logits2, what="logits")
        assert_paths_close(value, value2, what="value")


def test_decentralized_each_robot_reads_its_own_observation_only():
    net = _trained_like()
    f = flatten_obs(_obs("dense-4", envs=2))
    base = net(f)[0]
    other = {k: v.clone() for k, v in f.items()}
    for v in other.values():
        v[1:] = v[1:].flip(0) + 0.3  # every robot but robot 0 sees something else
    assert_paths_close(base[0], net(other)[0][0], what="robot 0's logits")
    alone = net({k: v[:1] for k, v in f.items()})[0]
    assert_paths_close(base[:1], alone, what="robot 0 alone")


def test_any_team_size_one_network_and_save_load(tmp_path):
    net = _trained_like(FastNetworkConfig(sectors=60, frames=3, k_goals=4))
    for scenario in ("scale-2", "dense-6"):
        logits, value = net(flatten_obs(_obs(scenario, envs=1, steps=1)))
        assert logits.shape[1:] == (2, 17) and torch.isfinite(value).all()
    single = {k: v[:, :1] for k, v in _obs("paper", envs=1, steps=1).items()}
    single["o_o"] = single["o_o"][:, :, :0]  # N = 1: no other robots
    assert torch.isfinite(net(flatten_obs(single))[0]).all()
    with torch.no_grad():
        net.value_mean.fill_(2.0)
        net.value_var.fill_(9.0)
    save_policy(tmp_path / "p.safetensors", net)
    back = load_policy(tmp_path / "p.safetensors")
    assert isinstance(back, FastPolicy) and back.net.cfg == net.cfg
    obs = flatten_obs(_obs("dense-6", envs=1, steps=1))
    assert torch.equal(back.net(obs)[1], net(obs)[1]) and torch.equal(back.net(obs)[0], net(obs)[0])


def test_prepared_observation_gives_the_same_outputs_and_is_small():
    net = _trained_like()
    obs = _obs("dense-4")
    prepared = net.prepare(obs)
    assert prepared["o_s"].shape[-2:] == (2, 36)
    raw, small = flatten_obs(obs), flatten_obs(prepared)
    assert torch.equal(net(raw)[0], net(small)[0])
    assert sum(v[0].numel() for v in small.values()) * 10 < sum(v[0].numel() for v in raw.values())
    assert net.flops_per_sample() < 9.3e6 / 20


@pytest.mark.parametrize("cfg", [None, FastNetworkConfig(k_goals=3, k_robots=2),
                                 FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0),
                                 FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0,
                                                   assign_view="local")])
def test_actor_only_path_matches_the_training_forward(cfg):
    net = _trained_like(cfg)
    for scenario in ("paper", "scale-8"):
        f = flatten_obs(_obs(scenario))
        want = net.actor_logits(f).detach()
        assert_paths_close(want, FastPolicy(net).actor(f), what="actor logits")
        assert_paths_close(want, FastPolicy(net).actor(net.prepare(f)), what="actor logits, prepared")
    alone = {**f, "o_o": f["o_o"][:, :0]}  # no other robot (N = 1): the unfolded branch
    assert_paths_close(net.actor_logits(alone).detach(), FastPolicy(net).actor(alone), what="actor logits, N = 1")
    with torch.no_grad():  # the cached weights follow in-place changes (an optimizer step)
        net.policy_head_bias.add_(1.0)
    policy = FastPolicy(net)
    before = policy.actor(f)
    with torch.no_grad():
        net.policy_head_bias[:3].add_(5.0)
    assert not torch.equal(before, policy.actor(f))


def test_a_policy_file_evaluates_through_the_registry(tmp_path):
    from mrtanav.policies.registry import make_policy

    save_policy(tmp_path / "policy.safetensors", _trained_like())
    for scenario in ("paper", "dense-6"):
        policy, what = make_policy(str(tmp_path / "policy.safetensors"), load_scenario(scenario))
        assert isinstance(policy, FastPolicy) and "fast any-N" in what


def _shares(d, tau=1e-3):
    """assignment_share of every robot's view of the distance matrix d (N, G), robot i first."""
    n, g = d.shape
    views = []
    for i in range(n):
        others = [j for j in range(n) if j != i]
        o_e = d[i].expand(1, 1, 2, g).clone()
        o_o = d[others].view(1, n - 1, 1, 1, g).expand(1, n - 1, 1, 2, g).clone()
        views.append(assignment_share(o_e, o_o, tau)[0])
    return torch.stack(views)


@pytest.mark.parametrize("n,g", [(5, 5), (4, 7), (6, 4)])
def test_assignment_share_is_the_min_sum_assignment(n, g):
    """Against scipy's Hungarian solver on d^2: every robot's largest share is its goal in the
    optimal assignment (the oracle), rows and columns keep their masses, and every robot's view
    gives the same matrix (decentralized agreement)."""
    from scipy.optimize import linear_sum_assignment

    gen = torch.Generator().manual_seed(n * 10 + g)
    for trial in range(20):
        d = torch.rand(n, g, generator=gen, dtype=torch.float64).float() * 2 + 0.1
        cost = d.double().square().numpy()
        rows, cols = linear_sum_assignment(cost)
        best = cost[rows, cols].sum()
        flipped = [cost[rows, cols].sum() - cost[r, c] + cost[r, c2] - cost[r2, c2] + cost[r2, c]
                   for r, c in zip(rows, cols) for r2, c2 in zip(rows, cols) if r != r2]
        if min(flipped) - best < 0.05:  # a near tie: no unique answer to check
            continue
        s = _shares(d)
        assert s.argmax(1)[torch.as_tensor(rows)].tolist() == cols.tolist(), trial
        # the exponents are of magnitude 1 / tau: float32 rounding scales with it
        ulps = int(64 / 1e-3)
        # the last sweep normalises the rows (with the slack column's share when N > G): exact; the
        # goals' columns are held to the sweeps' convergence, 2%
        robots = s.sum(1)  # the real goals' shares of each robot
        if n <= g:
            assert_paths_close(robots, torch.ones(n), ulps=ulps, what="each robot's mass")
        else:
            assert (robots <= 1 + ulps * torch.finfo(torch.float32).eps).all()
            assert (s.sum(0) - 1).abs().max() < 0.02
        assert (s.sum(0) <= 1.02).all()


def test_assignment_share_follows_a_permutation_of_goals_and_robots():
    f = flatten_obs(_obs("scale-8"))
    share = assignment_share(f["o_e"], f["o_o"], 1e-3)
    gen = torch.Generator().manual_seed(3)
    g_perm = torch.randperm(f["o_e"].shape[-1], generator=gen)
    j_perm = torch.randperm(f["o_o"].shape[1], generator=gen)
    moved = assignment_share(f["o_e"][..., g_perm], f["o_o"][:, j_perm][..., g_perm], 1e-3)
    assert (share.amax(-1) > 0.5).float().mean() > 0.9  # nearly hard at this temperature
    # whole worlds in order take the once-per-world path, the shuffled robots the per-robot one: the
    # same sums in another order; a share is exp((f + g - c) / tau) with costs scaled to [0, 1], so an
    # eps-sized rounding of the potentials moves it by share x eps / tau: the bound is 1 / tau ulps
    assert_paths_close(share[:, g_perm], moved, ulps=SHARE_ULPS, what="shares")


def test_share_once_per_world_equals_every_robots_own():
    """Whole worlds in order whose robots see the same d_jk: one matrix per world (flat and (B, N)
    forms), each robot's row equal to the share computed from its own view alone (the oracle,
    :func:`sinkhorn_rows` of robot i's matrix, row 0); a shuffled minibatch or a robot whose o_o
    differs from the others' own rows falls back to that per-robot computation exactly."""
    from mrtanav.policies.fast_network import sinkhorn_rows, world_distances

    obs = _obs("scale-8")
    f = flatten_obs(obs)
    o_e, o_o = f["o_e"], f["o_o"]
    own_view = sinkhorn_rows(torch.cat((o_e[..., -1:, 0, :], o_o[..., -1, 0, :]), -2).square(), 1e-3)[..., 0, :]
    assert world_distances(o_e, o_o) is not None
    flat = assignment_share(o_e, o_o, 1e-3)
    assert_paths_close(flat, own_view, ulps=SHARE_ULPS, what="once per world")
    assert torch.equal(assignment_share(obs["o_e"], obs["o_o"], 1e-3).flatten(0, 1), flat)
    perm = torch.randperm(o_e.shape[0], generator=torch.Generator().manual_seed(0))
    assert world_distances(o_e[perm], o_o[perm]) is None
    assert torch.equal(assignment_share(o_e[perm], o_o[perm], 1e-3), own_view[perm])
    noisy = o_o.clone()
    noisy[0, 0, -1, 0, 0] += 1e-3
    assert world_distances(o_e, noisy) is None
    assert torch.equal(assignment_share(o_e, noisy, 1e-3)[1:], own_view[1:])


def test_a_network_without_the_share_loads_into_one_with_it_as_the_same_policy():
    base = _trained_like(FastNetworkConfig(k_goals=3, k_robots=2))
    wide = FastActorCritic(5, 360, 17, FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn"), seed=1)
    wide.load_state_dict(wide.upgrade_state(base.state_dict()))
    f = flatten_obs(_obs("scale-8"))
    assert_paths_close(base(f)[0], wide(f)[0], what="logits")
    assert torch.equal(wide.upgrade_state(wide.state_dict())["token_fc_weight"], wide.token_fc_weight)  # already wide


def test_share_prior_weights_the_pooling_by_the_share():
    """By hand: beta log(share + 1e-4) added to equal scores gives softmax weights proportional to
    (share + 1e-4)^beta."""
    share = torch.tensor([[0.9, 0.1, 0.0]])
    att = torch.softmax(share_prior(share, 2.0), -1)
    want = (share.double() + 1e-4) ** 2
    assert_paths_close(att, want / want.sum(), what="weights")


def test_local_share_is_the_views_own_assignment():
    """``assign_view: local``: the share is the Sinkhorn assignment of the view's robots over the
    view's goals (the oracle: :func:`assignment_share` on :func:`local_view`'s tensors), which equals
    the share of every robot while the view covers the team, and differs once it does not."""
    from mrtanav.policies.fast_network import view_and_share

    f = flatten_obs(_obs("scale-8"))
    o_e, o_o = f["o_e"][:, -2:], f["o_o"][:, :, -2:]
    ve, vo, share = view_and_share(o_e, o_o, 3, 2, True, 0.001, assign_local=True)
    le, lo, _ = local_view(o_e, o_o, 3, 2, free_first=True)
    assert torch.equal(ve, le) and torch.equal(vo, lo)
    assert torch.equal(share, assignment_share(le, lo, 0.001))
    _, _, every = view_and_share(o_e, o_o, 3, 2, True, 0.001, assign_local=False)
    assert not torch.allclose(share, every, atol=1e-3)
    _, _, whole_local = view_and_share(o_e, o_o, 8, 7, True, 0.001, assign_local=True)
    _, _, whole_all = view_and_share(o_e, o_o, 8, 7, True, 0.001, assign_local=False)
    assert torch.equal(whole_local, whole_all)
