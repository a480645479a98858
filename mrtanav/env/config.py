"""Typed scenario config: world, robots, lidar, goals, episode rules, reward and observation.

A scenario is data (YAML under ``mrtanav/scenarios/`` or any path). :func:`load_scenario`
resolves a bundled name (``paper``, ``paper-test``, ``stage2``, ``dynamic``, ``random-N``) or a
path, applies flat overrides (``lidar_noise_std=0.0``, ``T_max=60``, ``n_robots=3``) and
validates every key.
"""

from __future__ import annotations

import dataclasses
import math
import re
import typing
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from mrtanav.sim.config import GeometryConfig, LidarConfig, RobotConfig
from mrtanav.utils.config import ConfigError, from_dict, spec, to_dict
from mrtanav.utils.files import check_in_path
from mrtanav.utils.yamlio import parse_yaml, read_yaml_file


@dataclass(frozen=True)
class TaskConfig:
    """Episode rules (paper Sec. 3, Eq. 7-10; Table 2). Thresholds: goal reached when the
    distance to a goal is < ``goal_radius``; wall/obstacle collision when the robot centre is
    within ``wall_factor * R`` of a surface (Eq. 8); robot-robot when centres are <= ``robot_factor
    * R`` apart (Eq. 9)."""

    R: float = spec(0.2, range=(0.01, 2.0))
    goal_radius: float = spec(0.2, range=(0.0, 5.0))
    wall_factor: float = spec(1.1, range=(0.0, 10.0))
    robot_factor: float = spec(2.0, range=(0.0, 10.0))
    T_max: float = spec(120.0, range=(0.2, 1e6))
    dt: float = spec(0.2, range=(0.001, 10.0), doc="control period (5 Hz)")
    K: int = spec(17, range=(2, 1001), doc="classes per action head, Eq. 3-4")
    collision_ends: str = spec("episode", choices=("episode", "robot"),
                               doc="a collision ends the episode (paper), or only the colliding robot's trajectory: "
                                   "it stops where it is and the others go on (Long et al.; a training option, "
                                   "docs/fidelity.md)")


@dataclass(frozen=True)
class RewardConfig:
    """Reward constants, Eq. (5)-(13) and Table 2, plus the authors' code choices (docs/authors-code.md 6).

    ``D`` normalises distances in r_d and r_o as the authors do (hypot(5, 5)/2 = 3.5355 m);
    ``r_d_clip`` bounds the progress term (authors: +-10; null = no clip); ``d_oth_min`` floors the
    distance inside log10 of r_o (Eq. 12 is -inf at 0); ``r_o_normalized`` false applies Eq. 12 to
    metres as printed in the paper.
    """

    r_terminal: float = spec(15.0, range=(0.0, 1e6))
    w_g: float = spec(200.0, range=(0.0, 1e6))
    w_oth1: float = spec(3.5)
    w_oth2: float = spec(3.409)
    w_t: float = spec(-5.0)
    D: float = spec(3.5355, range=(1e-6, 1e6))
    r_d_clip: float | None = spec(10.0, range=(0.0, 1e9))
    r_o_normalized: bool = spec(True)
    d_oth_min: float = spec(0.01, range=(1e-9, 1e3))
    r_o_max: float | None = spec(None, range=(-1e6, 1e6), doc="cap on r_o per step; null = none (paper)")
    progress_goal: str = spec("nearest", choices=("nearest", "nearest_free"),
                              doc="goal of r_d's progress: the nearest goal (paper), or the nearest goal no "
                                  "parked robot holds (any-N recipe; docs/fidelity.md)")


@dataclass(frozen=True)
class ObservationConfig:
    """Observation (Sec. 4.1.1): ``q`` stacked frames; normalisation as the authors' code
    (distance / 3.5355, heading / pi, lidar / 3.5)."""

    q: int = spec(5, range=(1, 100))
    dist_norm: float = spec(3.5355, range=(1e-6, 1e6))
    heading_norm: float = spec(math.pi, range=(1e-6, 1e6))
    lidar_norm: float = spec(3.5, range=(1e-6, 1e6))


@dataclass(frozen=True)
class StartConfig:
    """Robot start poses: ``fixed`` (``poses`` = [x, y, yaw] per robot) or ``random`` (redrawn every
    episode with ``min_separation`` between robots and ``wall_clearance`` to every surface). ``parked``
    robots start parked on goals (an endgame curriculum, docs/results/distil/legs.md leg 21)."""

    mode: str = spec("fixed", choices=("fixed", "random"))
    poses: list[tuple[float, float, float]] = spec(default_factory=list)
    min_separation: float = spec(0.6, range=(0.0, 10.0))
    wall_clearance: float = spec(0.35, range=(0.0, 10.0))
    parked: int = spec(0, range=(0, 1023), doc="mode `random`: robots that start parked on a goal, the episode "
                                                "begun in its endgame (training; 0 in every bundled scenario)")
    parked_offset: float = spec(0.17, range=(0.0, 5.0), doc="m: their distance from the goal's centre (< goal_radius)")


@dataclass(frozen=True)
class GoalConfig:
    """Goal schedule (Sec. 5.1). ``table``: goal k takes ``candidates[k][combos[c][k]]`` for a combo
    c drawn uniformly (the authors' index pairs); ``fixed``: ``positions``; ``random``: N goals
    anywhere free, ``min_separation`` apart, ``min_start_distance`` from every start. New goals
    are drawn when every robot reached a unique goal or after ``E_g`` episodes."""

    mode: str = spec("table", choices=("table", "fixed", "random"))
    candidates: list[list[tuple[float, float]]] = spec(default_factory=list)
    combos: list[list[int]] = spec(default_factory=list)
    positions: list[tuple[float, float]] = spec(default_factory=list)
    E_g: int = spec(50, range=(1, 10**9))
    min_separation: float = spec(0.5, range=(0.0, 10.0))
    min_start_distance: float = spec(0.5, range=(0.0, 10.0))
    wall_clearance: float = spec(0.3, range=(0.0, 10.0))
    edge_bias: float = spec(0.0, range=(0.0, 1.0),
                            doc="random mode: fraction of goal draws pushed toward the walls and corners")


@dataclass(frozen=True)
class ObstacleConfig:
    """Random static cylinders and axis-aligned boxes, redrawn with the goals (``count`` and
    ``boxes`` = 0: none). With ``reachable`` a layout is kept only if every start and goal lies in
    one free region (``mrtanav.env.reachability``); otherwise obstacles, goals and starts are drawn
    again, up to ``max_tries`` times."""

    count: int = spec(0, range=(0, 64), doc="random cylinders")
    radius_min: float = spec(0.1, range=(0.01, 2.0))
    radius_max: float = spec(0.2, range=(0.01, 2.0))
    clearance: float = spec(0.35, range=(0.0, 10.0), doc="from starts and goals to the surface")
    boxes: int = spec(0, range=(0, 64), doc="random axis-aligned boxes")
    box_half_min: float = spec(0.1, range=(0.01, 2.0), doc="m: smallest half side of a random box")
    box_half_max: float = spec(0.3, range=(0.01, 2.0), doc="m: largest half side of a random box")
    separation: float = spec(0.0, range=(0.0, 10.0), doc="m: extra distance between random obstacles' centres")
    reachable: bool = spec(False, doc="redraw layouts where a start or goal is cut off from the others")
    max_tries: int = spec(50, range=(1, 10_000))


@dataclass(frozen=True)
class RealismConfig:
    """Real-robot effects on the MRTA task's inputs and outputs (all off in the paper's scenarios).

    The robot's own acceleration limits are ``robot.lin_acc_max`` / ``robot.ang_acc_max`` and the
    lidar's lost readings ``lidar.dropout`` (simulator settings); ``<world>-realistic`` turns all of
    them on with the values and sources of ``docs/worlds.md``."""

    latency_steps: int = spec(0, range=(0, 10), doc="control periods between a command and its execution: "
                                                     "the robot runs the command issued this many steps earlier")
    pose_noise_std: float = spec(0.0, range=(0.0, 1.0), doc="m: Gaussian error of each robot's position as it "
                                                             "observes it (its goal frames, and so the others' o_o)")
    yaw_noise_std: float = spec(0.0, range=(0.0, 3.14), doc="rad: the same for its heading")


@dataclass(frozen=True)
class ScenarioConfig:
    """One MRTA scenario: everything an environment needs, validated on load."""

    name: str = spec("custom")
    description: str = spec("")
    n_robots: int = spec(2, range=(1, 128))
    n_goals: int | None = spec(None, range=(1, 256), doc="G goals (G >= n_robots); null = n_robots, as the paper")
    geometry: GeometryConfig = spec(default_factory=GeometryConfig)
    robot: RobotConfig = spec(default_factory=RobotConfig)
    lidar: LidarConfig = spec(default_factory=LidarConfig)
    task: TaskConfig = spec(default_factory=TaskConfig)
    reward: RewardConfig = spec(default_factory=RewardConfig)
    observation: ObservationConfig = spec(default_factory=ObservationConfig)
    starts: StartConfig = spec(default_factory=StartConfig)
    goals: GoalConfig = spec(default_factory=GoalConfig)
    obstacles: ObstacleConfig = spec(default_factory=ObstacleConfig)
    realism: RealismConfig = spec(default_factory=RealismConfig)

    @property
    def G(self) -> int:
        """Number of goals (``n_goals``, or ``n_robots`` when not set)."""
        return self.n_robots if self.n_goals is None else self.n_goals

    def __post_init__(self) -> None:
        if self.n_goals is not None and self.n_goals < self.n_robots:
            raise ConfigError(f"n_goals: {self.n_goals} goals for {self.n_robots} robots; every robot needs "
                              "its own goal (n_goals >= n_robots, or null for n_goals = n_robots)")
        if self.starts.mode == "fixed" and len(self.starts.poses) != self.n_robots:
            raise ConfigError(f"starts.poses: {len(self.starts.poses)} poses given, n_robots is {self.n_robots}")
        if self.starts.parked and (self.starts.mode != "random" or self.starts.parked >= self.n_robots):
            raise ConfigError(f"starts.parked: {self.starts.parked} robots parked at the start needs starts.mode "
                              f"random and fewer than n_robots ({self.n_robots}); got mode {self.starts.mode!r}")
        if self.starts.parked and self.starts.parked_offset >= self.task.goal_radius:
            raise ConfigError(f"starts.parked_offset: {self.starts.parked_offset} m must be below task.goal_radius "
                              f"({self.task.goal_radius} m): a start-parked robot stands on its goal")
        n = self.G
        g = self.goals
        if g.mode == "table":
            if len(g.candidates) != n:
                raise ConfigError(f"goals.candidates: need one candidate list per goal (G = {n}), "
                                  f"got {len(g.candidates)}")
            if not g.combos:
                raise ConfigError("goals.combos: mode 'table' needs at least one combo")
            for i, c in enumerate(g.combos):
                if len(c) != n or any(not 0 <= k < len(g.candidates[j]) for j, k in enumerate(c)):
                    raise ConfigError(f"goals.combos[{i}]: {c} must hold {n} indices into the "
                                      "candidate lists")
        if g.mode == "fixed" and len(g.positions) != n:
            raise ConfigError(f"goals.positions: {len(g.positions)} given, the scenario has G = {n} goals")
        if self.obstacles.radius_min > self.obstacles.radius_max:
            raise ConfigError("obstacles.radius_min must not exceed obstacles.radius_max")
        if self.obstacles.box_half_min > self.obstacles.box_half_max:
            raise ConfigError("obstacles.box_half_min must not exceed obstacles.box_half_max")
        if self.task.dt > self.task.T_max:
            raise ConfigError(f"task.dt ({self.task.dt} s) must not exceed task.T_max ({self.task.T_max} s)")
        self._check_places()

    def _check_fixed_starts(self) -> None:
        """Fixed starts that the rules would score as a collision before any step: robots closer than
        ``robot_factor R`` (Eq. 9) or within ``wall_factor R`` of a wall or static obstacle (Eq. 8)."""
        t, a, geo, poses = self.task, self.geometry.arena, self.geometry, self.starts.poses
        near_robot, near_wall = t.robot_factor * t.R, t.wall_factor * t.R
        for i, (x, y, *_) in enumerate(poses):
            gaps = [x - a.xmin, a.xmax - x, y - a.ymin, a.ymax - y]
            gaps += [math.hypot(x - cx, y - cy) - r for cx, cy, r in geo.circles]
            gaps += [math.hypot(max(abs(x - cx) - hx, 0.0), max(abs(y - cy) - hy, 0.0)) for cx, cy, hx, hy in geo.boxes]
            if min(gaps) < near_wall:
                raise ConfigError(f"starts.poses[{i}]: ({x:g}, {y:g}) is {min(gaps):.3g} m from a wall or obstacle, "
                                  f"inside the collision distance wall_factor x R = {near_wall:g} m")
            for j in range(i):
                d = math.hypot(x - poses[j][0], y - poses[j][1])
                if d <= near_robot:
                    raise ConfigError(f"starts.poses[{j}] and [{i}] are {d:.3g} m apart, inside the collision "
                                      f"distance robot_factor x R = {near_robot:g} m")

    def _check_places(self) -> None:
        """Fixed starts and goals lie inside the free arena, outside static obstacles, and goals that
        are used together are distinct."""
        a, geo = self.geometry.arena, self.geometry

        def where(xy: tuple[float, ...]) -> str | None:
            x, y = float(xy[0]), float(xy[1])
            if not (a.xmin < x < a.xmax and a.ymin < y < a.ymax):
                return f"({x:g}, {y:g}) is outside the free arena [{a.xmin:g}, {a.xmax:g}] x [{a.ymin:g}, {a.ymax:g}]"
            for i, (cx, cy, r) in enumerate(geo.circles):
                if math.hypot(x - cx, y - cy) <= r:
                    return f"({x:g}, {y:g}) is inside geometry.circles[{i}]"
            for i, (cx, cy, hx, hy) in enumerate(geo.boxes):
                if abs(x - cx) <= hx and abs(y - cy) <= hy:
                    return f"({x:g}, {y:g}) is inside geometry.boxes[{i}]"
            return None

        if self.starts.mode == "fixed":
            for i, p in enumerate(self.starts.poses):
                if (bad := where(p)) is not None:
                    raise ConfigError(f"starts.poses[{i}]: {bad}")
            self._check_fixed_starts()
        for i, m in enumerate(geo.movers):
            for name, xy in (("position", m.position), *((f"waypoints[{j}]", w) for j, w in enumerate(m.waypoints))):
                if not (a.xmin < xy[0] < a.xmax and a.ymin < xy[1] < a.ymax):
                    raise ConfigError(f"geometry.movers[{i}].{name}: ({xy[0]:g}, {xy[1]:g}) is outside the free arena")
            if math.hypot(*m.velocity) > MAX_MOVER_SPEED:
                raise ConfigError(f"geometry.movers[{i}].velocity: {math.hypot(*m.velocity):g} m/s; moving obstacles "
                                  f"are limited to {MAX_MOVER_SPEED:g} m/s")
        g = self.goals
        sets: list[tuple[str, list[tuple[float, float]]]] = []
        if g.mode == "fixed":
            for i, p in enumerate(g.positions):
                if (bad := where(p)) is not None:
                    raise ConfigError(f"goals.positions[{i}]: {bad}")
            sets.append(("goals.positions", list(g.positions)))
        elif g.mode == "table":
            for k, cands in enumerate(g.candidates):
                for j, p in enumerate(cands):
                    if (bad := where(p)) is not None:
                        raise ConfigError(f"goals.candidates[{k}][{j}]: {bad}")
            sets += [(f"goals.combos[{c}]", [g.candidates[k][j] for k, j in enumerate(combo)])
                     for c, combo in enumerate(g.combos)]
        for name, pts in sets:
            for i in range(len(pts)):
                for j in range(i):
                    if math.hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]) < 1e-6:
                        raise ConfigError(f"{name}: goals {j} and {i} are the same point {tuple(pts[i])}; "
                                          "every goal needs its own place")


_SECTION_TYPES = {name: tp for name, tp in typing.get_type_hints(ScenarioConfig).items()
                  if dataclasses.is_dataclass(tp)}
_SECTIONS = set(_SECTION_TYPES)


def scenario_names() -> list[str]:
    """Bundled scenario names (``random`` is used as ``random-N``)."""
    files = resources.files("mrtanav.scenarios")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".yaml"))


def _read_yaml(name_or_path: str | Path) -> tuple[dict[str, Any], dict[str, Any]]:
    extra: dict[str, Any] = {}
    if not isinstance(name_or_path, (str, Path)):
        raise ConfigError(f"scenario: expected a bundled name, a YAML path, a dict or a ScenarioConfig, got "
                          f"{type(name_or_path).__name__} {name_or_path!r}")
    try:
        path = check_in_path(name_or_path, "scenario")
    except ValueError as err:
        raise ConfigError(str(err)) from None
    if path.suffix in (".yaml", ".yml") or path.exists():
        return read_yaml_file(path, "scenario"), extra
    name = str(name_or_path)
    if name.endswith("-realistic") and name != "-realistic":
        data, extra = _read_yaml(name[: -len("-realistic")])
        return _realistic(data, name), extra
    m = re.fullmatch(r"random-(\d+)", name)
    if m:
        name, extra = "random", {"n_robots": int(m.group(1))}
    res = resources.files("mrtanav.scenarios") / f"{name}.yaml"
    if not res.is_file():
        raise ConfigError(f"unknown scenario {str(name_or_path)!r}; bundled: "
                          f"{[n if n != 'random' else 'random-N' for n in scenario_names()]} "
                          "or a path to a .yaml file")
    data = parse_yaml(res.read_text(encoding="utf-8"), f"scenario {name}")
    if not isinstance(data, dict):
        raise ConfigError(f"scenario {str(name_or_path)!r}: top level must be a mapping")
    if m and int(m.group(1)) > RANDOM_FULL_N:
        data = _random_arena(data, int(m.group(1)))
    return data, extra


MAX_MOVER_SPEED = 5.0  # m/s: a moving obstacle faster than this crosses the paper arena in under a second
RANDOM_FULL_N = 16  # random-N: the paper arena holds up to 16 robots at the scenario's spacing


def _random_arena(data: dict[str, Any], n: int) -> dict[str, Any]:
    """``random-N`` for N > 16: the arena's sides grow by sqrt(N / 16), so that robots and goals are
    as dense as at N = 16 (the 3.7 m paper arena cannot place more than about 20 robots 0.45 m
    apart by random draws)."""
    scale = math.sqrt(n / RANDOM_FULL_N)
    geometry = dict(data["geometry"])
    geometry["arena"] = {k: (v * scale if k in ("xmin", "xmax", "ymin", "ymax") else v)
                         for k, v in geometry["arena"].items()}
    return {**data, "geometry": geometry,
            "description": f"{data.get('description', '')}; arena sides x{scale:.3g} for N = {n}"}


# ``<world>-realistic``: every real-robot effect on (values and sources: docs/worlds.md)
REALISTIC = {
    "robot": {"lin_acc_max": 2.5, "ang_acc_max": 3.2},  # turtlebot3_navigation2 waffle_pi.yaml decel / theta limits
    "lidar": {"dropout": 0.02},  # our assumption: the LDS-01 datasheet gives no miss rate
    "realism": {"latency_steps": 1, "pose_noise_std": 0.02, "yaw_noise_std": 0.02},
}


def _realistic(data: dict[str, Any], name: str) -> dict[str, Any]:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for sec, values in REALISTIC.items():
        out[sec] = {**out.get(sec, {}), **values}
    out["name"] = name
    out["description"] = f"{data.get('description', '')} + real-robot effects (latency, acceleration limits, " \
                         "pose noise, lidar dropouts)".strip()
    return out


def _field_names(section: str) -> set[str]:
    return {f.name for f in dataclasses.fields(_SECTION_TYPES[section])}


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Apply flat overrides: a top-level key (``n_robots``), ``<section>_<key>``
    (``lidar_noise_std``), or a key that exists in exactly one section (``T_max``, ``E_g``)."""
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    top = {f.name for f in dataclasses.fields(ScenarioConfig)}
    for key, value in overrides.items():
        if key in top and key not in _SECTIONS:
            data[key] = value
            continue
        target = None
        for sec in sorted(_SECTIONS, key=len, reverse=True):
            if key.startswith(sec + "_") and key[len(sec) + 1:] in _field_names(sec):
                target = (sec, key[len(sec) + 1:])
                break
        if target is None:
            owners = [s for s in _SECTIONS if key in _field_names(s)]
            if len(owners) == 1:
                target = (owners[0], key)
            elif len(owners) > 1:
                raise ConfigError(f"override {key!r} is ambiguous: it exists in sections {sorted(owners)};"
                                  f" write <section>_{key}")
        if target is None:
            raise ConfigError(f"unknown override {key!r}; use a top-level key {sorted(top - _SECTIONS)}, "
                              f"<section>_<key> with sections {sorted(_SECTIONS)}, or a key unique to "
                              "one section")
        sec, k = target
        data.setdefault(sec, {})
        data[sec] = dict(data[sec])
        data[sec][k] = value
    return data


def load_scenario(scenario: str | Path | ScenarioConfig | dict = "paper", **overrides: Any) -> ScenarioConfig:
    """Load and validate a scenario by bundled name, YAML path, dict or config object."""
    if isinstance(scenario, ScenarioConfig):
        data: dict[str, Any] = to_dict(scenario)
    elif isinstance(scenario, dict):
        data = dict(scenario)
    else:
        data, extra = _read_yaml(scenario)
        data.update(extra)
    data = apply_overrides(data, overrides)
    return from_dict(ScenarioConfig, data)
