"""What the test protocol keeps of each world's episodes (:class:`EpisodeRecorder`).

The protocol (:mod:`mrtanav.eval.protocol`) steps B worlds; the recorder holds the path and the
per-step reward terms of each world's current episode only (streamed out into a record when it
ends, so memory does not grow with ``sim_hours``) and, at the end, assembles the counted records,
in start order, into an :class:`~mrtanav.eval.log.EpisodeLog`.
"""

from __future__ import annotations

import numpy as np

from mrtanav.eval.log import EpisodeLog


class EpisodeRecorder:
    """Path buffers of B worlds' current episodes and the records of those that ended.

    ``poses[k, e]`` is the pose after step k of world e's episode (0 = its start), ``terms[k - 1, e]``
    the reward terms of that step; ``ep_start[e]`` the global step at which the episode began."""

    def __init__(self, num_envs: int, n_robots: int, max_steps: int, term_names: tuple[str, ...],
                 start_poses: np.ndarray):
        length = max_steps + 2
        self.n_robots, self.term_names = n_robots, term_names
        self.poses = np.zeros((length, num_envs, n_robots, 3), np.float32)
        self.terms = np.zeros((length, num_envs, n_robots, len(term_names)), np.float32)
        self.poses[0] = start_poses
        self.ep_start = np.zeros(num_envs, np.int64)
        self.every = np.arange(num_envs)
        self.records: list[dict[str, np.ndarray]] = []

    def elapsed(self, step: int, dt: float) -> np.ndarray:
        """(B,) simulated seconds each world's current episode has run at global ``step``."""
        return (step - self.ep_start) * dt

    def after_step(self, step: int, poses: np.ndarray, step_terms: np.ndarray) -> np.ndarray:
        """Store global ``step``'s poses (B, N, 3) and reward terms (B, N, T); returns (B,) the
        steps each world is into its episode."""
        k = step - self.ep_start  # <= max_steps
        self.terms[k - 1, self.every] = step_terms
        self.poses[k, self.every] = poses
        return k

    def keep(self, ep: dict[str, np.ndarray], j: int, e: int, k: int) -> int:
        """Record world ``e``'s episode that just ended after ``k`` steps (``ep``: the driver's
        episode info, ``j`` its row there); returns the record's index."""
        self.records.append(_record(ep, j, e, self.ep_start[e], self.poses[:k + 1, e], self.terms[:k, e],
                                    self.term_names))
        return len(self.records) - 1

    def restart(self, idx: np.ndarray, step: int, start_poses: np.ndarray) -> None:
        """Worlds ``idx`` begin their next episode at global ``step`` from ``start_poses``."""
        self.ep_start[idx] = step
        self.poses[0, idx] = start_poses  # the next episode's path starts at its start pose

    def log(self, counted: list[int], dt: float, world: dict, n_goals: int) -> EpisodeLog:
        """The log of the ``counted`` records (indices), in start order."""
        return _assemble([self.records[i] for i in counted], self.n_robots, dt, self.term_names, world, n_goals)


def _record(ep: dict[str, np.ndarray], j: int, e: int, start_step: int, path: np.ndarray, terms: np.ndarray,
            term_names: tuple[str, ...]) -> dict[str, np.ndarray]:
    path = path.copy()
    return {
        "env": np.int64(e), "start_step": np.int64(start_step), "length": ep["length"][j],
        "time_s": ep["time_s"][j], "outcome": ep["outcome"][j], "category": ep["category"][j],
        "combo": ep["combo"][j], "start": ep["start"][j], "goals": ep["goals"][j], "goal": ep["goal"][j],
        "arrival_time_s": ep["arrival_time_s"][j], "distance_m": ep["distance_m"][j],
        "robot_category": ep["robot_category"][j], "final": path[-1],
        "returns": np.stack([ep[f"return_{k}"][j] for k in term_names], -1),
        "path": path, "terms": terms.copy(),
        **({"obstacles": ep["obstacles"][j]} if "obstacles" in ep else {}),
        **({"obstacle_boxes": ep["obstacle_boxes"][j]} if "obstacle_boxes" in ep else {}),
    }


def _assemble(records: list[dict[str, np.ndarray]], n: int, dt: float, term_names: tuple[str, ...],
              world: dict, g: int) -> EpisodeLog:
    order = sorted(range(len(records)), key=lambda i: (int(records[i]["start_step"]), int(records[i]["env"])))
    recs = [records[i] for i in order]

    def col(key: str, shape: tuple[int, ...], dtype) -> np.ndarray:
        if not recs:
            return np.zeros((0, *shape), dtype)
        return np.stack([np.asarray(r[key], dtype) for r in recs])

    return EpisodeLog(
        n_robots=n, dt=dt, env=col("env", (), np.int64), start_step=col("start_step", (), np.int64),
        length=col("length", (), np.int64), time_s=col("time_s", (), np.float64),
        outcome=col("outcome", (), np.int64), category=col("category", (), np.int64),
        combo=col("combo", (), np.int64), start=col("start", (n, 3), np.float64),
        goals=col("goals", (g, 2), np.float64), goal=col("goal", (n,), np.int64),
        arrival_time_s=col("arrival_time_s", (n,), np.float64), distance_m=col("distance_m", (n,), np.float64),
        robot_category=col("robot_category", (n,), np.int64), final=col("final", (n, 3), np.float64),
        returns=col("returns", (n, len(term_names)), np.float64),
        paths=[r["path"] for r in recs], terms=[r["terms"] for r in recs], reward_terms=tuple(term_names),
        world=world, obstacles=col("obstacles", (0, 3), np.float64) if recs and "obstacles" in recs[0] else None,
        obstacle_boxes=col("obstacle_boxes", (0, 4), np.float64) if recs and "obstacle_boxes" in recs[0] else None,
    )
