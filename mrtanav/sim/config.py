"""Typed configs of the simulator: robot kinematics, lidar and world geometry (no task, no RL)."""

from __future__ import annotations

from dataclasses import dataclass

from mrtanav.utils.config import ConfigError, spec


@dataclass(frozen=True)
class RobotConfig:
    """Turtlebot3 Waffle Pi differential drive (docs/authors-code.md 3.1, 5).

    ``v_scale`` / ``w_scale`` map a normalised command c in [-1, 1] to m/s and rad/s (the authors'
    0.26 and 1.8); ``v_max`` / ``w_max`` are the hardware limits every command is clipped to.
    ``body_radius`` is the disc used for physical contact (robots stop instead of interpenetrating);
    keep it below the task's collision thresholds so that a collision is always detected first.
    """

    v_scale: float = spec(0.26, range=(0.0, 10.0))
    w_scale: float = spec(1.8, range=(0.0, 20.0))
    v_max: float = spec(0.26, range=(0.0, 10.0))
    w_max: float = spec(1.82, range=(0.0, 20.0))
    lin_acc_max: float | None = spec(None, range=(1e-6, None), doc="m/s^2; null = no limit")
    ang_acc_max: float | None = spec(None, range=(1e-6, None), doc="rad/s^2; null = no limit")
    body_radius: float = spec(0.15, range=(0.0, 1.0))
    substeps: int = spec(2, range=(1, 64), doc="physics sub-steps per control period")


@dataclass(frozen=True)
class LidarConfig:
    """LDS-01 as simulated in the authors' Gazebo world (docs/authors-code.md 3.1-3.2).

    Beam k points ``k * 360/beams`` degrees counter-clockwise from the heading. Other robots are
    seen as a disc of ``robot_scan_radius`` centred ``robot_scan_offset`` behind their reference
    point: in the paper's world only the LDS housing (r 0.055 m, 0.049 m behind) is in the scan
    plane.
    """

    beams: int = spec(360, range=(1, 4096))
    range_min: float = spec(0.12, range=(0.0, 100.0))
    range_max: float = spec(3.5, range=(0.01, 100.0))
    noise_std: float = spec(0.01, range=(0.0, 10.0))
    offset: float = spec(0.064, range=(-1.0, 1.0), doc="mount distance behind the reference point")
    robot_scan_radius: float = spec(0.055, range=(0.0, 1.0))
    robot_scan_offset: float = spec(0.049, range=(-1.0, 1.0))
    dropout: float = spec(0.0, range=(0.0, 0.99), doc="probability that a reading is lost and reads range_max "
                                                      "(a missed return; 0 in the paper's scenarios)")

    def __post_init__(self) -> None:
        if self.range_min >= self.range_max:
            raise ConfigError(
                f"lidar.range_min: {self.range_min!r} must be below lidar.range_max ({self.range_max!r})")


@dataclass(frozen=True)
class ArenaConfig:
    """Inner faces of the fence (the paper's 4 m x 4 m arena has 0.15 m walls: free [-1.85, 1.85]^2)."""

    xmin: float = spec(-1.85, range=(-1000.0, 1000.0))
    xmax: float = spec(1.85, range=(-1000.0, 1000.0))
    ymin: float = spec(-1.85, range=(-1000.0, 1000.0))
    ymax: float = spec(1.85, range=(-1000.0, 1000.0))
    wall_thickness: float = spec(0.15, range=(0.0, 10.0), doc="drawn only; robots stay inside")

    def __post_init__(self) -> None:
        if not (self.xmin < self.xmax and self.ymin < self.ymax):
            raise ConfigError(f"need xmin < xmax and ymin < ymax, got {self}")


@dataclass(frozen=True)
class MoverConfig:
    """A moving circular obstacle: ``bounce`` (constant velocity, reflected by the arena walls)
    or ``waypoints`` (constant speed along a closed loop of waypoints)."""

    radius: float = spec(0.12, range=(0.001, 2.0))
    mode: str = spec("bounce", choices=("bounce", "waypoints"))
    position: tuple[float, float] = spec((0.0, 0.0))
    velocity: tuple[float, float] = spec((0.0, 0.0))
    waypoints: list[tuple[float, float]] = spec(default_factory=list)
    speed: float = spec(0.1, range=(0.0, 10.0))

    def __post_init__(self) -> None:
        if self.mode == "waypoints" and len(self.waypoints) < 2:
            raise ConfigError("waypoints: mode 'waypoints' needs at least 2 waypoints")


@dataclass(frozen=True)
class GeometryConfig:
    """Static world geometry as data: the arena, axis-aligned boxes (cx, cy, half_x, half_y),
    circles (cx, cy, r) and moving circles."""

    arena: ArenaConfig = spec(default_factory=ArenaConfig)
    boxes: list[tuple[float, float, float, float]] = spec(default_factory=list)
    circles: list[tuple[float, float, float]] = spec(default_factory=list)
    movers: list[MoverConfig] = spec(default_factory=list)

    def __post_init__(self) -> None:
        for i, b in enumerate(self.boxes):
            if b[2] <= 0 or b[3] <= 0:
                raise ConfigError(f"boxes[{i}]: half sizes must be > 0, got {b}")
        for i, c in enumerate(self.circles):
            if c[2] <= 0:
                raise ConfigError(f"circles[{i}]: radius must be > 0, got {c}")
