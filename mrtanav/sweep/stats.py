"""Across-seed statistics of Agarwal et al. 2021 ("Deep RL at the edge of the statistical precipice",
the ``rliable`` library), in numpy, so that reading a sweep needs no extra package.

Scores are a matrix ``(runs, tasks)``: one row per training seed, one column per evaluation
scenario (each cell a metric of that seed's final policy on that scenario).

* :func:`iqm`: the interquartile mean, the mean of the middle 50% of all runs x tasks scores
  (``scipy.stats.trim_mean(scores, 0.25, axis=None)``, as ``rliable.metrics.aggregate_iqm``);
* :func:`stratified_bootstrap_ci`: a percentile CI of any aggregate, resampling the runs with
  replacement independently within each task (``rliable.library.StratifiedBootstrap``);
* :func:`probability_of_improvement`: P(X > Y), a run of setting X against a run of setting Y,
  ties counted 1/2 (the Mann-Whitney U statistic over n_x n_y), averaged over tasks
  (``rliable.metrics.probability_of_improvement``); ``higher_is_better=False`` flips it;
* :func:`performance_profile`: the fraction of runs x tasks scoring above each threshold tau
  (``rliable.plot_utils`` score distributions), with stratified-bootstrap bands.

``tests/sweep/test_stats.py`` checks each against values computed by hand and, where ``rliable``
is installed (the ``[ray]`` extra), against ``rliable`` itself.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import stats


def _matrix(scores: np.ndarray) -> np.ndarray:
    s = np.asarray(scores, dtype=float)
    if s.ndim == 1:
        s = s[:, None]
    if s.ndim != 2 or s.shape[0] < 1 or s.shape[1] < 1:
        raise ValueError(f"scores: expected a (runs, tasks) matrix, got shape {s.shape}")
    if not np.all(np.isfinite(s)):
        raise ValueError("scores: every score must be finite")
    return s


def iqm(scores: np.ndarray) -> float:
    """Interquartile mean of all scores (runs x tasks pooled)."""
    return float(stats.trim_mean(_matrix(scores), proportiontocut=0.25, axis=None))


def _resamples(s: np.ndarray, reps: int, rng: np.random.Generator) -> np.ndarray:
    """(reps, runs, tasks): each task's runs drawn with replacement, independently per task."""
    runs, tasks = s.shape
    return s[rng.integers(0, runs, size=(reps, runs, tasks)), np.arange(tasks)[None, None, :]]


def stratified_bootstrap_ci(scores: np.ndarray, statistic: Callable[[np.ndarray], float] = iqm, reps: int = 2000,
                            confidence: float = 0.95, seed: int = 0) -> tuple[float, float]:
    """Percentile CI of ``statistic`` over ``reps`` stratified bootstrap resamples (the IQM and
    the mean are computed for all resamples at once)."""
    s = _matrix(scores)
    boot = _resamples(s, reps, np.random.default_rng(seed))
    if statistic is iqm:
        values = stats.trim_mean(boot.reshape(reps, -1), proportiontocut=0.25, axis=1)
    elif statistic is np.mean:
        values = boot.mean(axis=(1, 2))
    else:
        values = np.array([statistic(b) for b in boot])
    a = 100 * (1 - confidence) / 2
    lo, hi = np.percentile(values, [a, 100 - a])
    return float(lo), float(hi)


def probability_of_improvement(x: np.ndarray, y: np.ndarray, higher_is_better: bool = True) -> float:
    """P(a run of X beats a run of Y), averaged over tasks; X and Y may have different run counts."""
    sx, sy = _matrix(x), _matrix(y)
    if sx.shape[1] != sy.shape[1]:
        raise ValueError(f"x and y: expected the same tasks, got {sx.shape[1]} and {sy.shape[1]}")
    if not higher_is_better:
        sx, sy = -sx, -sy
    per_task = []
    for t in range(sx.shape[1]):
        a, b = sx[:, t][:, None], sy[:, t][None, :]
        per_task.append(float(np.mean((a > b) + 0.5 * (a == b))))
    return float(np.mean(per_task))


def probability_of_improvement_ci(x: np.ndarray, y: np.ndarray, higher_is_better: bool = True, reps: int = 2000,
                                  confidence: float = 0.95, seed: int = 0) -> tuple[float, float]:
    """Stratified-bootstrap percentile CI of :func:`probability_of_improvement` (both resampled)."""
    sx, sy = _matrix(x), _matrix(y)
    if sx.shape[1] != sy.shape[1]:
        raise ValueError(f"x and y: expected the same tasks, got {sx.shape[1]} and {sy.shape[1]}")
    rng = np.random.default_rng(seed)
    bx, by = _resamples(sx, reps, rng), _resamples(sy, reps, rng)  # (reps, nx, T), (reps, ny, T)
    if not higher_is_better:
        bx, by = -bx, -by
    a_, b_ = bx[:, :, None, :], by[:, None, :, :]
    vals = ((a_ > b_) + 0.5 * (a_ == b_)).mean(axis=(1, 2)).mean(-1)  # per task, then over tasks
    a = 100 * (1 - confidence) / 2
    lo, hi = np.percentile(vals, [a, 100 - a])
    return float(lo), float(hi)


def performance_profile(scores: np.ndarray, taus: np.ndarray, reps: int = 0, confidence: float = 0.95,
                        seed: int = 0) -> tuple[np.ndarray, np.ndarray | None]:
    """Fraction of scores > tau for each tau; with ``reps`` > 0 also the (2, len(taus))
    stratified-bootstrap percentile band."""
    s = _matrix(scores)
    taus = np.asarray(taus, dtype=float)
    profile = (s[..., None] > taus).mean(axis=(0, 1))
    if reps <= 0:
        return profile, None
    boot = (_resamples(s, reps, np.random.default_rng(seed))[..., None] > taus).mean(axis=(1, 2))  # (reps, T)
    a = 100 * (1 - confidence) / 2
    return profile, np.percentile(boot, [a, 100 - a], axis=0)
