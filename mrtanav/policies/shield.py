"""A decentralized action shield: per robot, the (v, w) classes whose braking sweep stays clear.

Robot i's shield reads robot i's own observation only: its newest lidar scan and its previous
command (``o_l`` / ``o_aux`` of the ``mrta`` task, ``o_z`` / ``o_v`` of ``navigation``). It

1. fills single lost readings (``lidar.dropout``) with the nearer of their neighbours;
2. turns the returns into points in the robot's frame and splits the scan into segments where
   neighbouring points jump apart; a segment whose bounding box is smaller than
   ``robot_extent`` is taken for another robot's LDS housing (the only part of a robot in the
   scan plane), every other return for a wall or obstacle;
3. looks up, per point, the bit set of classes whose sweep (:mod:`mrtanav.policies.shield_tables`)
   comes within the point type's clearance of that point's grid cell, and ORs them: one gather
   of (points x words) and a log2(beams)-step fold per robot, no loop over robots or beams.

Clearances: a wall or obstacle return keeps the robot centre ``wall_factor R + margin + noise_k
sigma`` away; a housing return ``robot_factor R`` plus the housing's offset and radius (the
other robot's centre lies within them of any return on it), plus ``responsibility`` x the
distance that robot can cover over the horizon at ``v_max`` (its reachable set, shared
reciprocally as in ORCA), plus the same margins.

The stop class (v, w) = (0, 0) is never masked. Why that is safe in a static world: the stop
class's horizon (the queued command, then braking) is the tail of the horizon that was checked
when the previous command was chosen, so if every earlier choice was admissible or stop, the
robot brakes along a sweep that was found clear (at the first step it stands still). It fails
only when something moves into the robot: another robot driving into a stopped one (Category C,
that robot's responsibility under the reciprocal model), or a mover.
"""

from __future__ import annotations

import math
from functools import lru_cache

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.base import Observation
from mrtanav.policies.shield_tables import Limits, ShieldConfig, ShieldTables, build_tables, unpack_bits

LIDAR_CENTRE = 0.5  # the navigation task's o_z = range / lidar_norm - 0.5


def clearances(scenario: ScenarioConfig, cfg: ShieldConfig) -> tuple[float, float]:
    """(wall or obstacle, another robot's housing) clearances in metres (module doc)."""
    t, lid = scenario.task, scenario.lidar
    lim = Limits.of(scenario)
    extra = cfg.margin + cfg.noise_k * lid.noise_std
    wall = t.wall_factor * t.R + extra
    reach = cfg.responsibility * scenario.robot.v_max * lim.horizon_s()
    robot = t.robot_factor * t.R + lid.robot_scan_offset + lid.robot_scan_radius + reach + extra
    return wall, robot


@lru_cache(maxsize=8)
def _cached_tables(lim: Limits, clear: tuple[float, ...], cfg: ShieldConfig) -> ShieldTables:
    return build_tables(lim, clear, cfg)


def or_fold(words: torch.Tensor) -> torch.Tensor:
    """Bitwise OR over dim 1 of (M, P, W) int64 words -> (M, W), by halving (log2 P steps)."""
    p = words.shape[1]
    size = 1 << max(0, (p - 1).bit_length())
    if size > p:
        words = torch.cat((words, words.new_zeros(words.shape[0], size - p, words.shape[2])), 1)
    while words.shape[1] > 1:
        h = words.shape[1] // 2
        words = words[:, :h] | words[:, h:]
    return words[:, 0]


class ShieldCore:
    """The per-robot check of the module doc, built once per scenario (tables cached by value)."""

    def __init__(self, scenario: ScenarioConfig, cfg: ShieldConfig | None = None,
                 device: torch.device | str = "cpu"):
        self.cfg = cfg or ShieldConfig()
        self.lim = Limits.of(scenario)
        self.K = self.lim.K
        self.stop = (self.K // 2) * self.K + self.K // 2
        lid = scenario.lidar
        self.range_max, self.offset, self.beams = lid.range_max, lid.offset, lid.beams
        self.lidar_norm = scenario.observation.lidar_norm
        self.scale = (scenario.robot.v_scale, scenario.robot.w_scale)
        self.clearance = clearances(scenario, self.cfg)
        self.tables = _cached_tables(self.lim, self.clearance, self.cfg).to(device)
        ang = torch.arange(lid.beams, dtype=torch.float64) * (2 * math.pi / lid.beams)
        self.cos_b = torch.cos(ang).float().to(device)
        self.sin_b = torch.sin(ang).float().to(device)
        self.dtheta = 2 * math.pi / lid.beams

    # ------------------------------------------------------------ observation
    def inputs(self, obs: Observation) -> tuple[torch.Tensor, torch.Tensor]:
        """Newest scan in metres (M, R) and previous normalised command (M, 2) of every robot, from an
        observation with leading dims (B, N) or flat (M,)."""
        if "o_l" in obs:
            scan, prev = obs["o_l"][..., -1, :] * self.lidar_norm, obs["o_aux"][..., 1:3]
        elif "o_z" in obs:
            scale = torch.tensor(self.scale, device=obs["o_v"].device, dtype=obs["o_v"].dtype)
            scan, prev = (obs["o_z"][..., -1, :] + LIDAR_CENTRE) * self.lidar_norm, obs["o_v"] / scale
        else:
            raise ValueError(f"shield: the observation has neither o_l (mrta) nor o_z (navigation): {sorted(obs)}")
        return scan.reshape(-1, scan.shape[-1]).float(), prev.reshape(-1, 2).float()

    # ------------------------------------------------------------------ scan
    def points(self, scan: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Points (M, R, 2) in the robot frame, which beams returned (M, R) and which returns lie on
        a segment small enough to be another robot's housing (M, R)."""
        valid = scan < self.range_max - 1e-4
        left, right = torch.roll(scan, 1, -1), torch.roll(scan, -1, -1)
        lv, rv = torch.roll(valid, 1, -1), torch.roll(valid, -1, -1)
        lost = ~valid & lv & rv  # one lost reading between two returns: the nearer neighbour
        scan = torch.where(lost, torch.minimum(left, right), scan)
        valid = valid | lost
        x = scan * self.cos_b - self.offset
        y = scan * self.sin_b
        pts = torch.stack((x, y), -1)
        step = (pts - torch.roll(pts, -1, 1)).norm(dim=-1)  # to the next beam's point
        brk = (step > self.cfg.gap + self.cfg.gap_per_m * scan) | ~valid | ~torch.roll(valid, -1, -1)
        return pts, valid, self._small_segments(pts, brk) & valid

    def _small_segments(self, pts: torch.Tensor, brk: torch.Tensor) -> torch.Tensor:
        """(M, R): the beam lies on a segment (runs between breaks ``brk`` after a beam, wrapping
        around) whose bounding-box diagonal is below ``robot_extent``."""
        m, r = brk.shape
        seg = torch.cumsum(torch.roll(brk, 1, -1).long(), -1)  # a new segment after every break
        seg = seg - seg[:, :1]  # beam 0 in segment 0
        wraps = ~brk[:, -1:]  # the last beam joins the first: its segment is segment 0
        seg = torch.where(wraps & (seg == seg[:, -1:]), torch.zeros_like(seg), seg)
        idx = (seg + torch.arange(m, device=seg.device).unsqueeze(-1) * r).reshape(-1)
        lo = pts.new_full((m * r, 2), float("inf"))
        hi = pts.new_full((m * r, 2), float("-inf"))
        flat = pts.reshape(-1, 2)
        for d in range(2):  # x and y
            lo[:, d].scatter_reduce_(0, idx, flat[:, d], "amin")
            hi[:, d].scatter_reduce_(0, idx, flat[:, d], "amax")
        diag = (hi - lo).norm(dim=-1)[idx].view(m, r)
        return diag < self.cfg.robot_extent

    # ----------------------------------------------------------------- check
    def state_index(self, prev: torch.Tensor) -> torch.Tensor:
        """The table state (M,) of each robot: its previous v-class (0 when stateless)."""
        if self.tables.states == 1:
            return torch.zeros(prev.shape[0], dtype=torch.long, device=prev.device)
        return ((prev[:, 0].clamp(-1, 1) + 1) * self.K / 2 - 0.5).round().long().clamp(0, self.K - 1)

    def unsafe_words(self, pts: torch.Tensor, valid: torch.Tensor, kind: torch.Tensor,
                     state: torch.Tensor) -> torch.Tensor:
        """OR of the unsafe-class words (M, W) of points (M, P, 2) of type ``kind`` (M, P)."""
        tab = self.tables
        cells = tab.n * tab.n
        ij = torch.floor((pts + tab.half) / tab.cell).long()
        inside = valid & (ij >= 0).all(-1) & (ij < tab.n).all(-1)
        cell = torch.where(inside, ij[..., 0] * tab.n + ij[..., 1], torch.full_like(ij[..., 0], cells))
        row = (kind * tab.states + state.unsqueeze(-1)) * (cells + 1) + cell
        return or_fold(tab.table[row])

    def allowed(self, obs: Observation) -> torch.Tensor:
        """(B N, K K) admissible joint classes (k = a_v K + a_w) of every robot; stop always."""
        scan, prev = self.inputs(obs)
        pts, valid, small = self.points(scan)
        words = self.unsafe_words(pts, valid, small.long(), self.state_index(prev))
        ok = ~unpack_bits(words, self.K * self.K)
        ok[:, self.stop] = True
        return ok
