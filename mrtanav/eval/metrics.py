"""Evaluation metrics (paper Sec. 5.3, made exact; see ``docs/metrics.md``) with 95% bootstrap CIs.

Every metric is a ratio of per-episode sums, num_e / den_e, pooled over episodes:
metric = sum_e num_e / sum_e den_e. The 95% confidence interval is the percentile interval of
that ratio over ``n_boot`` bootstrap resamples of the episodes (with replacement, seeded).
"""

from __future__ import annotations

import math

import numpy as np

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.env.rules import CAT_A, CAT_B, CAT_C
from mrtanav.eval.log import EpisodeLog

METRICS = ("success_rate", "extra_time_s", "extra_distance_m", "average_speed_ratio", "collision_pct",
           "category_a_pct", "category_b_pct", "category_c_pct", "timeout_pct", "episodes_per_2h", "tai",
           "makespan_s")


def task_allocation_index(n_goals_input: int, n_goals: int, n_category_b: float, n_episodes: float) -> float:
    """TAI = (N_i - 1) / (N_g - 1) x (1 - N_B / N_episodes), Eq. (14). Undefined (NaN) for one goal."""
    if n_goals <= 1 or n_episodes <= 0:
        return float("nan")
    return (n_goals_input - 1) / (n_goals - 1) * (1.0 - n_category_b / n_episodes)


def per_episode_terms(log: EpisodeLog, v_max: float, goal_radius: float = 0.2
                      ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(num_e, den_e) per metric (before scaling), each of shape (E,).

    The straight-line reference for a robot that reached goal g from start p is
    max(0, |g - p| - goal_radius): the shortest way into the goal disc, where the episode counts
    the goal as reached (so extra distance >= 0 up to the last step's overshoot).
    """
    reached = log.reached
    centre = np.linalg.norm(log.reached_goal_xy() - log.start[..., :2], axis=-1)  # (E, N), NaN if not reached
    straight = np.maximum(centre - goal_radius, 0.0)
    arrival = log.arrival_time_s
    r = reached.astype(np.float64)
    zero = np.zeros_like(r)
    extra_time = np.where(reached, arrival - straight / v_max, zero)
    extra_dist = np.where(reached, log.distance_m - straight, zero)
    speed = np.where(reached & (arrival > 0), log.distance_m / np.where(arrival > 0, arrival, 1.0) / v_max, zero)
    one = np.ones(log.n_episodes)
    success_ep = (log.outcome == SUCCESS).astype(np.float64)
    makespan = np.where(success_ep > 0, np.nanmax(np.where(reached, arrival, -np.inf), axis=1, initial=-np.inf), 0.0)
    return {
        "success_rate": (r.sum(1), one * log.n_robots),
        "extra_time_s": (extra_time.sum(1), r.sum(1)),
        "extra_distance_m": (extra_dist.sum(1), r.sum(1)),
        "average_speed_ratio": (speed.sum(1), (reached & (arrival > 0)).sum(1).astype(np.float64)),
        "collision_pct": ((log.outcome == COLLISION) * 100.0, one),
        "category_a_pct": ((log.category == CAT_A) * 100.0, one),
        "category_b_pct": ((log.category == CAT_B) * 100.0, one),
        "category_c_pct": ((log.category == CAT_C) * 100.0, one),
        "timeout_pct": ((log.outcome == TIMEOUT) * 100.0, one),
        "episodes_per_2h": (one * 7200.0, log.time_s.astype(np.float64)),
        "tai": ((log.category == CAT_B).astype(np.float64), one),  # N_B / E; Eq. 14 applied below
        "makespan_s": (makespan, success_ep),
    }


def _ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1.0), np.nan)


def compute_metrics(log: EpisodeLog, v_max: float, n_goals_input: int, n_boot: int = 2000, seed: int = 0,
                    goal_radius: float = 0.2) -> dict[str, float | list[float]]:
    """All metrics and ``<name>_ci95`` intervals (see module doc). ``v_max`` in m/s."""
    terms = per_episode_terms(log, v_max, goal_radius)
    E, n_goals = log.n_episodes, log.n_robots
    out: dict[str, float | list[float]] = {}
    if E == 0:
        for m in METRICS:
            out[m], out[f"{m}_ci95"] = float("nan"), [float("nan"), float("nan")]
        return out
    rng = np.random.default_rng(seed)
    weights = rng.multinomial(E, np.full(E, 1.0 / E), size=n_boot).astype(np.float64)  # (R, E)
    scale = (n_goals_input - 1) / (n_goals - 1) if n_goals > 1 else float("nan")
    for name, (num, den) in terms.items():
        point = float(_ratio(np.array(num.sum()), np.array(den.sum())))
        boot = _ratio(weights @ num, weights @ den)
        if name == "tai":  # Eq. (14) from the Category B fraction
            point, boot = scale * (1 - point), scale * (1 - boot)
        out[name] = point
        ok = boot[np.isfinite(boot)]
        out[f"{name}_ci95"] = ([float(np.percentile(ok, 2.5)), float(np.percentile(ok, 97.5))]
                               if ok.size and math.isfinite(point) else [float("nan"), float("nan")])
    return {k: out[k] for m in METRICS for k in (m, f"{m}_ci95")}
