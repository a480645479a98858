"""Gymnasium spaces of one robot's observation and action."""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from mrtanav.env.config import ScenarioConfig


def observation_space(cfg: ScenarioConfig) -> spaces.Dict:
    """Per-robot observation space: o_e (q, 2, G), o_o (N-1, q, 2, G), o_l (q, beams), o_aux (3,); G goals."""
    n, g, q, o = cfg.n_robots, cfg.G, cfg.observation.q, cfg.observation
    a = cfg.geometry.arena
    d_max = math.hypot(a.xmax - a.xmin, a.ymax - a.ymin) / o.dist_norm
    h_max = math.pi / o.heading_norm
    lo = np.zeros((q, 2, g), np.float32)
    hi = np.zeros((q, 2, g), np.float32)
    lo[:, 1], hi[:, 0], hi[:, 1] = -h_max, d_max * 1.01, h_max
    goal = spaces.Box(lo, hi, dtype=np.float32)
    other = spaces.Box(np.broadcast_to(lo, (n - 1, q, 2, g)).copy(),
                       np.broadcast_to(hi, (n - 1, q, 2, g)).copy(), dtype=np.float32)
    lidar = spaces.Box(0.0, cfg.lidar.range_max / o.lidar_norm, (q, cfg.lidar.beams), np.float32)
    aux = spaces.Box(np.array([0, -1, -1], np.float32), np.array([1, 1, 1], np.float32), dtype=np.float32)
    return spaces.Dict({"o_e": goal, "o_o": other, "o_l": lidar, "o_aux": aux})


def action_space(cfg: ScenarioConfig) -> spaces.MultiDiscrete:
    """Per-robot action: two K-way indices (linear, angular), Eq. (3)-(4)."""
    return spaces.MultiDiscrete([cfg.task.K, cfg.task.K])
