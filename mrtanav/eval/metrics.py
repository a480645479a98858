"""Evaluation metrics (paper Sec. 5.3, made exact; see ``docs/metrics.md``) with 95% bootstrap CIs.

One registry, :data:`METRICS`, feeds ``results.json``, the tables, the report, the figures,
``quick_eval.csv`` and the comparison: adding a metric is one :func:`register_metric` call.

Every metric is a ratio of per-episode sums, num_e / den_e, pooled over episodes:
metric = f(sum_e num_e / sum_e den_e), with f the identity unless the metric says otherwise
(TAI, Eq. 14). The 95% confidence interval is the percentile interval of that value over
``n_boot`` bootstrap resamples of the episodes (with replacement, seeded).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.env.rules import CAT_A, CAT_B, CAT_C
from mrtanav.eval.log import EpisodeLog
from mrtanav.utils.registry import register


@dataclass(frozen=True)
class MetricContext:
    """What a metric may need besides the episode log."""

    v_max: float  # m/s
    goal_radius: float  # m
    n_goals_input: int  # N_i of Eq. 14
    n_goals: int  # N_g = G


@dataclass(frozen=True)
class Metric:
    """One evaluation metric.

    ``per_episode(log, ctx) -> (num, den)`` gives the per-episode sums (E,); ``finish(value, ctx)``
    maps the pooled ratio to the metric (default identity; vectorised over bootstrap samples).
    ``scale`` multiplies the value for display (``success_rate`` is stored in [0, 1] and shown
    in %); ``table``, ``figure`` and ``quick`` say where it appears (the results table and the
    report, Fig. 5, ``quick_eval.csv``).
    """

    name: str
    label: str
    unit: str
    per_episode: Callable[[EpisodeLog, MetricContext], tuple[np.ndarray, np.ndarray]]
    scale: float = 1.0
    finish: Callable[[np.ndarray, MetricContext], np.ndarray] | None = None
    table: bool = True
    figure: bool = False
    quick: bool = True
    doc: str = ""

    def display(self, value: float) -> float:
        return value * self.scale

    @property
    def heading(self) -> str:
        """Column heading: the label and the unit."""
        return f"{self.label} {self.unit}".strip()


METRICS: dict[str, Metric] = {}


def register_metric(metric: Metric) -> Metric:
    """Add (or replace) a metric; every output that lists metrics picks it up."""
    return register(METRICS, metric, isinstance(metric, Metric), "register_metric", "a named Metric")


# ------------------------------------------------------------ the paper's metrics
def _straight(log: EpisodeLog, ctx: MetricContext) -> np.ndarray:
    """Reference for a robot that reached goal g from start p: max(0, |g - p| - goal_radius), the
    shortest way into the goal disc where the episode counts the goal as reached (docs/metrics.md)."""
    centre = np.linalg.norm(log.reached_goal_xy() - log.start[..., :2], axis=-1)  # NaN if not reached
    return np.maximum(centre - ctx.goal_radius, 0.0)


def _extra_literal(kind: str):
    """The paper's literal extra time / distance: against the straight line to the goal's centre,
    |g - p| (ours subtract the goal radius: the episode counts a goal reached at its disc)."""
    def per_episode(log: EpisodeLog, ctx: MetricContext):
        r = log.reached
        centre = np.linalg.norm(log.reached_goal_xy() - log.start[..., :2], axis=-1)
        extra = (log.arrival_time_s - centre / ctx.v_max) if kind == "time" else (log.distance_m - centre)
        return np.where(r, extra, 0.0).sum(1), r.sum(1).astype(np.float64)
    return per_episode


def _success(log: EpisodeLog, ctx: MetricContext):
    return log.reached.astype(np.float64).sum(1), np.ones(log.n_episodes) * log.n_robots


def solved(log: EpisodeLog) -> np.ndarray:
    """(E,) bool: every robot parked on a goal, the goals all different, no collision, before T_max.

    Computed from the log alone: ``outcome`` SUCCESS (the episode ended with every robot parked,
    before T_max: a time-out is TIMEOUT), no episode or robot collision category, every robot's
    ``goal`` >= 0 and the N goal indices distinct (docs/metrics.md). The simulator's rules already
    imply the last three for a SUCCESS episode; they are checked so that a log from elsewhere
    (an older file, another simulator) cannot count an unclaimed or shared goal as solved."""
    goal = log.goal.reshape(log.n_episodes, -1)
    ordered = np.sort(goal, axis=1)
    distinct = (np.diff(ordered, axis=1) != 0).all(1)
    no_crash = (log.category == 0) & (log.robot_category.reshape(log.n_episodes, -1) == 0).all(1)
    return (log.outcome == SUCCESS) & no_crash & (goal >= 0).all(1) & distinct


def _solved(log: EpisodeLog, ctx: MetricContext):
    return solved(log).astype(np.float64), np.ones(log.n_episodes)


def _extra_time(log: EpisodeLog, ctx: MetricContext):
    r = log.reached
    extra = np.where(r, log.arrival_time_s - _straight(log, ctx) / ctx.v_max, 0.0)
    return extra.sum(1), r.sum(1).astype(np.float64)


def _extra_distance(log: EpisodeLog, ctx: MetricContext):
    r = log.reached
    extra = np.where(r, log.distance_m - _straight(log, ctx), 0.0)
    return extra.sum(1), r.sum(1).astype(np.float64)


def _speed(log: EpisodeLog, ctx: MetricContext):
    arrival = log.arrival_time_s
    ok = log.reached & (arrival > 0)
    speed = np.where(ok, log.distance_m / np.where(arrival > 0, arrival, 1.0) / ctx.v_max, 0.0)
    return speed.sum(1), ok.sum(1).astype(np.float64)


def _pct(mask: Callable[[EpisodeLog], np.ndarray]):
    def per_episode(log: EpisodeLog, ctx: MetricContext):
        return mask(log) * 100.0, np.ones(log.n_episodes)
    return per_episode


def _episodes_per_2h(log: EpisodeLog, ctx: MetricContext):
    return np.ones(log.n_episodes) * 7200.0, log.time_s.astype(np.float64)


def _tai_b(log: EpisodeLog, ctx: MetricContext):
    return (log.category == CAT_B).astype(np.float64), np.ones(log.n_episodes)  # N_B / E


def _tai_finish(frac_b: np.ndarray, ctx: MetricContext) -> np.ndarray:
    scale = (ctx.n_goals_input - 1) / (ctx.n_goals - 1) if ctx.n_goals > 1 else float("nan")
    return scale * (1 - frac_b)


def _makespan(log: EpisodeLog, ctx: MetricContext):
    success = (log.outcome == SUCCESS).astype(np.float64)
    last = np.nanmax(np.where(log.reached, log.arrival_time_s, -np.inf), axis=1, initial=-np.inf)
    return np.where(success > 0, last, 0.0), success


for _m in (  # in table order
    Metric("episodes_per_2h", "episodes / 2 h", "", _episodes_per_2h, doc="7200 s / mean episode duration"),
    Metric("success_rate", "success", "%", _success, scale=100.0, figure=True,
           doc="robots that reached a goal / robots started"),
    Metric("solved_rate", "solved", "%", _solved, scale=100.0, figure=True,
           doc="episodes in which every robot parked on a unique goal, no collision, before T_max"),
    Metric("collision_pct", "collisions", "%", _pct(lambda lg: lg.outcome == COLLISION), figure=True,
           doc="episodes ending in a collision"),
    Metric("category_a_pct", "Cat. A", "%", _pct(lambda lg: lg.category == CAT_A), doc="wall / obstacle"),
    Metric("category_b_pct", "Cat. B", "%", _pct(lambda lg: lg.category == CAT_B), figure=True,
           doc="hit a robot parked on a goal (the allocation failure)"),
    Metric("category_c_pct", "Cat. C", "%", _pct(lambda lg: lg.category == CAT_C), doc="two moving robots"),
    Metric("timeout_pct", "timeouts", "%", _pct(lambda lg: lg.outcome == TIMEOUT), figure=True,
           doc="episodes reaching T_max"),
    Metric("extra_time_s", "extra time", "s", _extra_time, figure=True, quick=False,
           doc="arrival time minus straight-line time at v_max, per robot that reached a goal"),
    Metric("extra_distance_m", "extra dist.", "m", _extra_distance, figure=True, quick=False,
           doc="path length minus the straight-line reference, per robot that reached a goal"),
    Metric("extra_time_paper_s", "extra time (paper's def.)", "s", _extra_literal("time"), quick=False,
           doc="as extra_time_s, against |goal - start| / v_max: the paper's literal definition"),
    Metric("extra_distance_paper_m", "extra dist. (paper's def.)", "m", _extra_literal("distance"), quick=False,
           doc="as extra_distance_m, against |goal - start|: the paper's literal definition"),
    Metric("average_speed_ratio", "avg speed / v_max", "", _speed, figure=True, quick=False,
           doc="path length / arrival time / v_max, per robot that reached a goal"),
    Metric("makespan_s", "makespan", "s", _makespan, quick=False,
           doc="last arrival time of a successful episode"),
    Metric("tai", "TAI", "", _tai_b, finish=_tai_finish, figure=True,
           doc="Eq. 14: (N_i - 1)/(N_g - 1) x (1 - N_B / N_episodes)"),
):
    register_metric(_m)


def metric_names() -> tuple[str, ...]:
    return tuple(METRICS)


def per_episode_terms(log: EpisodeLog, v_max: float, goal_radius: float = 0.2, n_goals_input: int | None = None
                      ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(num_e, den_e) per metric (before ``finish``), each of shape (E,)."""
    ctx = MetricContext(v_max, goal_radius, n_goals_input or log.n_goals, log.n_goals)
    return {name: m.per_episode(log, ctx) for name, m in METRICS.items()}


def _ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1.0), np.nan)


def sequence_ids(log: EpisodeLog) -> np.ndarray:
    """Goal sequence (E,) of every episode: the episodes of one world that repeat one goal set
    (the E_g rule, Sec. 5.1) form a sequence; numbered in the order of their first episode in the
    log, so with no repeats sequence e is episode e. Repeats of a failing goal set are strongly
    correlated, so the bootstrap resamples sequences, not episodes. (A new draw of the very same
    goal set right after the old one is merged with it: a slightly wider interval, never a
    narrower one.)"""
    E = log.n_episodes
    order = np.lexsort((log.start_step, log.env))
    raw = np.empty(E, np.int64)
    c, prev = -1, None
    for i in order:
        key = (int(log.env[i]), log.goals[i].tobytes())
        if key != prev:
            c += 1
        raw[i], prev = c, key
    first = np.full(c + 1, E, np.int64)
    np.minimum.at(first, raw, np.arange(E))
    rank = np.empty(c + 1, np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(c + 1)
    return rank[raw]


def compute_metrics(log: EpisodeLog, v_max: float, n_goals_input: int, n_boot: int = 2000, seed: int = 0,
                    goal_radius: float = 0.2) -> dict[str, float | list[float]]:
    """Every registered metric and its ``<name>_ci95`` interval (see module doc). ``v_max`` in m/s."""
    E = log.n_episodes
    out: dict[str, float | list[float]] = {}
    if E == 0:
        for m in METRICS:
            out[m], out[f"{m}_ci95"] = float("nan"), [float("nan"), float("nan")]
        return out
    ctx = MetricContext(v_max, goal_radius, n_goals_input, log.n_goals)
    rng = np.random.default_rng(seed)
    seq = sequence_ids(log)
    C = int(seq.max()) + 1
    weights = rng.multinomial(C, np.full(C, 1.0 / C), size=n_boot).astype(np.float64)  # (R, C)
    for name, metric in METRICS.items():
        num, den = metric.per_episode(log, ctx)
        point = _ratio(np.array(num.sum()), np.array(den.sum()))
        num_c, den_c = np.bincount(seq, num, C), np.bincount(seq, den, C)  # sums per goal sequence
        boot = _ratio(weights @ num_c, weights @ den_c)
        if metric.finish is not None:
            point, boot = metric.finish(point, ctx), metric.finish(boot, ctx)
        point = float(point)
        out[name] = point
        ok = boot[np.isfinite(boot)]
        out[f"{name}_ci95"] = ([float(np.percentile(ok, 2.5)), float(np.percentile(ok, 97.5))]
                               if ok.size and math.isfinite(point) else [float("nan"), float("nan")])
    return out
