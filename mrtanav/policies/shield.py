"""A decentralized action shield: per robot, the (v, w) classes whose braking sweep stays clear.

Robot i's shield reads robot i's own observation only: its newest lidar scan, its previous
command and, in the ``mrta`` task, the goal frames it observes (its own ``o_e`` and the other
robots' ``o_o``). It

1. fills single lost readings (``lidar.dropout``) with the nearer of their neighbours and keeps
   only the beams whose return can fall inside the tables' grid (a few tens of the 360);
2. locates every other robot from the goal frames (:mod:`mrtanav.policies.shield_robots`): its
   centre, and whether it is parked; the returns within ``drop`` of a located centre are that
   robot's housing and are replaced by its centre. Without goal frames (``navigation``, one goal)
   housings are found by scan segmentation instead (:mod:`mrtanav.policies.shield_scan`);
3. looks up, per point, the bit set of classes whose sweep (:mod:`mrtanav.policies.shield_tables`)
   comes within the point type's clearance of that point's grid cell, and ORs them: one gather
   of (points x words) and a log2(points)-step fold per robot, no loop over robots or beams.

Clearances (:func:`clearances`): a wall or obstacle return keeps the robot centre ``wall_factor R
+ margin + noise_k sigma`` away; a located parked robot's centre ``robot_factor R + margin +
noise_k`` x the pose error of the two robots; a located moving one that plus ``responsibility`` x
its reach over the horizon at ``v_max`` (shared reciprocally, as in ORCA); a housing return found by
segmentation ``robot_factor R`` plus the housing's offset and radius, the reach and the lidar
margins. The robot types let a robot already inside their clearance move away (``escape``).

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
from mrtanav.policies.shield_robots import locate
from mrtanav.policies.shield_scan import fill_dropouts, housing_returns
from mrtanav.policies.shield_tables import Limits, ShieldConfig, ShieldTables, build_tables, unpack_bits

LIDAR_CENTRE = 0.5  # the navigation task's o_z = range / lidar_norm - 0.5
WALL, HOUSING, PARKED, MOVING = 0, 1, 2, 3  # point types (table blocks)


def pose_error(scenario: ScenarioConfig) -> float:
    """Std (m) of another robot's located centre: both robots' position noise and robot i's yaw
    noise at 1 m, root sum of squares."""
    r = scenario.realism
    return math.sqrt(2 * r.pose_noise_std ** 2 + r.yaw_noise_std ** 2)


def clearances(scenario: ScenarioConfig, cfg: ShieldConfig) -> tuple[float, float, float, float]:
    """(wall or obstacle, housing return, parked centre, moving centre) clearances in m (module doc)."""
    t, lid = scenario.task, scenario.lidar
    lim = Limits.of(scenario)
    extra = cfg.margin + cfg.noise_k * lid.noise_std
    wall = t.wall_factor * t.R + extra
    reach = cfg.responsibility * scenario.robot.v_max * lim.horizon_s()
    housing = t.robot_factor * t.R + lid.robot_scan_offset + lid.robot_scan_radius + reach + extra
    parked = t.robot_factor * t.R + cfg.margin + cfg.noise_k * pose_error(scenario)
    return wall, housing, parked, parked + reach


def drop_radius(scenario: ScenarioConfig, cfg: ShieldConfig, clear: tuple[float, ...]) -> float:
    """m around a located centre whose returns are that robot's housing. Capped so that a dropped
    return stays ``clear[WALL]`` away from a robot that keeps ``clear[PARKED]`` from the centre."""
    lid = scenario.lidar
    r = (lid.robot_scan_offset + lid.robot_scan_radius + cfg.noise_k * (lid.noise_std + pose_error(scenario))
         + cfg.margin)
    return min(r, clear[PARKED] - clear[WALL])


def escape_floors(scenario: ScenarioConfig, cfg: ShieldConfig) -> tuple[float | None, ...]:
    """Per type, how close a robot inside the clearance may still be after an escaping class: walls
    the Category A distance plus the lidar noise (no margin: the band between is where noise alone
    would otherwise box a stopped robot in); robots 0 (they only never close in: the tables' 0.4 m
    collision distance plus margins, and the other robot's own shield). With ``cfg.escape`` > 0 a
    class may close in on a robot by up to ``escape`` per decision, so repeated decisions could creep
    into it: the robot types' floor is then the collision distance ``robot_factor R`` (Eq. 9) plus the
    pose-noise term (a housing return's plus its offset and radius from the centre), never crossed."""
    t, lid = scenario.task, scenario.lidar
    wall = t.wall_factor * t.R + cfg.noise_k * lid.noise_std
    if cfg.escape == 0.0:
        return (wall, 0.0, 0.0, 0.0)
    robot = t.robot_factor * t.R + cfg.noise_k * pose_error(scenario)
    housing = t.robot_factor * t.R + lid.robot_scan_offset + lid.robot_scan_radius + cfg.noise_k * lid.noise_std
    return (wall, housing, robot, robot)


@lru_cache(maxsize=8)
def _cached_tables(lim: Limits, clear: tuple[float, ...], floors: tuple[float | None, ...], cfg: ShieldConfig
                   ) -> ShieldTables:
    return build_tables(lim, clear, cfg, floors)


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
        lid, ob = scenario.lidar, scenario.observation
        self.range_max, self.offset, self.beams = lid.range_max, lid.offset, lid.beams
        self.lidar_norm, self.norms = ob.lidar_norm, (ob.dist_norm, ob.heading_norm)
        self.scale = (scenario.robot.v_scale, scenario.robot.w_scale)
        self.clearance = clearances(scenario, self.cfg)
        self.drop = drop_radius(scenario, self.cfg, self.clearance)
        self.goal_radius = scenario.task.goal_radius
        self.still = 0.005 + 2 * self.cfg.noise_k * scenario.realism.pose_noise_std
        self.tables = _cached_tables(self.lim, self.clearance, escape_floors(scenario, self.cfg), self.cfg).to(device)
        k2 = self.K // 2
        # v = 0 classes: the centre does not move (unicycle), as safe as stop when nothing is queued
        self.turn = slice(k2 * self.K, (k2 + 1) * self.K) if not self.lim.stateful else slice(self.stop, self.stop + 1)
        # beams beyond these ranges cannot mark a class: a wall return, or any return (whole grid)
        self.reach_wall = self.tables.radius[WALL] + abs(self.offset)
        self.reach = self.tables.half * math.sqrt(2) + abs(self.offset)
        self.wall_inside = self.reach_wall + abs(self.offset) < self.tables.half - self.tables.cell  # no bounds test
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
        """All beams: points (M, R, 2) in the robot frame, which beams returned (M, R) and which
        returns lie on a segment small enough to be another robot's housing (M, R)."""
        scan, valid = fill_dropouts(scan, self.range_max)
        pts = torch.stack((scan * self.cos_b - self.offset, scan * self.sin_b), -1)
        return pts, valid, housing_returns(pts, scan, valid, self.cfg)

    def near_points(self, scan: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """The returns whose wall clearance could mark a class only (range below ``reach_wall``: about
        10-20 of the 360 beams), flattened over robots in robot order: their robot (T,), x and y (T,),
        and how many each robot has (M,)."""
        scan, valid = fill_dropouts(scan, self.range_max)
        near = valid & (scan < self.reach_wall)
        flat = near.flatten().nonzero().squeeze(1)
        robot, beam = flat // scan.shape[1], flat % scan.shape[1]
        r = scan.flatten().index_select(0, flat)
        return robot, r * self.cos_b.index_select(0, beam) - self.offset, r * self.sin_b.index_select(0, beam), \
            near.sum(-1)

    # ----------------------------------------------------------------- check
    def state_index(self, prev: torch.Tensor) -> torch.Tensor:
        """The table state (M,) of each robot: its previous v-class (0 when stateless)."""
        if self.tables.states == 1:
            return torch.zeros(prev.shape[0], dtype=torch.long, device=prev.device)
        return ((prev[:, 0].clamp(-1, 1) + 1) * self.K / 2 - 0.5).round().long().clamp(0, self.K - 1)

    def unsafe_words(self, x: torch.Tensor, y: torch.Tensor, valid: torch.Tensor, kind: torch.Tensor,
                     state: torch.Tensor) -> torch.Tensor:
        """OR of the unsafe-class words (M, W) of points (x, y) (M, P) of type ``kind`` (M, P)."""
        tab = self.tables
        cell = torch.where(valid, self.cells(x, y), tab.n * tab.n)
        row = (kind * tab.states + state.unsqueeze(-1)) * (tab.n * tab.n + 1) + cell
        return or_fold(tab.table.index_select(0, row.flatten()).view(row.shape + (tab.words,)))

    def cells(self, x: torch.Tensor, y: torch.Tensor, near: bool = False) -> torch.Tensor:
        """Grid cell of points (x, y) (any shape); the empty cell ``n n`` outside the grid. ``near``:
        the points are near returns (range below ``reach_wall``), inside the grid when ``wall_inside``."""
        tab = self.tables
        ix = torch.floor((x + tab.half) * (1.0 / tab.cell)).long()
        iy = torch.floor((y + tab.half) * (1.0 / tab.cell)).long()
        if near and self.wall_inside:
            return ix * tab.n + iy
        inside = (ix >= 0) & (ix < tab.n) & (iy >= 0) & (iy < tab.n)
        return torch.where(inside, ix * tab.n + iy, torch.full_like(ix, tab.n * tab.n))

    def located_words(self, obs: Observation, scan: torch.Tensor, state: torch.Tensor,
                      found: tuple[torch.Tensor, torch.Tensor, torch.Tensor]) -> torch.Tensor:
        """Unsafe words (M, W) with the other robots located (module doc): the near wall returns, less
        those on a located robot's housing, copied into per-robot rows padded to a power of 2 (one
        index_copy, no reduction) and OR-folded, and the located centres by a fold."""
        tab = self.tables
        block = tab.n * tab.n + 1
        cx, cy, parked = found
        robot, x, y, count = self.near_points(scan)
        dx, dy = x.unsqueeze(1) - cx.index_select(0, robot), y.unsqueeze(1) - cy.index_select(0, robot)
        d2 = dx * dx + dy * dy
        cell = torch.where((d2 < self.drop ** 2).any(1), block - 1, self.cells(x, y, near=True))
        words = tab.table.index_select(0, state.index_select(0, robot) * block + cell)  # (T, W)
        most = int(count.max()) if count.numel() else 0
        width = 1 << max(0, (most - 1).bit_length())  # each robot's returns, padded to a power of 2
        start = torch.cumsum(count, 0) - count
        slot = robot * width + torch.arange(robot.shape[0], device=robot.device) - start.index_select(0, robot)
        padded = words.new_zeros(count.shape[0] * width, tab.words).index_copy_(0, slot, words)
        walls = or_fold(padded.view(count.shape[0], width, tab.words))
        kind = torch.where(parked, PARKED, MOVING)
        rows = (kind * tab.states + state.unsqueeze(-1)) * block + self.cells(cx, cy)
        centres = or_fold(tab.table.index_select(0, rows.flatten()).view(rows.shape + (tab.words,)))
        return walls | centres

    def allowed(self, obs: Observation) -> torch.Tensor:
        """(B N, K K) admissible joint classes (k = a_v K + a_w) of every robot; stop always."""
        scan, prev = self.inputs(obs)
        state = self.state_index(prev)
        found = locate(obs, *self.norms, self.goal_radius, self.still) if self.cfg.located else None
        if found is None:
            pts, valid, small = self.points(scan)
            words = self.unsafe_words(pts[..., 0], pts[..., 1], valid, small.long(), state)
        else:
            words = self.located_words(obs, scan, state, found)
        ok = ~unpack_bits(words, self.K * self.K)
        ok[:, self.turn] = True
        ok[:, self.stop] = True
        return ok
