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
import zipfile
import zlib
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


MAX_ARCHIVE_BYTES = 8 * 2**30  # uncompressed bytes an .npz of episodes may declare (a zip bomb is refused)
CSV_REQUIRED = ("episode", *EPISODE_FIELDS, "robot", "start_x", "start_y", "start_yaw", "goal_x", "goal_y",
                *ROBOT_FIELDS, "final_x", "final_y")


def _csv_rows(path: Path) -> tuple[list[str], list[dict[str, str]], int]:
    """The header, rows and robot count of ``episodes.csv``, checked whole: every required column,
    no short or long row (a truncated file), robots 0..N-1 on the rows of each episode in turn."""
    if not path.is_file():
        raise ValueError(f"{path}: missing" if not path.exists() else f"{path}: not a regular file")
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            header = list(reader.fieldnames or [])
            rows = list(reader)
    except (OSError, ValueError, csv.Error) as err:  # UnicodeDecodeError is a ValueError
        raise ValueError(f"{path}: not a readable episode log ({err})") from None
    missing = [c for c in CSV_REQUIRED if c not in header]
    if missing:
        raise ValueError(f"{path}: not an episode log: no column {', '.join(missing[:4])}"
                         f"{', ...' if len(missing) > 4 else ''}")
    for k, r in enumerate(rows):
        if None in r or any(v is None for v in r.values()):
            raise ValueError(f"{path}: row {k + 2} has {'more' if None in r else 'fewer'} fields than the header "
                             "(a truncated or edited file)")
    try:
        robots = [int(r["robot"]) for r in rows]
        episodes = [int(r["episode"]) for r in rows]
    except ValueError as err:
        raise ValueError(f"{path}: a robot or episode number is not an integer ({err})") from None
    n = 1 + max(robots, default=0)
    if len(rows) % n or robots != [k % n for k in range(len(rows))] or episodes != [k // n for k in
                                                                                    range(len(rows))]:
        raise ValueError(f"{path}: its rows are not robots 0..{n - 1} of episodes 0, 1, ... in turn "
                         f"({len(rows)} rows; a truncated or edited file)")
    return header, rows, n


def _world_beside(path: Path) -> dict[str, Any]:
    """``world.json`` beside ``path`` (the default world when there is none), checked to be an object."""
    world_file = path.with_name("world.json")
    if not world_file.exists():
        return dict(DEFAULT_WORLD)
    try:
        world = json.loads(world_file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as err:
        raise ValueError(f"{world_file}: not readable JSON ({err})") from None
    if not isinstance(world, dict):
        raise ValueError(f"{world_file}: expected a JSON object, got {type(world).__name__}")
    return world


def read_episode_csv(path: str | Path) -> EpisodeLog:
    """An :class:`EpisodeLog` (without paths) from ``episodes.csv``, e.g. for ``mrtanav compare``;
    the world and the reward-term names come from ``world.json`` beside it when present. A missing,
    truncated or edited file is refused with one line naming it (ValueError)."""
    path = Path(path)
    header, rows, n = _csv_rows(path)
    world = _world_beside(path)
    try:
        return _parse_rows(header, rows, n, world)
    except KeyError as err:
        raise ValueError(f"{path}: not a whole episode log (an unknown outcome or category {err}; known: "
                         f"{', '.join([*OUTCOME_NAMES.values(), *CATEGORY_NAMES.values()])})") from None
    except (ValueError, TypeError, IndexError) as err:
        raise ValueError(f"{path}: not a whole episode log ({type(err).__name__}: {err})") from None


def _parse_rows(header: list[str], rows: list[dict[str, str]], n: int, world: dict[str, Any]) -> EpisodeLog:
    """The :class:`EpisodeLog` of the rows :func:`_csv_rows` checked (KeyError: an unknown name)."""
    terms = tuple(h[len("return_"):] for h in header if h.startswith("return_"))
    extra_goals = sorted({int(h[4:].split("_")[0]) for h in header if h.startswith("goal") and h[4:5].isdigit()})
    E = len(rows) // n
    out_code = {v: k for k, v in OUTCOME_NAMES.items()}
    cat_code = {v: k for k, v in CATEGORY_NAMES.items()}
    outcome, category = out_code.__getitem__, cat_code.__getitem__  # an unknown name: KeyError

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
        length=lengths, time_s=per_ep("time_s", float), outcome=per_ep("outcome", outcome),
        category=per_ep("category", category), combo=per_ep("combo", int),
        start=per_robot(("start_x", "start_y", "start_yaw"), float), goals=goals,
        goal=per_robot(("goal",), int), arrival_time_s=per_robot(("arrival_time_s",), num),
        distance_m=per_robot(("distance_m",), float), robot_category=per_robot(("robot_category",), category),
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


def read_npz(path: str | Path, required: tuple[str, ...], what: str = "an episode archive") -> dict[str, np.ndarray]:
    """Every array of the ``.npz`` at ``path``, read whole (each member's checksum verified) without
    unpickling; one line (ValueError) naming the file when it is missing, not a zip archive (e.g.
    truncated), declares more than :data:`MAX_ARCHIVE_BYTES` uncompressed, holds a damaged or
    pickled member, or lacks one of ``required``."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: missing" if not path.exists() else f"{path}: not a regular file")
    try:
        with zipfile.ZipFile(path) as zf:
            declared = sum(i.file_size for i in zf.infolist())
    except (OSError, zipfile.BadZipFile, ValueError) as err:
        raise ValueError(f"{path}: not {what} (not a whole .npz archive: {err}; truncated or another kind of "
                         "file)") from None
    if declared > MAX_ARCHIVE_BYTES:
        raise ValueError(f"{path}: declares {declared:,} uncompressed bytes, more than the {MAX_ARCHIVE_BYTES:,} "
                         f"{what} may hold")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as err:
        raise ValueError(f"{path}: a damaged member ({type(err).__name__}: {err})") from None
    missing = [k for k in required if k not in arrays]
    if missing:
        raise ValueError(f"{path}: not {what}: no array {', '.join(missing)}")
    return arrays


def split_offsets(lengths: np.ndarray, paths: np.ndarray, terms: np.ndarray, n_robots: int, n_terms: int | None,
                  where: str | Path) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per-episode paths ((L + 1, N, 3) each) and reward terms ((L, N, T) each) from their
    concatenations and the lengths L, checked to fit together (ValueError naming ``where``)."""
    if lengths.ndim != 1 or lengths.dtype.kind not in "iu" or (lengths < 0).any():
        raise ValueError(f"{where}: the episode lengths are not non-negative integers")
    if paths.ndim != 3 or paths.shape[1:] != (n_robots, 3) or terms.ndim != 3 or terms.shape[1] != n_robots \
            or (n_terms is not None and terms.shape[2] != n_terms):
        raise ValueError(f"{where}: paths {paths.shape} and reward terms {terms.shape} do not fit {n_robots} robots"
                         + (f" and {n_terms} reward terms" if n_terms is not None else ""))
    if int(lengths.sum()) != len(terms) or int((lengths + 1).sum()) != len(paths):
        raise ValueError(f"{where}: {len(lengths)} episodes of {int(lengths.sum())} steps in all, but {len(terms)} "
                         f"steps of reward terms and {len(paths)} poses of paths (a damaged or edited file)")
    if not len(lengths):
        return [], []
    return list(np.split(paths, np.cumsum(lengths + 1)[:-1])), list(np.split(terms, np.cumsum(lengths)[:-1]))


def read_trajectories(path: str | Path, n_episodes: int, n_robots: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The per-episode paths and reward terms of ``trajectories.npz`` (:meth:`EpisodeLog.write_trajectories`),
    checked against the log it belongs to (``n_episodes``, ``n_robots``): ValueError naming the file."""
    z = read_npz(path, ("lengths", "paths", "terms"), "an evaluation's trajectories")
    if len(z["lengths"]) != n_episodes:
        raise ValueError(f"{path}: {len(z['lengths'])} episodes, but its episode log has {n_episodes}")
    return split_offsets(z["lengths"], z["paths"], z["terms"], n_robots, None, path)


LOG_ARRAYS = tuple(f.name for f in fields(EpisodeLog) if f.name not in ("n_robots", "dt", "paths", "terms",
                                                                         "reward_terms", "world", "obstacles",
                                                                         "obstacle_boxes"))
PER_ROBOT = ("start", "goals", "goal", "arrival_time_s", "distance_m", "robot_category", "final", "returns")


def _meta(z: dict[str, np.ndarray], path: Path) -> dict[str, Any]:
    """The metadata :func:`save_log` stored, checked (ValueError naming ``path``)."""
    try:
        meta = json.loads(z["meta"].tobytes().decode("utf-8"))
    except ValueError as err:
        raise ValueError(f"{path}: its metadata is not JSON ({err})") from None
    ok = isinstance(meta, dict) and isinstance(meta.get("n_robots"), int) and meta["n_robots"] > 0 \
        and isinstance(meta.get("dt"), (int, float)) and isinstance(meta.get("world"), dict) \
        and isinstance(meta.get("reward_terms"), list) and all(isinstance(t, str) for t in meta["reward_terms"])
    if not ok:
        raise ValueError(f"{path}: its metadata lacks n_robots, dt, reward_terms or world")
    return meta


def load_log(path: str | Path) -> EpisodeLog:
    """The :class:`EpisodeLog` :func:`save_log` wrote (``allow_pickle`` stays off), checked whole:
    every array present, one entry per episode (and robot) each, paths and terms fitting their
    lengths; ValueError naming the file otherwise."""
    path = Path(path)
    z = read_npz(path, ("meta", "term_lengths", "all_paths", "all_terms", *LOG_ARRAYS))
    meta = _meta(z, path)
    n, E = meta["n_robots"], len(z["outcome"])
    for name in LOG_ARRAYS:
        a, robots = z[name], name in PER_ROBOT
        fits = a.ndim >= 2 and (a.shape[1] == n or (name == "goals" and a.shape[1] > n))  # G >= N goals
        if a.ndim == 0 or len(a) != E or (robots and not fits):
            raise ValueError(f"{path}: array {name} has shape {z[name].shape}; {E} episodes of {n} robots expected")
    if len(z["term_lengths"]) not in (0, E):
        raise ValueError(f"{path}: paths of {len(z['term_lengths'])} episodes, but {E} episodes")
    paths, terms = split_offsets(z["term_lengths"], z["all_paths"], z["all_terms"], n, len(meta["reward_terms"]),
                                 path)
    arrays = {k: z[k] for k in (*LOG_ARRAYS, "obstacles", "obstacle_boxes") if k in z}
    return EpisodeLog(n_robots=n, dt=float(meta["dt"]), **arrays, paths=paths, terms=terms,
                      reward_terms=tuple(meta["reward_terms"]), world=meta["world"])
