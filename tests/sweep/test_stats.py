"""Across-seed estimators against values computed by hand, scipy, and rliable's own metrics."""

import numpy as np
import pytest
from rliable import metrics as rly
from scipy import stats as sps

from mrtanav.sweep import stats


def test_iqm_by_hand_and_against_rliable():
    assert stats.iqm(np.array([[1.0], [2.0], [3.0], [4.0]])) == pytest.approx(2.5)  # the middle two
    assert stats.iqm(np.arange(1.0, 9.0).reshape(4, 2)) == pytest.approx(4.5)  # 3, 4, 5, 6 of 1..8 pooled
    m = np.random.default_rng(0).normal(size=(7, 3))
    assert stats.iqm(m) == pytest.approx(float(rly.aggregate_iqm(m)), abs=1e-12)


def test_stratified_bootstrap_resamples_within_each_task():
    # task 0 always scores 0 and task 1 always 1: every stratified resample has half zeros, so the
    # CI of the mean is exactly [0.5, 0.5]; a bootstrap over all cells would spread around 0.5
    m = np.column_stack([np.zeros(5), np.ones(5)])
    assert stats.stratified_bootstrap_ci(m, np.mean, reps=500) == (0.5, 0.5)
    assert stats.stratified_bootstrap_ci(np.full((4, 2), 3.0), reps=200) == (3.0, 3.0)


def test_one_task_bootstrap_matches_scipys_percentile_bootstrap():
    x = np.random.default_rng(1).normal(size=9)
    lo, hi = stats.stratified_bootstrap_ci(x[:, None], np.mean, reps=20000, seed=2)
    ref = sps.bootstrap((x,), np.mean, n_resamples=20000, method="percentile", confidence_level=0.95,
                        random_state=3).confidence_interval
    assert lo == pytest.approx(ref.low, abs=0.03) and hi == pytest.approx(ref.high, abs=0.03)


def test_probability_of_improvement_by_hand_and_against_rliable():
    # x = 1, 2, 3 against y = 2, 2: pairs <, <, =, =, >, > -> (0 + 0 + .5 + .5 + 1 + 1) / 6
    assert stats.probability_of_improvement(np.array([[1.0], [2.0], [3.0]]), np.array([[2.0], [2.0]])) == 0.5
    assert stats.probability_of_improvement(np.array([[3.0], [4.0]]), np.array([[1.0], [2.0]])) == 1.0
    # two tasks: 1 on the first, 0 on the second -> their mean
    x, y = np.array([[3.0, 0.0], [4.0, 1.0]]), np.array([[1.0, 5.0], [2.0, 6.0]])
    assert stats.probability_of_improvement(x, y) == 0.5
    assert stats.probability_of_improvement(np.array([[1.0]]), np.array([[2.0]]), higher_is_better=False) == 1.0
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(5, 3)), rng.normal(0.5, size=(6, 3))
    assert stats.probability_of_improvement(a, b) == pytest.approx(float(rly.probability_of_improvement(a, b)))
    lo, hi = stats.probability_of_improvement_ci(a, b, reps=300)
    assert 0.0 <= lo <= stats.probability_of_improvement(a, b) <= hi <= 1.0


def test_performance_profile_by_hand():
    prof, band = stats.performance_profile(np.array([[0.1], [0.5], [0.9]]), np.array([0.0, 0.5, 1.0]))
    assert np.allclose(prof, [1.0, 1 / 3, 0.0]) and band is None
    prof, band = stats.performance_profile(np.array([[0.1], [0.5], [0.9]]), np.array([0.0, 1.0]), reps=100)
    assert np.allclose(band[:, 0], 1.0) and np.allclose(band[:, 1], 0.0)  # certain at both ends


def test_bad_scores_are_refused():
    with pytest.raises(ValueError, match="finite"):
        stats.iqm(np.array([[1.0], [np.nan]]))
    with pytest.raises(ValueError, match="same tasks"):
        stats.probability_of_improvement(np.ones((2, 2)), np.ones((2, 3)))
