"""The action shield's precomputed geometry: every (v, w) class's braking sweep, rasterised.

For each joint action class k = a_v K + a_w (K x K of them) the robot's reference point is
driven, in its own frame at the moment of the decision, through the horizon the simulator would
execute (:func:`horizon_poses`, with :func:`mrtanav.sim.kinematics.rate_limit` and
:func:`~mrtanav.sim.kinematics.unicycle_step` on the simulator's sub-steps):

1. the command already queued by ``realism.latency_steps`` (1 at most: the previous action),
2. the candidate k for one control period,
3. zero commands until the linear velocity has ramped to 0 at ``robot.lin_acc_max``.

What the robot does not know of its state (its actual velocity lags the commands under the
acceleration limits; with latency the queued command's angular part is only bounded) is covered
by a union: the sweep is computed for a grid of such sub-states and every time sample is replaced
by the disc that holds all of them. A local occupancy grid of ``cell``-sized cells around the robot
then gets, per obstacle type, one bit per class: the class is unsafe if an obstacle point in that
cell could come within the type's clearance of the sweep. Cells are tested at their centre with
their half-diagonal added, the time samples with half their spacing added: conservative.

The tables are bit-packed (60 classes per int64 word), so a robot's check is one gather of its
points' cell rows and an OR over them (:mod:`mrtanav.policies.shield`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.sim.kinematics import rate_limit, unicycle_step
from mrtanav.utils.config import ConfigError, spec

BITS = 60  # classes per int64 word (powers of two below 2^63)


@dataclass(frozen=True)
class ShieldConfig:
    """Margins and resolution of the shield (``docs/shield.md``)."""

    margin: float = spec(0.02, range=(0.0, 1.0), doc="m kept beyond the task's collision thresholds")
    noise_k: float = spec(2.0, range=(0.0, 10.0), doc="lidar noise_std multiples added to every clearance")
    cell: float = spec(0.02, range=(0.005, 0.2), doc="m: occupancy-grid cell side")
    samples: int = spec(4, range=(1, 64), doc="pose samples per physics sub-step")
    responsibility: float = spec(0.5, range=(0.0, 1.0),
                                 doc="share of a moving robot's reach over the horizon this robot keeps clear of")
    velocity_samples: int = spec(3, range=(1, 33), doc="sub-state grid per unknown velocity component")
    gap: float = spec(0.05, range=(0.0, 1.0), doc="m: a scan segment breaks where neighbours are further apart "
                                                  "than gap + gap_per_m x range")
    gap_per_m: float = spec(0.05, range=(0.0, 1.0))
    robot_extent: float = spec(0.17, range=(0.0, 2.0), doc="m: a segment whose bounding box diagonal is below "
                                                           "this is taken for another robot's LDS housing")
    escape: float = spec(0.0, range=(0.0, 0.1), doc="m: inside a robot clearance, a class is still admissible if its "
                                                     "sweep never comes closer to the point than now minus this; "
                                                     "when > 0 no class crosses the collision distance (Eq. 9)")
    located: bool = spec(True, doc="locate the other robots from their goal frames (o_e, o_o) where G >= 2")
    select: str = spec("moving", choices=("nearest", "moving", "probable", "sample"),
                       doc="learned policies, a masked first choice goes to: the admissible class nearest to it in "
                           "(v, w), stop last (nearest); the most probable admissible class that drives (v != 0), "
                           "then turning, then stop (moving); the most probable admissible class (probable); a "
                           "class drawn from the masked joint, seeded by the policy's generator (sample)")


@dataclass(frozen=True)
class Limits:
    """What the sweep needs of a scenario: robot limits, control timing and latency."""

    v_scale: float
    w_scale: float
    v_max: float
    w_max: float
    lin_acc: float | None
    ang_acc: float | None
    dt: float
    substeps: int
    latency: int
    K: int

    @classmethod
    def of(cls, scenario: ScenarioConfig) -> Limits:
        r, t = scenario.robot, scenario.task
        lim = cls(r.v_scale, r.w_scale, r.v_max, r.w_max, r.lin_acc_max, r.ang_acc_max, t.dt, r.substeps,
                  scenario.realism.latency_steps, t.K)
        if lim.latency > 1:
            raise ConfigError(f"shield: realism.latency_steps {lim.latency} > 1 is not supported (the observation "
                              "holds only the previous command, so older queued commands are unknown)")
        if lim.K % 2 == 0:
            raise ConfigError(f"shield: K = {lim.K} has no zero class; the shield needs an odd K (the stop action)")
        return lim

    @property
    def stateful(self) -> bool:
        """Whether the sweep depends on the previous command (latency or acceleration limits)."""
        return self.latency > 0 or self.lin_acc is not None or self.ang_acc is not None

    def brake_periods(self) -> int:
        """Zero-command periods until the linear velocity is 0 from any speed."""
        if self.lin_acc is None:
            return 0
        return int(math.ceil(self.v_max / self.lin_acc / self.dt - 1e-9))

    def horizon_s(self) -> float:
        return (self.latency + 1 + self.brake_periods()) * self.dt

    def values(self) -> torch.Tensor:
        """Normalised command of each class (K,), Eq. 3-4."""
        return (2.0 * torch.arange(self.K, dtype=torch.float64) + 1.0) / self.K - 1.0


def horizon_poses(v0: torch.Tensor, w0: torch.Tensor, cmds: torch.Tensor, lim: Limits, samples: int
                  ) -> torch.Tensor:
    """Positions (..., T, 2) of a robot starting at (0, 0, yaw 0) with velocity (v0, w0) (...,) that
    executes ``cmds`` (..., P, 2) in m/s and rad/s, one per control period, as the simulator steps
    them; ``samples`` poses per sub-step, T = P x substeps x samples (the start is not included)."""
    cmds = torch.stack((cmds[..., 0].clamp(-lim.v_max, lim.v_max), cmds[..., 1].clamp(-lim.w_max, lim.w_max)), -1)
    h = lim.dt / lim.substeps
    pose = torch.zeros(v0.shape + (3,), dtype=cmds.dtype)
    v, w = v0.to(cmds.dtype), w0.to(cmds.dtype)
    out = []
    for p in range(cmds.shape[-2]):  # config time: a few periods x sub-steps, each batched
        for _ in range(lim.substeps):
            v = rate_limit(v, cmds[..., p, 0], lim.lin_acc, h)
            w = rate_limit(w, cmds[..., p, 1], lim.ang_acc, h)
            for j in range(1, samples + 1):
                out.append(unicycle_step(pose, v, w, h * j / samples)[..., :2])
            pose = unicycle_step(pose, v, w, h)
    return torch.stack(out, -2)


def _substates(lim: Limits, a_v: int | None, n: int) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Initial (v, w) (U,) and queued command (U, 2) of every sub-state of previous v-class ``a_v``
    (None: the stateless case, one sub-state at rest)."""
    vals = lim.values()
    if a_v is None:
        z = torch.zeros(1, dtype=torch.float64)
        return z, z, torch.zeros(1, 0, 2, dtype=torch.float64)
    v_prev = vals[a_v] * lim.v_scale
    v_top, w_top = min(lim.v_max, lim.v_scale), min(lim.w_max, lim.w_scale)
    fast_v = lim.lin_acc is None or lim.lin_acc * lim.dt >= 2 * v_top
    if lim.latency == 0:
        v_act = v_prev.reshape(1) if fast_v else torch.linspace(-v_top, v_top, n, dtype=torch.float64)
        w_act = torch.linspace(-w_top, w_top, n, dtype=torch.float64) if lim.ang_acc else torch.zeros(1).double()
        vv, ww = torch.meshgrid(v_act, w_act, indexing="ij")
        return vv.reshape(-1), ww.reshape(-1), torch.zeros(vv.numel(), 0, 2, dtype=torch.float64)
    # latency 1: the previous command runs next; its w-class is unknown here (union), and the actual
    # velocity it starts from is only bounded under acceleration limits
    v_act = torch.linspace(-v_top, v_top, n, dtype=torch.float64) if lim.lin_acc else torch.zeros(1).double()
    w_act = torch.linspace(-w_top, w_top, n, dtype=torch.float64) if lim.ang_acc else torch.zeros(1).double()
    q_w = vals * lim.w_scale
    vv, ww, qq = torch.meshgrid(v_act, w_act, q_w, indexing="ij")
    queued = torch.stack((torch.full_like(qq, float(v_prev)), qq), -1).reshape(-1, 1, 2)
    return vv.reshape(-1), ww.reshape(-1), queued


def sweep_discs(lim: Limits, a_v: int | None, cfg: ShieldConfig) -> tuple[torch.Tensor, torch.Tensor]:
    """Centres (K K, T, 2) and radii (K K, T) of discs that hold the sweep of every class at every
    time sample over all sub-states of previous v-class ``a_v`` (float64)."""
    v0, w0, queued = _substates(lim, a_v, cfg.velocity_samples)
    vals = lim.values()
    kv, kw = torch.meshgrid(vals * lim.v_scale, vals * lim.w_scale, indexing="ij")
    cand = torch.stack((kv.reshape(-1), kw.reshape(-1)), -1)  # (KK, 2)
    u, kk = v0.numel(), cand.shape[0]
    nb = lim.brake_periods()
    cmds = torch.cat((queued.unsqueeze(1).expand(u, kk, queued.shape[1], 2),
                      cand.view(1, kk, 1, 2).expand(u, kk, 1, 2),
                      torch.zeros(u, kk, nb, 2, dtype=torch.float64)), 2)
    xy = horizon_poses(v0.view(u, 1).expand(u, kk), w0.view(u, 1).expand(u, kk), cmds, lim, cfg.samples)
    lo, hi = xy.amin(0), xy.amax(0)  # (KK, T, 2) over sub-states
    centre = (lo + hi) / 2
    radius = (xy - centre).norm(dim=-1).amax(0)
    return centre, radius


@dataclass
class ShieldTables:
    """Bit-packed unsafe-class sets per (obstacle type, state, cell); see the module doc.

    ``table`` (types x states x (cells + 1), words) int64, the last cell of each block empty (points
    outside the grid); ``half`` the grid's half side; ``n`` cells per side; ``clearance`` per type;
    ``radius`` per type: no point further than this from the robot centre marks any class unsafe.
    """

    table: torch.Tensor
    half: float
    cell: float
    n: int
    states: int
    clearance: tuple[float, ...]
    K: int
    radius: tuple[float, ...] = ()

    @property
    def words(self) -> int:
        return self.table.shape[-1]

    def to(self, device: torch.device | str) -> ShieldTables:
        return ShieldTables(self.table.to(device), self.half, self.cell, self.n, self.states, self.clearance, self.K,
                            self.radius)


def pack_bits(unsafe: torch.Tensor) -> torch.Tensor:
    """(..., C) bool -> (..., ceil(C / BITS)) int64 words; class c is bit c % BITS of word c // BITS."""
    c = unsafe.shape[-1]
    w = -(-c // BITS)
    pad = torch.zeros(unsafe.shape[:-1] + (w * BITS - c,), dtype=torch.bool, device=unsafe.device)
    bits = torch.cat((unsafe, pad), -1).view(unsafe.shape[:-1] + (w, BITS)).long()
    weights = torch.pow(2, torch.arange(BITS, dtype=torch.long, device=unsafe.device))
    return (bits * weights).sum(-1)


_SHIFTS: dict[torch.device, torch.Tensor] = {}


def unpack_bits(words: torch.Tensor, c: int) -> torch.Tensor:
    """Inverse of :func:`pack_bits`: (..., W) int64 -> (..., c) bool (through the words' bytes)."""
    shifts = _SHIFTS.get(words.device)
    if shifts is None:
        shifts = _SHIFTS.setdefault(words.device, torch.arange(8, dtype=torch.uint8, device=words.device))
    w = words.shape[-1]
    little = words.contiguous().view(torch.uint8).view(words.shape[:-1] + (w, 8))
    if not _LITTLE:
        little = little.flip(-1)
    bits = (little.unsqueeze(-1) >> shifts) & 1  # (..., W, 8 bytes, 8 bits): bit b of the word at 8 byte + b
    return bits.view(words.shape[:-1] + (w, 64))[..., :BITS].reshape(words.shape[:-1] + (w * BITS,))[..., :c].bool()


_LITTLE = __import__("sys").byteorder == "little"


def build_tables(lim: Limits, clearances: tuple[float, ...], cfg: ShieldConfig,
                 floors: tuple[float | None, ...] | None = None) -> ShieldTables:
    """Rasterise every state's sweep discs onto the grid for each clearance (module doc). A type with a
    ``floors`` entry (m, not None) lets a robot already inside its clearance escape: a class is then
    unsafe only if its sweep also comes closer to the cell than the cell's centre is now (minus
    ``cfg.escape``) or within the floor of it; the robot may back away, turn or pass sideways, never
    close in, and never cross the floor."""
    floors = floors or (None,) * len(clearances)
    states = [None] if not lim.stateful else list(range(lim.K))
    discs = [sweep_discs(lim, a, cfg) for a in states]
    reach = max(float((c.norm(dim=-1) + r).amax()) for c, r in discs)
    spacing = lim.v_max * lim.dt / lim.substeps / cfg.samples / 2  # half a time sample's travel
    extra = cfg.cell * math.sqrt(0.5) + spacing + 1e-3  # + float32 distance rounding
    half = max(clearances) + extra + reach + cfg.cell
    n = int(math.ceil(2 * half / cfg.cell))
    half = n * cfg.cell / 2
    centres = (torch.arange(n, dtype=torch.float64) + 0.5) * cfg.cell - half
    gx, gy = torch.meshgrid(centres, centres, indexing="ij")  # cell (ix, iy) -> index ix n + iy
    grid = torch.stack((gx.reshape(-1), gy.reshape(-1)), -1)  # (C, 2)
    blocks = torch.zeros(len(clearances), len(states), n * n + 1, -(-lim.K ** 2 // BITS), dtype=torch.long)
    for s, (centre, radius) in enumerate(discs):  # config time: one state at a time, chunked over classes
        kk, t_n = radius.shape
        gap = torch.empty(grid.shape[0], kk, dtype=torch.float32)
        flat_c, flat_r = centre.reshape(-1, 2).float(), radius.reshape(-1).float()
        for lo in range(0, kk, 32):
            hi = min(kk, lo + 32)
            d = torch.cdist(grid.float(), flat_c[lo * t_n:hi * t_n]) - flat_r[lo * t_n:hi * t_n]
            gap[:, lo:hi] = d.view(-1, hi - lo, t_n).amin(-1)
        closer = gap < grid.float().norm(dim=-1, keepdim=True) - cfg.escape
        for t, (clear, floor) in enumerate(zip(clearances, floors)):
            unsafe = gap < clear + extra
            if floor is not None:
                unsafe &= closer | (gap < floor + extra)
            blocks[t, s, :-1] = pack_bits(unsafe)
    radius = tuple(c + extra + reach + cfg.cell for c in clearances)
    return ShieldTables(blocks.reshape(-1, blocks.shape[-1]), half, cfg.cell, n, len(states), tuple(clearances),
                        lim.K, radius)
