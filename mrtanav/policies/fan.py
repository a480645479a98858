"""Fan et al. (2020)'s hybrid controller around Long et al.'s policy (the paper's second baseline).

Per robot and step, from the nearest lidar return d_min (newest frame, metres from the sensor) and
the distance d_g to its pre-assigned goal (their hybrid-control rule):

* **PID** (a go-to-goal controller) when the goal is closer than the nearest obstacle
  (d_g <= d_min) or nothing is near (d_min > ``r_risk``);
* otherwise the **safe policy** when very close to something (d_min < ``r_safe``): Long's policy
  on the lidar scaled by ``safe_scale`` (obstacles look nearer, so it keeps more room) with the
  linear speed capped at ``safe_v_max``;
* otherwise Long's **RL policy**, unchanged.

Fan et al. used r_safe = 0.1 m and r_risk = 0.8 m for their robots as far as recalled
(``docs/baselines-reference.md`` 2, approximate); with the Turtlebot's 0.2 m radius (and other
robots visible to the lidar only as their 0.055 m LDS housing) our defaults are r_safe = 0.45 m,
r_risk = 0.8 m. No PID gains are published; ours: w = k_w * heading error, v = k_v * d_g, both
capped at the robot's limits, v scaled by cos(heading error) and zero while the heading error
exceeds ``turn_in_place`` (turn on the spot first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from mrtanav.env.tasks.navigation import LIDAR_CENTRE
from mrtanav.policies.base import Observation, PolicyOutput
from mrtanav.policies.long import LongPolicy, navigation_task
from mrtanav.utils.config import spec

PID, SAFE, RL = 0, 1, 2
MODE_NAMES = {PID: "pid", SAFE: "safe", RL: "rl"}


@dataclass(frozen=True)
class FanConfig:
    """Switching distances, safe-policy settings and PID gains of the hybrid controller."""

    r_safe: float = spec(0.45, range=(0.0, 10.0), doc="m: safe policy when d_min < r_safe")
    r_risk: float = spec(0.8, range=(0.0, 10.0), doc="m: PID when d_min > r_risk (or d_g <= d_min)")
    safe_scale: float = spec(0.8, range=(0.01, 1.0), doc="lidar ranges multiplied by this for the safe policy")
    safe_v_max: float = spec(0.5, range=(0.0, 1.0), doc="safe policy's linear speed cap (fraction of v_max)")
    k_v: float = spec(1.0, range=(0.0, 100.0), doc="PID: v = k_v d_g [1/s]")
    k_w: float = spec(2.0, range=(0.0, 100.0), doc="PID: w = k_w heading error [1/s]")
    turn_in_place: float = spec(math.pi / 3, range=(0.0, math.pi), doc="rad: PID turns on the spot beyond this")

    def __post_init__(self) -> None:
        if self.r_safe > self.r_risk:
            raise ValueError(f"r_safe ({self.r_safe}) must not exceed r_risk ({self.r_risk})")


def hybrid_mode(d_min: torch.Tensor, d_g: torch.Tensor, cfg: FanConfig) -> torch.Tensor:
    """Which sub-policy acts (PID 0, SAFE 1, RL 2) for nearest-return and goal distances [m]."""
    pid = (d_g <= d_min) | (d_min > cfg.r_risk)
    safe = ~pid & (d_min < cfg.r_safe)
    return torch.where(pid, PID, torch.where(safe, SAFE, RL))


def pid_actions(o_g: torch.Tensor, cfg: FanConfig, v_scale: float, w_scale: float) -> torch.Tensor:
    """Normalised (v, w) (..., 2) of the go-to-goal controller from the polar goal (..., 2)."""
    d, err = o_g[..., 0], o_g[..., 1]
    w = (cfg.k_w * err / w_scale).clamp(-1.0, 1.0)
    v = (cfg.k_v * d / v_scale).clamp(0.0, 1.0) * torch.cos(err).clamp_min(0.0)
    v = torch.where(err.abs() > cfg.turn_in_place, torch.zeros_like(v), v)
    return torch.stack((v, w), -1)


class FanPolicy:
    """Fan et al.'s hybrid controller: PID, safe and RL sub-policies (see the module doc)."""

    name = "fan"
    n_goals_input = 1

    def __init__(self, long: LongPolicy, lidar_norm: float, v_scale: float, w_scale: float,
                 cfg: FanConfig | None = None, assignment: str = "index", name: str | None = None):
        self.name = name or type(self).name
        self.long, self.cfg = long, cfg or FanConfig()
        self.task = navigation_task(assignment, long.net.frames)
        self.lidar_norm, self.v_scale, self.w_scale = lidar_norm, v_scale, w_scale
        self.last_mode: torch.Tensor | None = None  # (B, N) sub-policy of the last call

    def ranges(self, o_z: torch.Tensor) -> torch.Tensor:
        """Lidar ranges [m] from the observation's o_z."""
        return (o_z + LIDAR_CENTRE) * self.lidar_norm

    @torch.no_grad()
    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        cfg = self.cfg
        d_min = self.ranges(obs["o_z"][..., -1, :]).min(-1).values
        mode = hybrid_mode(d_min, obs["o_g"][..., 0], cfg)
        self.last_mode = mode
        rl = self.long.act(obs, deterministic).to_env()
        safe_obs = {**obs, "o_z": (obs["o_z"] + LIDAR_CENTRE) * cfg.safe_scale - LIDAR_CENTRE}  # ranges x scale
        safe = self.long.act(safe_obs, deterministic).to_env().clone()
        safe[..., 0] = safe[..., 0].clamp_max(cfg.safe_v_max)
        pid = pid_actions(obs["o_g"], cfg, self.v_scale, self.w_scale)
        m = mode.unsqueeze(-1)
        actions = torch.where(m == PID, pid, torch.where(m == SAFE, safe, rl))
        return PolicyOutput(actions=actions)
