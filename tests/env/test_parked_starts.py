"""``starts.parked``: episodes that begin in their endgame, some robots already parked on goals."""

import math

import pytest
import torch

import mrtanav
from mrtanav.env.config import load_scenario
from mrtanav.utils.config import ConfigError

B, K = 256, 5


def _env(**overrides):
    env = mrtanav.make_vec_env("dense-8", num_envs=B, seed=0, starts_parked=K, **overrides)
    env.reset(seed=3)
    return env


def _parked_places(env):
    pg = env.parked_goal
    b, r = (pg >= 0).nonzero(as_tuple=True)
    return pg, b, r, env.sim.poses[b, r, :2], env.schedule.goals[b, pg[b, r]]


def test_refused_where_it_cannot_hold():
    with pytest.raises(ConfigError, match="starts.parked: 8 .*fewer than n_robots"):
        load_scenario("dense-8", starts_parked=8)
    with pytest.raises(ConfigError, match="starts.parked: 1 .*mode 'fixed'"):
        load_scenario("paper-test", starts_parked=1)
    with pytest.raises(ConfigError, match="starts.parked_offset: 0.2 m must be below task.goal_radius"):
        load_scenario("dense-8", starts_parked=1, starts_parked_offset=0.2)
    assert load_scenario("dense-8").starts.parked == 0  # the bundled scenarios are unchanged


def test_k_robots_start_parked_on_distinct_goals_inside_their_discs():
    env = _env()
    pg, b, r, xy, goal = _parked_places(env)
    assert ((pg >= 0).sum(-1) == K).all()
    held = torch.nn.functional.one_hot(pg.clamp_min(0), 8) * (pg >= 0).unsqueeze(-1)
    assert held.sum(1).max() == 1  # no goal held twice
    off = (xy - goal).norm(dim=-1)
    t = env.cfg.task
    assert (off <= 0.17 + 1e-5).all() and (off < t.goal_radius).all()
    assert (off > 0.17 - 1e-5).float().mean() > 0.9  # the offset where it fits, nearer the centre otherwise
    assert (env.acting == (pg < 0)).all() and (env.acting.sum(-1) == 8 - K).all()


def test_no_start_is_a_collision_and_the_moving_robots_keep_their_separation():
    env = _env()
    pg = env.parked_goal
    d = env.sim.robot_distances()  # inf on the diagonal
    t = env.cfg.task
    moving = pg < 0
    pair_moving = moving.unsqueeze(1) | moving.unsqueeze(2)
    assert (d[pair_moving] >= env.cfg.starts.min_separation - 1e-5).all()
    parked_pairs = ~pair_moving & ~torch.eye(8, dtype=torch.bool).unsqueeze(0)
    assert (d[parked_pairs] > t.robot_factor * t.R).float().mean() > 0.99
    assert (env.sim.surface_distance() >= t.wall_factor * t.R - 1e-5).all()
    obs, rew, term, trunc, info = env.step(torch.full((B, 8, 2), 8))  # every robot stops (the middle classes)
    assert not term.any(), "a start scored as a collision"


def test_which_robots_start_parked_is_uniform():
    env = _env()
    share = (env.parked_goal >= 0).float().mean(0)  # (N,): K / N = 0.625 each, binomial sd 0.03 at B = 256
    assert (share - K / 8).abs().max() < 4 * math.sqrt(K / 8 * (1 - K / 8) / B)


def test_parked_robots_stay_and_every_new_episode_starts_parked_again():
    env = _env(T_max=1.0)
    pg0, b, r, xy0, _ = _parked_places(env)
    ended = torch.zeros(B, dtype=torch.bool)
    for _ in range(3):  # full speed ahead: some worlds end in a collision (and start again)
        ended |= env.step(torch.full((B, 8, 2), 16))[2]
    kept = ~ended[b]
    assert kept.float().mean() > 0.5
    assert torch.equal(env.parked_goal[b, r][kept], pg0[b, r][kept])
    assert torch.allclose(env.sim.poses[b, r, :2][kept], xy0[kept])
    for _ in range(4):  # past T_max = 1 s (5 steps of 0.2 s): every world resets
        env.step(torch.full((B, 8, 2), 8))
    assert ((env.parked_goal >= 0).sum(-1) == K).all()
    assert not torch.equal(env.parked_goal, pg0)


def test_the_same_seed_gives_the_same_endgame():
    a, b = _env(), _env()
    assert torch.equal(a.parked_goal, b.parked_goal) and torch.equal(a.sim.poses, b.sim.poses)
