"""The batched test protocol: what is counted, paths, determinism, Ctrl-C."""

import math

import numpy as np
import pytest

from mrtanav.env.episode import SUCCESS
from mrtanav.env.task import TaskSpec
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies import NearestGoalPolicy, RandomPolicy
from tests.conftest import fixed_scenario
from tests.tolerance import EPS32, ULPS, assert_paths_close


def test_episodes_count_on_one_world_timeline_whatever_b():
    # one robot drives straight to a goal 1 m ahead: every episode has the same length L and ends a
    # sequence (unique-goal success); laid end to end, ceil(72 s / (L dt)) of them start within 72 s
    scen = fixed_scenario([(0.0, 0.0, 0.0)], [(1.0, 0.0)])
    hours = 0.02  # 72 simulated s
    for B in (1, 3, 7):
        res = run_protocol(NearestGoalPolicy(17), scen, hours, num_envs=B, seed=0)
        log = res.log
        L = int(log.length[0])
        assert (log.length == L).all() and (log.outcome == SUCCESS).all()
        assert log.n_episodes == math.ceil(hours * 3600 / (L * 0.2)), B
        assert res.sim_seconds == pytest.approx(log.n_episodes * L * 0.2)


def test_repeats_of_a_failing_goal_set_weigh_as_in_one_world():
    # goal table: (1, 0) is reached in 17 steps (a sequence of one success); (-1.5, 1.5) cannot be
    # reached within T_max 6 s, so it times out E_g = 4 times. Renewal oracle for one world: success
    # per episode = P(easy) / (P(easy) + P(hard) E_g) = 0.5 / (0.5 + 0.5 x 4) = 0.2. Each world's
    # share of 0.5 h with 64 worlds (28 s) is shorter than one hard sequence (4 x 6 s): counting by
    # world shares cut those repeats short.
    from mrtanav.env import load_scenario
    from mrtanav.eval.metrics import compute_metrics, sequence_ids

    data = {"name": "t", "n_robots": 1, "starts": {"mode": "fixed", "poses": [[0.0, 0.0, 0.0]]},
            "goals": {"mode": "table", "candidates": [[[1.0, 0.0], [-1.5, 1.5]]], "combos": [[0], [1]], "E_g": 4},
            "lidar": {"noise_std": 0.0}}
    scen = load_scenario(data, T_max=6.0)
    logs = {B: run_protocol(NearestGoalPolicy(17), scen, 0.5, num_envs=B, seed=0).log for B in (8, 64)}
    for B, log in logs.items():
        assert set(log.length.tolist()) == {17, 30}
        seq = sequence_ids(log)
        hard = log.length == 30
        sizes = np.bincount(seq)
        # every hard sequence has its E_g = 4 repeats (two draws of it in a row merge into 8), but
        # the one the budget cut (counted episodes are a prefix of the one-world timeline)
        assert sum(sizes[s] % 4 != 0 for s in np.unique(seq[hard])) <= 1, B
        m = compute_metrics(log, scen.robot.v_max, 1)
        lo, hi = m["success_rate_ci95"]
        assert lo < 0.2 < hi, (B, m["success_rate"], lo, hi)
    # the goal draws are consumed in sequence order: the same counted episodes for 8 and 64 worlds
    a, b = logs[8], logs[64]
    assert a.n_episodes == b.n_episodes
    np.testing.assert_array_equal(np.sort(a.length), np.sort(b.length))


def test_paths_match_the_episode_records():
    # E_g 1: a random policy fails every goal set, and 50 repeats of one would fill the whole budget
    scen = fixed_scenario([(-1.0, -1.0, 0.0), (1.0, 1.0, 3.14)], [(0.5, -1.0), (-0.5, 1.0)], E_g=1)
    res = run_protocol(RandomPolicy(17, seed=0), scen, 0.2, num_envs=4, seed=2)
    log = res.log
    assert log.n_episodes > 4
    for e in range(log.n_episodes):
        path = log.paths[e]
        assert path.shape == (log.length[e] + 1, 2, 3) and log.terms[e].shape == (log.length[e], 2, 4)
        assert_paths_close(path[0], log.start[e], what="start")
        assert_paths_close(path[-1], log.final[e], what="final")
        # each step's length from two float32 positions carries ~eps * |position| of rounding, and
        # the running sums ~eps of their magnitudes per step: bounds scaled by the steps taken
        steps = np.linalg.norm(np.diff(path[..., :2].astype(np.float64), axis=0), axis=-1).sum(0)
        scale = log.length[e] * np.abs(path[..., :2]).max()
        assert np.abs(steps - log.distance_m[e]).max() <= 2 * ULPS * EPS32 * scale
        terms = log.terms[e].astype(np.float64)
        assert (np.abs(terms.sum(0) - log.returns[e]) <= ULPS * EPS32 * np.abs(terms).sum(0) + 1e-30).all()


def test_same_seed_same_log():
    scen = fixed_scenario([(-1.0, -1.0, 0.0), (1.0, 1.0, 3.14)], [(0.5, -1.0), (-0.5, 1.0)], E_g=1)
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


@pytest.mark.slow
def test_paper_protocol_does_not_depend_on_the_number_of_worlds():
    # the check: nearest-goal on paper-test (E_g 5; its Category B crashes repeat a goal pair
    # up to 5 times), the paper's 2 h, the same seed on 8 and 64 worlds: the sequence-level 95%
    # intervals overlap (before the one-world timeline: 68.7% [66.3, 71.6] vs 73.7% [71.0, 76.5])
    from mrtanav.env import load_scenario
    from mrtanav.eval.metrics import compute_metrics

    scen = load_scenario("paper-test")
    m = {}
    for B in (8, 64):
        log = run_protocol(NearestGoalPolicy(17), scen, 2.0, num_envs=B, seed=0).log
        m[B] = compute_metrics(log, scen.robot.v_max, 2)
    (lo8, hi8), (lo64, hi64) = m[8]["success_rate_ci95"], m[64]["success_rate_ci95"]
    assert lo8 < hi64 and lo64 < hi8, (m[8]["success_rate"], m[64]["success_rate"])
    assert abs(m[8]["success_rate"] - m[64]["success_rate"]) < 0.05
