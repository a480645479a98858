"""The episode log an evaluation produces: one record per episode and robot, plus paths.

Arrays are numpy (CPU), leading dimension E (episodes) or (E, N) (episodes x robots). The
log is written as ``episodes.csv`` (one row per robot-episode), ``trajectories.npz`` (paths and
per-step reward terms, plain arrays: no pickle) and ``world.json`` (the world that was
simulated: arena, boxes, circles, movers, goal radius, robot radius, the reward-term names), so
that figures and the replay draw what was simulated.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import IO, Any

import numpy as np

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.env.rules import CATEGORY_NAMES
from mrtanav.utils.config import to_dict
from mrtanav.utils.files import atomic_path, atomic_write, json_safe, write_json

PAPER_TERMS = ("r_d", "r_col", "r_o", "r_t")


def world_of(scenario: ScenarioConfig) -> dict[str, Any]:
    """The simulated world as plain data (what ``world.json`` holds)."""
    g = scenario.geometry
    return {"arena": to_dict(g.arena), "boxes": to_dict(g.boxes), "circles": to_dict(g.circles),
            "movers": to_dict(g.movers), "goal_radius": scenario.task.goal_radius, "robot_radius": scenario.task.R,
            "body_radius": scenario.robot.body_radius, "n_robots": scenario.n_robots, "n_goals": scenario.G,
            "random_obstacles": scenario.obstacles.count}


DEFAULT_WORLD = {"arena": {"xmin": -1.85, "xmax": 1.85, "ymin": -1.85, "ymax": 1.85, "wall_thickness": 0.15},
                 "boxes": [], "circles": [], "movers": [], "goal_radius": 0.2, "robot_radius": 0.2}

EPISODE_FIELDS = ("env", "start_step", "length", "time_s", "outcome", "category", "combo")
ROBOT_FIELDS = ("goal", "arrival_time_s", "distance_m", "robot_category")


@dataclass
class EpisodeLog:
    """Finished episodes of one evaluation (see module doc)."""

    n_robots: int
    dt: float
    env: np.ndarray  # (E,) environment index
    start_step: np.ndarray  # (E,) global step at which the episode started
    length: np.ndarray  # (E,) steps
    time_s: np.ndarray  # (E,) simulated seconds
    outcome: np.ndarray  # (E,) SUCCESS / COLLISION / TIMEOUT
    category: np.ndarray  # (E,) episode collision category (0 none, 1 A, 2 B, 3 C)
    combo: np.ndarray  # (E,) goal-table pair index (-1 for non-table goals)
    start: np.ndarray  # (E, N, 3) start poses
    goals: np.ndarray  # (E, N, 2) goal positions
    goal: np.ndarray  # (E, N) index of the goal a robot parked on, -1 if none
    arrival_time_s: np.ndarray  # (E, N) NaN if not reached
    distance_m: np.ndarray  # (E, N) path length
    robot_category: np.ndarray  # (E, N) the robot's own collision category
    final: np.ndarray  # (E, N, 3) last poses (collision locations for robot_category > 0)
    returns: np.ndarray  # (E, N, T) episode sums of the reward terms
    paths: list[np.ndarray] = field(default_factory=list)  # per episode (L + 1, N, 3), start first
    terms: list[np.ndarray] = field(default_factory=list)  # per episode (L, N, T) reward terms per step
    reward_terms: tuple[str, ...] = PAPER_TERMS  # names of the T reward terms (the task's)
    world: dict[str, Any] = field(default_factory=lambda: dict(DEFAULT_WORLD))  # see world_of
    obstacles: np.ndarray | None = None  # (E, C, 3) random obstacles of each episode, if any
    obstacle_boxes: np.ndarray | None = None  # (E, M, 4) random boxes of each episode, if any

    @property
    def n_episodes(self) -> int:
        return int(self.outcome.shape[0])

    @property
    def n_goals(self) -> int:
        """G (goals per episode)."""
        return int(self.goals.shape[1]) if self.goals.ndim == 3 else self.n_robots

    @property
    def reached(self) -> np.ndarray:
        return self.goal >= 0

    def reached_goal_xy(self) -> np.ndarray:
        """(E, N, 2) position of the goal each robot parked on (NaN if none)."""
        idx = np.clip(self.goal, 0, None)
        xy = np.take_along_axis(self.goals, idx[..., None].repeat(2, -1), axis=1)
        return np.where(self.reached[..., None], xy, np.nan)

    def csv_header(self) -> list[str]:
        extra = [f"goal{k}_{c}" for k in range(self.n_robots, self.n_goals) for c in "xy"]
        return ["episode", *EPISODE_FIELDS, "robot", "start_x", "start_y", "start_yaw", "goal_x", "goal_y",
                *ROBOT_FIELDS, "final_x", "final_y", *(f"return_{k}" for k in self.reward_terms), "final_yaw", *extra]

    def write_csv(self, path: str | Path) -> None:
        """One row per robot-episode; ``goal_x``/``goal_y`` is goal i of the episode on robot i's row
        and, when G > N, the other goals are in ``goal<k>_x``/``goal<k>_y`` on every row."""
        def write(fh: IO[str]) -> None:
            w = csv.writer(fh)
            w.writerow(self.csv_header())
            for e in range(self.n_episodes):
                head = [e, int(self.env[e]), int(self.start_step[e]), int(self.length[e]), f"{self.time_s[e]:.1f}",
                        OUTCOME_NAMES[int(self.outcome[e])], CATEGORY_NAMES[int(self.category[e])],
                        int(self.combo[e])]
                extra = [f"{v:.4f}" for v in self.goals[e, self.n_robots:].ravel()]
                for i in range(self.n_robots):
                    arr = self.arrival_time_s[e, i]
                    w.writerow(head + [i, *(f"{v:.4f}" for v in self.start[e, i]),
                                       *(f"{v:.4f}" for v in self.goals[e, i]),
                                       int(self.goal[e, i]), "" if np.isnan(arr) else f"{arr:.1f}",
                                       f"{self.distance_m[e, i]:.4f}", CATEGORY_NAMES[int(self.robot_category[e, i])],
                                       *(f"{v:.4f}" for v in self.final[e, i, :2]),
                                       *(f"{v:.4f}" for v in self.returns[e, i]), f"{self.final[e, i, 2]:.4f}",
                                       *extra])

        atomic_write(path, write, newline="")

    def write_world(self, path: str | Path) -> None:
        write_json(path, {**self.world, "reward_terms": list(self.reward_terms)})

    def write_trajectories(self, path: str | Path) -> None:
        """Paths and reward terms, concatenated with offsets (``np.load`` needs no pickle)."""
        lengths = np.array([len(t) for t in self.terms], dtype=np.int64)
        extra = {} if self.obstacles is None else {"obstacles": self.obstacles}
        if self.obstacle_boxes is not None:
            extra["obstacle_boxes"] = self.obstacle_boxes
        with atomic_path(path, suffix=".npz") as tmp:
            np.savez_compressed(tmp, lengths=lengths,
                                paths=np.concatenate(self.paths) if self.paths else np.zeros((0, self.n_robots, 3)),
                                terms=np.concatenate(self.terms) if self.terms else
                                np.zeros((0, self.n_robots, len(self.reward_terms))), **extra)


def read_episode_csv(path: str | Path) -> EpisodeLog:
    """An :class:`EpisodeLog` (without paths) from ``episodes.csv``, e.g. for ``mrtanav compare``;
    the world and the reward-term names come from ``world.json`` beside it when present."""
    from mrtanav.env.episode import OUTCOME_NAMES as ON

    path = Path(path)
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        header = list(reader.fieldnames or [])
        rows = list(reader)
    world_file = path.with_name("world.json")
    world = json.loads(world_file.read_text()) if world_file.is_file() else dict(DEFAULT_WORLD)
    terms = tuple(h[len("return_"):] for h in header if h.startswith("return_"))
    extra_goals = sorted({int(h[4:].split("_")[0]) for h in header if h.startswith("goal") and h[4:5].isdigit()})
    n = 1 + max((int(r["robot"]) for r in rows), default=0)
    E = len(rows) // n
    out_code = {v: k for k, v in ON.items()}
    cat_code = {v: k for k, v in CATEGORY_NAMES.items()}

    def per_ep(key, conv):
        return np.array([conv(rows[e * n][key]) for e in range(E)])

    def per_robot(keys, conv):
        return np.array([[[conv(rows[e * n + i][k]) for k in keys] for i in range(n)] for e in range(E)]).reshape(
            (E, n) + ((len(keys),) if len(keys) > 1 else ()))

    num = lambda s: float(s) if s != "" else float("nan")  # noqa: E731
    lengths = per_ep("length", int)
    dt = float(per_ep("time_s", float)[0] / lengths[0]) if E and lengths[0] else 0.2
    goals = per_robot(("goal_x", "goal_y"), float)
    if extra_goals:
        more = np.array([[[float(rows[e * n][f"goal{k}_{c}"]) for c in "xy"] for k in extra_goals] for e in range(E)])
        goals = np.concatenate([goals, more.reshape(E, len(extra_goals), 2)], 1)
    yaw = per_robot(("final_yaw",), float)[..., None] if "final_yaw" in header else np.zeros((E, n, 1))
    return EpisodeLog(
        n_robots=n, dt=round(dt, 6), env=per_ep("env", int), start_step=per_ep("start_step", int),
        length=per_ep("length", int), time_s=per_ep("time_s", float), outcome=per_ep("outcome", out_code.get),
        category=per_ep("category", cat_code.get), combo=per_ep("combo", int),
        start=per_robot(("start_x", "start_y", "start_yaw"), float), goals=goals,
        goal=per_robot(("goal",), int), arrival_time_s=per_robot(("arrival_time_s",), num),
        distance_m=per_robot(("distance_m",), float), robot_category=per_robot(("robot_category",), cat_code.get),
        final=np.concatenate([per_robot(("final_x", "final_y"), float), yaw], -1),
        returns=per_robot(tuple(f"return_{k}" for k in terms), float).reshape(E, n, len(terms)),
        reward_terms=terms, world={k: v for k, v in world.items() if k != "reward_terms"},
    )


def concat_logs(logs: list[EpisodeLog]) -> EpisodeLog:
    """One log holding the episodes of several evaluations (e.g. seeds) of the same setting, in order."""
    if not logs:
        raise ValueError("concat_logs needs at least one log")
    first = logs[0]
    if any(lg.n_robots != first.n_robots or lg.dt != first.dt or lg.n_goals != first.n_goals
           or lg.reward_terms != first.reward_terms for lg in logs):
        raise ValueError("logs to pool must share the number of robots and goals, dt and the reward terms")
    skip = ("n_robots", "dt", "paths", "terms", "reward_terms", "world", "obstacles", "obstacle_boxes")
    arrays = {f.name: np.concatenate([getattr(lg, f.name) for lg in logs]) for f in fields(EpisodeLog)
              if f.name not in skip}
    obstacles = (np.concatenate([lg.obstacles for lg in logs]) if all(lg.obstacles is not None for lg in logs)
                 else None)
    boxes = (np.concatenate([lg.obstacle_boxes for lg in logs]) if all(lg.obstacle_boxes is not None for lg in logs)
             else None)
    return EpisodeLog(n_robots=first.n_robots, dt=first.dt, **arrays,
                      paths=[p for lg in logs for p in lg.paths], terms=[t for lg in logs for t in lg.terms],
                      reward_terms=first.reward_terms, world=first.world, obstacles=obstacles,
                      obstacle_boxes=boxes)


def save_log(log: EpisodeLog, path: str | Path) -> None:
    """Every field of ``log`` in one ``.npz`` (arrays only: read back without unpickling), exactly,
    e.g. so that a stopped comparison keeps the evaluations it finished (:func:`load_log`)."""
    arrays = {f.name: getattr(log, f.name) for f in fields(EpisodeLog)
              if isinstance(getattr(log, f.name), np.ndarray)}
    lengths = np.array([len(t) for t in log.terms], dtype=np.int64)
    meta = {"n_robots": log.n_robots, "dt": log.dt, "reward_terms": list(log.reward_terms), "world": log.world}
    with atomic_path(path, suffix=".npz") as tmp:
        np.savez_compressed(
            tmp, **arrays, term_lengths=lengths, meta=np.frombuffer(json.dumps(json_safe(meta)).encode(), np.uint8),
            all_paths=np.concatenate(log.paths) if log.paths else np.zeros((0, log.n_robots, 3)),
            all_terms=np.concatenate(log.terms) if log.terms else np.zeros((0, log.n_robots, len(log.reward_terms))))


def load_log(path: str | Path) -> EpisodeLog:
    """The :class:`EpisodeLog` :func:`save_log` wrote (``allow_pickle`` stays off)."""
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(bytes(z["meta"]).decode())
        lengths = z["term_lengths"]
        cut = np.cumsum(lengths)[:-1]
        path_cut = np.cumsum(lengths + 1)[:-1]
        terms = list(np.split(z["all_terms"], cut)) if len(lengths) else []
        paths = list(np.split(z["all_paths"], path_cut)) if len(lengths) else []
        arrays = {f.name: z[f.name] for f in fields(EpisodeLog) if f.name in z.files}
    return EpisodeLog(n_robots=int(meta["n_robots"]), dt=float(meta["dt"]), **arrays, paths=paths, terms=terms,
                      reward_terms=tuple(meta["reward_terms"]), world=meta["world"])
