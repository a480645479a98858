"""Metrics on a synthetic episode log with hand-computed answers (v_max 0.25 m/s, goal radius 0.2 m)."""

import math

import numpy as np
import pytest

from mrtanav.eval.metrics import METRICS, MetricContext, compute_metrics
from tests.eval.synthetic import synthetic_log

# Robot-episodes that reached a goal (straight-line reference 1.2 - 0.2 = 1.0 m, i.e. 4 s at v_max):
#   e0 r0: 5 s, 1.5 m -> extra time 1, extra distance 0.5, speed 1.5/5/0.25 = 1.2
#   e0 r1: 6 s, 1.2 m -> 2, 0.2, 0.8;   e1 r0: 4 s, 1.1 m -> 0, 0.1, 1.1
EXPECTED = {
    "success_rate": 3 / 10,
    # solved: only e0 (SUCCESS, both robots parked on goals 0 and 1, no collision); e1 has one robot
    # parked and a crash, e2 timed out, e3/e4 crashed
    "solved_rate": 1 / 5,
    "extra_time_s": (1 + 2 + 0) / 3,
    "extra_distance_m": (0.5 + 0.2 + 0.1) / 3,
    # the paper's literal reference is the goal's centre, 1.2 m (4.8 s at v_max): a robot stopping at
    # the disc's edge can come out negative
    "extra_time_paper_s": ((5 - 4.8) + (6 - 4.8) + (4 - 4.8)) / 3,
    "extra_distance_paper_m": ((1.5 - 1.2) + (1.2 - 1.2) + (1.1 - 1.2)) / 3,
    "average_speed_ratio": (1.2 + 0.8 + 1.1) / 3,
    "collision_pct": 60.0, "category_a_pct": 20.0, "category_b_pct": 20.0, "category_c_pct": 20.0,
    "timeout_pct": 20.0,
    "episodes_per_2h": 7200 * 5 / (6 + 8 + 120 + 10 + 10),
    "tai": (2 - 1) / (2 - 1) * (1 - 1 / 5),
    "makespan_s": 6.0,
}


@pytest.fixture(scope="module")
def metrics():
    return compute_metrics(synthetic_log(), v_max=0.25, n_goals_input=2, n_boot=500, seed=0)


@pytest.mark.parametrize("name", METRICS)
def test_metric_by_hand(metrics, name):
    assert metrics[name] == pytest.approx(EXPECTED[name])


@pytest.mark.parametrize("name", METRICS)
def test_ci_contains_the_point_estimate(metrics, name):
    lo, hi = metrics[f"{name}_ci95"]
    assert lo <= metrics[name] + 1e-12 and metrics[name] <= hi + 1e-12


def test_ci_of_a_constant_is_a_point(metrics):
    assert metrics["category_c_pct_ci95"][0] >= 0.0
    assert metrics["makespan_s_ci95"] == [6.0, 6.0]  # one successful episode: every resample sees 6 s or none


def test_tai_navigation_only_is_zero_and_eq_14():
    m = compute_metrics(synthetic_log(), v_max=0.25, n_goals_input=1, n_boot=100)
    assert m["tai"] == 0.0 and m["tai_ci95"] == [0.0, 0.0]
    # Eq. 14 by hand on the synthetic log: 1 Category B episode out of 5, N_g = 2
    m = compute_metrics(synthetic_log(), v_max=0.25, n_goals_input=2, n_boot=100)
    assert m["tai"] == pytest.approx((2 - 1) / (2 - 1) * (1 - 1 / 5))
    tai = METRICS["tai"]  # N_g = 1: Eq. 14 divides by zero, TAI is undefined
    assert math.isnan(float(tai.finish(np.array(0.2), MetricContext(0.25, 0.2, n_goals_input=1, n_goals=1))))


def test_bootstrap_is_seeded():
    a = compute_metrics(synthetic_log(), 0.25, 2, n_boot=200, seed=3)
    b = compute_metrics(synthetic_log(), 0.25, 2, n_boot=200, seed=3)
    assert a == b


def test_empty_log_gives_nan():
    log = synthetic_log()
    empty = type(log)(**{**log.__dict__, **{k: v[:0] for k, v in log.__dict__.items() if isinstance(v, np.ndarray)},
                         "paths": [], "terms": []})
    m = compute_metrics(empty, 0.25, 2)
    assert all(math.isnan(m[k]) for k in METRICS)


def test_bootstrap_resamples_goal_sequences():
    """Repeats of one goal set (the E_g rule) form one sequence: the bootstrap draws sequences, so
    six correlated repeats do not count as six independent episodes."""
    from dataclasses import replace

    from mrtanav.eval.metrics import sequence_ids

    log = synthetic_log()
    assert sequence_ids(log).tolist() == [0, 1, 2, 3, 4]  # five worlds, one episode each
    # world 0 plays episodes 0-2 on one goal set, then new goals; world 1 plays 3-4 on one set
    goals = log.goals.copy()
    goals[2] += 0.5
    rep = replace(log, env=np.array([0, 0, 0, 1, 1]), start_step=np.array([0, 30, 70, 0, 50]), goals=goals)
    assert sequence_ids(rep).tolist() == [0, 0, 1, 2, 2]
    lone = compute_metrics(log, v_max=0.25, n_goals_input=2, n_boot=2000, seed=0)
    grouped = compute_metrics(rep, v_max=0.25, n_goals_input=2, n_boot=2000, seed=0)
    assert grouped["success_rate"] == lone["success_rate"]  # the point estimate is unchanged
    width = lambda m: m["success_rate_ci95"][1] - m["success_rate_ci95"][0]  # noqa: E731
    assert width(grouped) > width(lone)


def test_solved_by_hand():
    """solved = SUCCESS, no collision category, every robot parked, the goal indices distinct: each
    condition alone makes an otherwise solved episode unsolved (the simulator never writes these
    logs; the definition must not lean on it)."""
    from mrtanav.env.episode import SUCCESS
    from mrtanav.env.rules import CAT_A
    from mrtanav.eval.metrics import solved

    log = synthetic_log()
    assert solved(log).tolist() == [True, False, False, False, False]
    log.outcome[:] = SUCCESS  # every episode says success ...
    log.category[:] = 0
    log.robot_category[:] = 0
    log.goal[:] = np.array([[0, 1], [0, -1], [1, 1], [1, 0], [0, 1]])  # ... e1 one robot unparked, e2 a shared goal
    log.arrival_time_s[:] = np.where(log.goal >= 0, 5.0, np.nan)
    log.category[3] = CAT_A  # e3 an episode collision category
    log.robot_category[4, 1] = CAT_A  # e4 a robot's own collision category
    assert solved(log).tolist() == [True, False, False, False, False]
    out = compute_metrics(log, v_max=0.25, n_goals_input=2, n_boot=200, seed=0)
    assert out["solved_rate"] == pytest.approx(1 / 5)
    lo, hi = out["solved_rate_ci95"]
    assert 0.0 <= lo <= 0.2 <= hi <= 1.0


def test_solved_equals_the_share_of_success_outcomes_on_simulator_logs():
    """On a log the simulator wrote, SUCCESS already means every robot parked on a claimed (so
    unique) goal with no collision: solved = 1 - collisions - time-outs."""
    from tests.eval.synthetic import synthetic_log as lg

    out = compute_metrics(lg(), v_max=0.25, n_goals_input=2, n_boot=50, seed=0)
    assert 100 * out["solved_rate"] == pytest.approx(100 - out["collision_pct"] - out["timeout_pct"])


def test_adding_solved_leaves_the_other_metrics_draws_unchanged():
    """The bootstrap weights are drawn once for all metrics: the others' CIs do not depend on
    whether solved_rate is registered."""
    from mrtanav.eval import metrics as reg

    with_it = compute_metrics(synthetic_log(), v_max=0.25, n_goals_input=2, n_boot=300, seed=3)
    saved = dict(reg.METRICS)
    try:
        del reg.METRICS["solved_rate"]
        without = compute_metrics(synthetic_log(), v_max=0.25, n_goals_input=2, n_boot=300, seed=3)
    finally:
        reg.METRICS.clear()
        reg.METRICS.update(saved)
    assert "solved_rate" not in without
    assert all(with_it[k] == v or (v != v and with_it[k] != with_it[k]) for k, v in without.items()
               if not k.endswith("_ci95"))
    assert all(with_it[k] == v for k, v in without.items() if k.endswith("_ci95") and v == v)
