"""Robot i's observation from sensor data in ROS conventions, with the simulator's own code.

:class:`ObservationBuilder` turns what a real robot has (a LaserScan's fields, every robot's
pose in a shared ``map`` frame as Odometry gives it, the goal list) into the policy's observation
O = [o_e, o_o, o_l, o_aux] (Sec. 4.1.1), keeping the q-frame stacks at the control rate. The goal
frames, the other robots' view and the observation dict are built by ``mrtanav.env.observation``
(the functions the simulator's ``mrta`` task uses), on a batch of one world, so the two cannot
drift; ``tests/deploy/test_observation.py`` checks equality with the simulator step by step.
:func:`twist` maps the action classes to (v, w) as the simulator does (Eq. 3-4) and clamps them to
the robot's limits (Waffle Pi by default). Nothing here imports ROS.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from mrtanav.env import observation as obs_mod
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.tasks.mrta import action_values


@dataclass(frozen=True)
class Scan:
    """The fields of a sensor_msgs/LaserScan the builder reads, plus the laser frame's yaw in the
    robot's base frame (0 for a Turtlebot3; pi for a laser mounted backwards)."""

    ranges: Sequence[float]
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    laser_yaw: float = 0.0


def yaw_of_quaternion(q) -> float:  # noqa: ANN001 - any object with x, y, z, w (geometry_msgs/Quaternion)
    """The yaw (rotation about z) of a unit quaternion, as Odometry's orientation gives it."""
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def scan_to_beams(scan: Scan, beams: int, range_min: float, range_max: float) -> np.ndarray:
    """The simulator's ``beams`` readings (beam k at 2 pi k / beams counter-clockwise from the
    heading) from a LaserScan: each beam takes the scan ray nearest its angle in the laser frame.
    No return (inf, NaN, above the message's ``range_max``) and invalid readings (below the
    message's ``range_min``, e.g. the LDS-01's 0) read ``range_max``, as the simulator's "no
    return"; beams outside the scan's field of view too. Then clamped to [range_min, range_max]."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    if r.ndim != 1 or r.size == 0:
        raise ValueError(f"LaserScan.ranges must be a non-empty list of numbers, got shape {r.shape}")
    if not (math.isfinite(scan.angle_increment) and scan.angle_increment != 0 and math.isfinite(scan.angle_min)):
        raise ValueError(f"LaserScan angles must be finite with a non-zero increment, got angle_min "
                         f"{scan.angle_min}, angle_increment {scan.angle_increment}")
    bad = ~np.isfinite(r) | (r < scan.range_min) | (r > scan.range_max)
    r = np.where(bad, range_max, r)
    theta = 2 * np.pi * np.arange(beams) / beams - scan.laser_yaw  # each beam's angle in the laser frame
    pos = (theta - scan.angle_min) / scan.angle_increment
    span = r.size * abs(scan.angle_increment)
    if span >= 2 * np.pi - 1e-6:  # a full turn: angles wrap
        idx = np.mod(np.rint(pos), r.size).astype(np.int64)
        out = r[idx]
    else:
        pos = np.mod(pos, 2 * np.pi / abs(scan.angle_increment))  # the ray positions of angles in [0, 2 pi)
        idx = np.rint(pos).astype(np.int64)
        inside = (idx >= 0) & (idx < r.size)
        out = np.where(inside, r[np.clip(idx, 0, r.size - 1)], range_max)
    return np.clip(out, range_min, range_max)


class ObservationBuilder:
    """Observations of robot ``robot`` (index in the team) of a team of ``scenario.n_robots``."""

    def __init__(self, scenario: ScenarioConfig, robot: int):
        if not 0 <= robot < scenario.n_robots:
            raise ValueError(f"robot must be in [0, {scenario.n_robots}), got {robot}")
        self.cfg, self.robot, self.N, self.G = scenario, robot, scenario.n_robots, scenario.G
        self.q = scenario.observation.q
        n = self.N
        self.other_idx = torch.tensor([[j for j in range(n) if j != i] for i in range(n)], dtype=torch.long)
        self.goal_stack: torch.Tensor | None = None
        self.lidar_stack: torch.Tensor | None = None

    def _check(self, poses: np.ndarray, goals: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        p, g = np.asarray(poses, np.float32), np.asarray(goals, np.float32)
        if p.shape != (self.N, 3) or not np.isfinite(p).all():
            raise ValueError(f"poses must be {self.N} finite (x, y, yaw) rows in the map frame, got shape {p.shape}")
        if g.shape != (self.G, 2) or not np.isfinite(g).all():
            raise ValueError(f"goals must be {self.G} finite (x, y) rows in the map frame, got shape {g.shape}")
        return torch.from_numpy(p).unsqueeze(0), torch.from_numpy(g).unsqueeze(0)

    def _frames(self, poses: np.ndarray, goals: np.ndarray, beams: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        p, g = self._check(poses, goals)
        dist, heading = obs_mod.goal_polar(p, g)  # (1, N, G): every robot's frame, for o_o
        goal = obs_mod.goal_frame(dist, heading, self.cfg.observation)  # (1, N, 2, G)
        b = np.asarray(beams, np.float32)
        if b.shape != (self.cfg.lidar.beams,):
            raise ValueError(f"beams must hold {self.cfg.lidar.beams} readings, got shape {b.shape}")
        lidar = torch.zeros(1, self.N, b.size)
        lidar[0, self.robot] = torch.from_numpy(b) / self.cfg.observation.lidar_norm
        return goal, lidar

    def reset(self, poses: np.ndarray, goals: np.ndarray, beams: np.ndarray) -> None:
        """Start an episode: the stacks hold zeros and this frame as the newest (the paper's padding)."""
        goal, lidar = self._frames(poses, goals, beams)
        self.goal_stack = torch.zeros((1, self.N, self.q) + tuple(goal.shape[2:]))
        self.lidar_stack = torch.zeros((1, self.N, self.q) + tuple(lidar.shape[2:]))
        self.goal_stack[:, :, -1], self.lidar_stack[:, :, -1] = goal, lidar

    def push(self, poses: np.ndarray, goals: np.ndarray, beams: np.ndarray) -> None:
        """Append one control period's frame (call at the control rate, 1 / dt)."""
        if self.goal_stack is None or self.lidar_stack is None:
            raise RuntimeError("call reset() before push()")
        goal, lidar = self._frames(poses, goals, beams)
        self.goal_stack = torch.cat((self.goal_stack[:, :, 1:], goal.unsqueeze(2)), 2)
        self.lidar_stack = torch.cat((self.lidar_stack[:, :, 1:], lidar.unsqueeze(2)), 2)

    def observation(self, step: int, prev_action: Sequence[float]) -> dict[str, torch.Tensor]:
        """Robot i's observation with leading dims (1, 1): ``step`` control periods since the episode
        started (t = step x dt, computed as the simulator does) and the previous normalised action
        (c_v, c_w) in [-1, 1] (zeros at the start)."""
        if self.goal_stack is None or self.lidar_stack is None:
            raise RuntimeError("call reset() before observation()")
        t_norm = torch.tensor([int(step)]).float() * self.cfg.task.dt / self.cfg.task.T_max
        prev = torch.zeros(1, self.N, 2)
        prev[0, self.robot] = torch.as_tensor(prev_action, dtype=torch.float32)
        full = obs_mod.build_observation(self.goal_stack, self.lidar_stack, t_norm, prev, self.other_idx)
        return {k: v[:, self.robot:self.robot + 1] for k, v in full.items()}


def twist(actions: Sequence[int], scenario: ScenarioConfig) -> tuple[float, float, tuple[float, float]]:
    """(v m/s, w rad/s) for action classes (linear, angular) (Eq. 3-4), clamped to the robot's
    ``v_max`` / ``w_max``, and the normalised action (the next observation's previous action)."""
    a = torch.as_tensor(actions, dtype=torch.long)
    k = scenario.task.K
    if a.shape != (2,) or bool(((a < 0) | (a >= k)).any()):
        raise ValueError(f"actions must be two classes in [0, {k}), got {list(actions)}")
    c = action_values(a, k)
    r = scenario.robot
    v = float(max(-r.v_max, min(r.v_max, float(c[0]) * r.v_scale)))
    w = float(max(-r.w_max, min(r.w_max, float(c[1]) * r.w_scale)))
    return v, w, (float(c[0]), float(c[1]))
