"""LDS-01 lidar model: batched ray casting of B x N robots x R beams in one pass."""

from __future__ import annotations

import math
from collections.abc import Callable

import torch

from mrtanav.sim.config import LidarConfig
from mrtanav.sim.geometry import circle_hits, ray_arena, ray_boxes, ray_circles

_POOL_MIN_BATCH = 1 << 16  # readings per scan from which the pool is used
_POOL_FACTOR = 4  # pool size = 4 x readings per scan
_POOL_REFRESH = 64  # scans between redraws of the pool


def readings(hits: torch.Tensor, noise: torch.Tensor, std: float, range_min: float,
             range_max: float) -> torch.Tensor:
    """Readings from exact hits and standard-normal ``noise``: noise only on real returns (the
    factor is 1 below ``range_max`` and 0 for "no return"), then clamped to the sensor's range."""
    factor = ((range_max - hits) * 1e6).clamp(0.0, 1.0)
    r = hits.clamp_max(range_max) + (std * noise) * factor
    return r.clamp(range_min, range_max)


class Lidar:
    """360-beam scanner mounted ``offset`` m behind each robot's reference point.

    Beam k points ``2 pi k / beams`` rad counter-clockwise from the heading. A reading is the hit
    distance plus Gaussian noise (sigma ``noise_std``), clamped to ``[range_min, range_max]``; a
    beam with no return within ``range_max`` reads exactly ``range_max`` (the authors replace
    Gazebo's ``inf`` by 3.5).

    Noise: drawing 737k fresh normals per step (1024 envs x 2 robots x 360 beams) costs more than
    the whole ray cast on a CPU (torch's generator is single-threaded), so scans of >= 65,536
    readings read their noise from a pool of 4x that many standard-normal samples at a random
    offset per scan, and the pool is redrawn every 64 scans. Each reading is still N(0, sigma^2);
    readings of different steps are independent whenever their windows do not overlap. Small
    batches draw fresh noise.
    """

    def __init__(self, cfg: LidarConfig, device: torch.device, dtype: torch.dtype = torch.float32):
        self.cfg = cfg
        angles = torch.arange(cfg.beams, device=device, dtype=torch.float64) * (2 * math.pi / cfg.beams)
        self.cos_b = torch.cos(angles).to(dtype)
        self.sin_b = torch.sin(angles).to(dtype)
        trig = torch.stack((self.cos_b, self.sin_b), -1)  # (R, 2)
        # _trig_rows[i, w] = (cos, sin) of beam (i + w) mod R: a window of W beams from beam i is
        # the contiguous row _trig_rows[i, :W], one row copy per (robot, circle) instead of a
        # gather per beam (1.6x faster culled hits at N = 32)
        wrap = (torch.arange(cfg.beams, device=device)[:, None] + torch.arange(cfg.beams, device=device)) % cfg.beams
        self._trig_rows = trig[wrap]  # (R, R, 2)
        self._pool: torch.Tensor | None = None
        self._pool_age = 0

    def origins(self, poses: torch.Tensor) -> torch.Tensor:
        """Lidar centres (..., 2) of robots at ``poses`` (..., 3)."""
        c, s = torch.cos(poses[..., 2]), torch.sin(poses[..., 2])
        return torch.stack((poses[..., 0] - self.cfg.offset * c, poses[..., 1] - self.cfg.offset * s), -1)

    def cast(self, poses: torch.Tensor, bounds: torch.Tensor | None, boxes: torch.Tensor | None,
             circles: torch.Tensor | None) -> torch.Tensor:
        """Exact (noise-free, unclipped) hit distances (B, N, R) from each robot's lidar.

        ``boxes`` is (B or 1, M, 4); ``circles`` (B, N, M, 3) holds, per observing robot, every
        circle it can see (static, moving and the other robots' housings); padding circles have
        radius 0 and are never hit.
        """
        yaw = poses[..., 2:3]
        cy, sy = torch.cos(yaw), torch.sin(yaw)
        dx = cy * self.cos_b - sy * self.sin_b  # (B, N, R) = cos(yaw + beam angle)
        dy = sy * self.cos_b + cy * self.sin_b
        o = self.origins(poses)
        ox, oy = o[..., 0:1], o[..., 1:2]
        t = torch.full_like(dx, float("inf")) if bounds is None else ray_arena(ox, oy, dx, dy, bounds)
        if boxes is not None and boxes.shape[-2] > 0:
            t = torch.minimum(t, ray_boxes(ox, oy, dx, dy, boxes[:, None, None]))
        if circles is not None and circles.shape[-2] > 0:
            t = torch.minimum(t, ray_circles(ox, oy, dx, dy, circles))
        return t

    def cast_circles_culled(self, poses: torch.Tensor, circles: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """``t`` (B, N, R) lowered by the hits on ``circles`` (B, N, M, 3), testing only the beams
        that can hit a circle within range: the same readings as :meth:`cast` with the circles.

        A ray cast against every circle costs B N M R tests, though at most a few circles lie
        within ``range_max`` and a circle of radius r at distance d spans only the beams within
        asin(r / d) of its bearing. So: (1) circles whose near surface is beyond ``range_max``,
        padding (r = 0) and circles around the lidar (never seen, as in :func:`ray_circles`) are
        culled, and the P kept (robot, circle) pairs of the whole batch are listed flat; (2) each
        pair is tested on a window of W beams around its bearing, W = floor(2 asin(r / d) / dθ) + 4
        (spare beams on both sides), in two buckets: pairs that fit ``FAR_WINDOW`` beams (most of
        them: far circles), and the rest on the widest window they need; (3) the hits are
        min-scattered into ``t``. Every tested (beam, circle) pair uses the arithmetic of
        :func:`ray_circles`, so each hit below ``range_max`` is bit-identical to the full cast's;
        beams and circles that are not tested could not hit within range, where both read
        ``range_max``. Cost: about P x ``FAR_WINDOW`` tests instead of B N M R.
        """
        return self.min_hits(t.clone(), [self.bucket_hits(poses, *b) for b in self.cull_circles(poses, circles)])

    FAR_WINDOW = 8  # beams per far pair: a 0.055 m housing beyond ~1.3 m, a 0.15 m cylinder beyond ~3.4 m

    def cull_circles(self, poses: torch.Tensor, circles: torch.Tensor, hide: torch.Tensor | None = None
                     ) -> list[tuple[torch.Tensor, ...]]:
        """Steps (1)-(2) of :meth:`cast_circles_culled`: per non-empty bucket, the kept pairs' rows
        into (B N) (P,), their circles (P, 3), offsets from the lidar (P, 2), distances (P,) and the
        window offsets ``arange(W)``.

        ``circles`` is (B, N, M, 3) (per observing robot) or (B, M, 3): one list per environment
        seen by all of its robots (no (B, N, M, 3) copy; at N = 32 building it cost as much as the
        culling), with ``hide`` (N, M) marking the pairs that are never seen (a robot's own housing).
        """
        b, n = poses.shape[:2]
        shared = circles.dim() == 3
        m = circles.shape[-2]
        o = self.origins(poses)
        cx, cy, radius = (c.unsqueeze(1) if shared else c for c in circles.unbind(-1))
        rx, ry = cx - o[..., 0:1], cy - o[..., 1:2]  # (B, N, M): the circles' offsets from each lidar
        d_sq = torch.addcmul(rx * rx, ry, ry)
        r_sq = radius * radius
        # kept: real (r > 0), not around the lidar (d > r), near surface within range (d - r < range_max)
        keep = (radius > 0) & (d_sq > r_sq) & (d_sq < (radius + self.cfg.range_max).square())
        if hide is not None:
            keep = keep & ~hide
        # far: spans < 5 beams, so need <= FAR_WINDOW below (a conservative bound on r / d: a pair
        # near the bound goes to the near bucket, whose window is wider; a wider window changes no hit)
        r_beams = self.cos_b.shape[0]
        far = r_sq < d_sq * (math.sin((self.FAR_WINDOW - 3) * math.pi / r_beams) ** 2 * (1 - 1e-4))
        out = []
        for sel, w in ((keep & far, self.FAR_WINDOW), (keep & ~far, None)):
            flat = sel.reshape(-1).nonzero().squeeze(-1)  # (P,) into (B N M)
            if flat.numel() == 0:
                continue
            rows = torch.div(flat, m, rounding_mode="floor")
            src = torch.div(rows, n, rounding_mode="floor") * m + (flat - rows * m) if shared else flat
            circ = circles.reshape(-1, 3).index_select(0, src)
            rel = torch.stack((rx.reshape(-1).index_select(0, flat), ry.reshape(-1).index_select(0, flat)), -1)
            dist = d_sq.reshape(-1).index_select(0, flat).sqrt()
            if w is None:  # beams spanned, + 1 on each side, + 1 against float rounding of the bound
                need = (torch.asin((circ[:, 2] / dist).clamp(max=1.0)) * (r_beams / math.pi)).floor() + 4
                w = min(r_beams, int(need.amax()))
            out.append((rows, circ, rel, dist, torch.arange(w, device=poses.device)))
        return out

    def bucket_hits(self, poses: torch.Tensor, rows: torch.Tensor, circles: torch.Tensor, rel: torch.Tensor,
                    dist: torch.Tensor, window: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Step (3) of :meth:`cast_circles_culled` for one bucket of P pairs: the flat indices into
        (B N R) of the P W tested beams and their hit distances, both (P W,) (tensors only: this is
        what compiles)."""
        b, n = poses.shape[:2]
        r_beams = self.cos_b.shape[0]
        o = self.origins(poses).reshape(b * n, 2)[rows]  # (P, 2)
        ox, oy = o[:, 0:1], o[:, 1:2]
        yaw = poses.reshape(b * n, 3)[rows, 2:3]  # (P, 1)
        step = 2 * math.pi / r_beams
        half = torch.asin((circles[:, 2] / dist).clamp(max=1.0))
        bearing = torch.atan2(rel[:, 1], rel[:, 0]) - yaw[:, 0]
        first = torch.remainder(torch.floor((bearing - half) / step).long() - 1, r_beams)  # one spare beam
        beams = first.unsqueeze(-1) + window  # (P, W), < 2 R
        beams = torch.where(beams >= r_beams, beams - r_beams, beams)
        cy, sy = torch.cos(yaw), torch.sin(yaw)
        trig = self._trig_rows[:, : window.shape[0]][first]  # (P, W, 2): cos, sin of each beam's angle
        cos_b, sin_b = trig[..., 0], trig[..., 1]
        dx = cy * cos_b - sy * sin_b  # exactly the full cast's direction of each beam
        dy = sy * cos_b + cy * sin_b
        hit = circle_hits(ox, oy, dx, dy, circles)
        return (rows.unsqueeze(-1) * r_beams + beams).reshape(-1), hit.reshape(-1)

    @staticmethod
    def min_hits(t: torch.Tensor, parts: list[tuple[torch.Tensor, torch.Tensor]]) -> torch.Tensor:
        """Lower ``t`` (B, N, R) **in place** by the (index, hit) pairs of every bucket, in one
        min-scatter (no copy of ``t``: one fewer pass over B N R readings per bucket, which at
        N = 32 costs as much as the tests themselves); returns ``t``."""
        if parts:
            idx = parts[0][0] if len(parts) == 1 else torch.cat([p[0] for p in parts])
            hit = parts[0][1] if len(parts) == 1 else torch.cat([p[1] for p in parts])
            t.view(-1).scatter_reduce_(0, idx, hit, "amin")
        return t

    def noise(self, shape: tuple[int, ...], like: torch.Tensor, generator: torch.Generator | None) -> torch.Tensor:
        """Standard-normal noise of ``shape`` for one scan (zeros when ``noise_std`` is 0)."""
        if self.cfg.noise_std <= 0:
            return torch.zeros(shape, device=like.device, dtype=like.dtype)
        return self._noise(torch.Size(shape), like, generator)

    def _noise(self, shape: torch.Size, like: torch.Tensor, generator: torch.Generator | None) -> torch.Tensor:
        n = math.prod(shape)
        if n < _POOL_MIN_BATCH:
            return torch.randn(shape, generator=generator, device=like.device, dtype=like.dtype)
        if self._pool is None or self._pool_age >= _POOL_REFRESH or self._pool.numel() < _POOL_FACTOR * n:
            size = max(_POOL_FACTOR * n, 0 if self._pool is None else self._pool.numel())
            self._pool = torch.randn(size, generator=generator, device=like.device, dtype=like.dtype)
            self._pool_age = 0
        self._pool_age += 1
        size = self._pool.numel()
        start = int(torch.randint(0, size - n + 1, (1,), generator=generator, device=like.device))
        return self._pool[start:start + n].view(shape)

    def measure(self, hits: torch.Tensor, generator: torch.Generator | None,
                readings_fn: Callable | None = None) -> torch.Tensor:
        """Turn exact hit distances into LDS-01 readings (noise, min/max range).

        ``readings_fn`` replaces :func:`readings` (e.g. by a compiled copy)."""
        cfg = self.cfg
        noise = self.noise(hits.shape, hits, generator)
        return (readings_fn or readings)(hits, noise, cfg.noise_std, cfg.range_min, cfg.range_max)

    def drop(self, r: torch.Tensor, generator: torch.Generator | None) -> torch.Tensor:
        """Lidar dropouts: each reading independently reads ``range_max`` with probability
        ``dropout`` (an LDS-01 that gets no return reports nothing; ROS drivers publish it as inf or
        0, which the deployment core maps to range_max too). No random draw when ``dropout`` is 0."""
        p = self.cfg.dropout
        if p <= 0:
            return r
        lost = torch.rand(r.shape, generator=generator, device=r.device, dtype=r.dtype) < p
        return r.masked_fill(lost, self.cfg.range_max)

    def state_dict(self) -> dict[str, torch.Tensor | int | None]:
        """Noise-pool state, so that a resumed run draws the same noise."""
        return {"pool": self._pool, "pool_age": self._pool_age}

    def load_state_dict(self, state: dict) -> None:
        self._pool, self._pool_age = state["pool"], int(state["pool_age"])
