"""Same seed -> identical 100-step rollouts (PettingZoo's own seed test is too weak)."""

import torch

import mrtanav


def _rollout(seed, scenario="paper", steps=100, **kw):
    env = mrtanav.make_vec_env(scenario, num_envs=8, seed=seed, **kw)
    obs, _ = env.reset()
    g = torch.Generator().manual_seed(123)
    trace = []
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(torch.randint(0, 17, (8, env.N, 2), generator=g))
        trace.append((obs["o_l"].clone(), obs["o_e"].clone(), r.clone(), term.clone(), env.goals))
    return trace


def _same(a, b):
    return all(torch.equal(x, y) for sa, sb in zip(a, b) for x, y in zip(sa, sb))


def test_same_seed_same_rollout():
    assert _same(_rollout(7), _rollout(7))
    assert _same(_rollout(7, "random-3", obstacles_count=2), _rollout(7, "random-3", obstacles_count=2))


def test_different_seed_differs():
    assert not _same(_rollout(7, steps=5), _rollout(8, steps=5))


def test_reset_with_seed_replays():
    env = mrtanav.make_vec_env("random-2", num_envs=4, seed=0)
    a, _ = env.reset(seed=11)
    env.step(torch.full((4, 2, 2), 12))
    b, _ = env.reset(seed=11)
    assert all(torch.equal(a[k], b[k]) for k in a)
