"""The batched test protocol: what is counted, paths, determinism, Ctrl-C."""

import math

import numpy as np
import pytest

from mrtanav.env.episode import SUCCESS
from mrtanav.env.task import TaskSpec
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies import NearestGoalPolicy, RandomPolicy
from tests.conftest import fixed_scenario


def test_every_episode_started_within_the_budget_is_counted():
    # one robot drives straight to a goal 1 m ahead: every episode has the same length L
    scen = fixed_scenario([(0.0, 0.0, 0.0)], [(1.0, 0.0)])
    B, hours = 3, 0.02  # 72 simulated s -> ceil(72 / (0.2 * 3)) = 120 steps per env
    res = run_protocol(NearestGoalPolicy(17), scen, hours, num_envs=B, seed=0)
    log = res.log
    L = int(log.length[0])
    assert (log.length == L).all() and (log.outcome == SUCCESS).all()
    budget = math.ceil(hours * 3600 / (0.2 * B))
    assert log.n_episodes == B * math.ceil(budget / L)
    assert res.sim_seconds == pytest.approx(log.n_episodes * L * 0.2)
    assert (log.start_step < budget).all()


def test_paths_match_the_episode_records():
    scen = fixed_scenario([(-1.0, -1.0, 0.0), (1.0, 1.0, 3.14)], [(0.5, -1.0), (-0.5, 1.0)])
    res = run_protocol(RandomPolicy(17, seed=0), scen, 0.2, num_envs=4, seed=2)
    log = res.log
    assert log.n_episodes > 4
    for e in range(log.n_episodes):
        path = log.paths[e]
        assert path.shape == (log.length[e] + 1, 2, 3) and log.terms[e].shape == (log.length[e], 2, 4)
        np.testing.assert_allclose(path[0], log.start[e], atol=1e-5)
        np.testing.assert_allclose(path[-1], log.final[e], atol=1e-5)
        steps = np.linalg.norm(np.diff(path[..., :2], axis=0), axis=-1).sum(0)
        np.testing.assert_allclose(steps, log.distance_m[e], atol=1e-3)
        np.testing.assert_allclose(log.terms[e].sum(0), log.returns[e], atol=1e-3)


def test_same_seed_same_log():
    scen = fixed_scenario([(-1.0, -1.0, 0.0), (1.0, 1.0, 3.14)], [(0.5, -1.0), (-0.5, 1.0)])
    a = run_protocol(RandomPolicy(17, seed=5), scen, 0.03, num_envs=4, seed=7).log
    b = run_protocol(RandomPolicy(17, seed=5), scen, 0.03, num_envs=4, seed=7).log
    assert a.n_episodes == b.n_episodes
    np.testing.assert_array_equal(a.outcome, b.outcome)
    np.testing.assert_array_equal(a.distance_m, b.distance_m)


def test_ctrl_c_returns_what_finished():
    scen = fixed_scenario([(0.0, 0.0, 0.0)], [(1.0, 0.0)])
    inner = NearestGoalPolicy(17)
    calls = {"n": 0}

    class Interrupting:
        K, name, task, n_goals_input = 17, "x", TaskSpec("mrta"), None

        def act(self, obs, deterministic=True):
            calls["n"] += 1
            if calls["n"] == 60:
                raise KeyboardInterrupt
            return inner.act(obs, deterministic)

    res = run_protocol(Interrupting(), scen, 1.0, num_envs=2, seed=0)
    assert res.interrupted and res.log.n_episodes >= 2 and res.steps == 59
