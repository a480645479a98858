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
        culled, and the rest are packed into K = the largest count per robot; (2) each kept circle
        is tested on a window of W beams around its bearing, W = floor(2 max asin(r / d) / dθ) + 3
        (one spare beam on each side); (3) the hits are min-scattered into ``t``. Every tested
        (beam, circle) pair uses the arithmetic of :func:`ray_circles`, so each hit below
        ``range_max`` is bit-identical to the full cast's; beams and circles that are not tested
        could not hit within range, where both read ``range_max``. Cost: B N K W tests.
        """
        picked = self.cull_circles(poses, circles)
        return t if picked is None else self.culled_hits(poses, t, *picked)

    def cull_circles(self, poses: torch.Tensor, circles: torch.Tensor) -> tuple[torch.Tensor, ...] | None:
        """Step (1) of :meth:`cast_circles_culled`: the kept circles (B, N, K, 3), whether each is
        real (B, N, K), their offsets from the lidar (B, N, K, 2) and distances (B, N, K), and the
        window offsets ``arange(W)``; None when no circle is within range."""
        o = self.origins(poses)
        rel = circles[..., :2] - o.unsqueeze(2)  # (B, N, M, 2)
        dist = rel.norm(dim=-1)
        radius = circles[..., 2]
        keep = (radius > 0) & (dist > radius) & (dist - radius < self.cfg.range_max)
        k = int(keep.sum(-1).amax()) if keep.numel() else 0
        if k == 0:
            return None
        if k < circles.shape[2]:  # pack the kept circles first (their order does not matter: a min)
            order = torch.topk(keep.to(torch.float32), k, dim=-1, sorted=False).indices
            circles = torch.gather(circles, 2, order.unsqueeze(-1).expand(-1, -1, -1, 3))
            keep, dist, rel = (torch.gather(keep, 2, order), torch.gather(dist, 2, order),
                               torch.gather(rel, 2, order.unsqueeze(-1).expand(-1, -1, -1, 2)))
        r_beams = self.cos_b.shape[0]
        half_max = float(torch.asin((circles[..., 2] / dist).clamp(max=1.0)).where(keep, 0.0).amax())
        w = min(r_beams, int(half_max * r_beams / math.pi) + 3)
        return circles, keep, rel, dist, torch.arange(w, device=poses.device)

    def culled_hits(self, poses: torch.Tensor, t: torch.Tensor, circles: torch.Tensor, keep: torch.Tensor,
                    rel: torch.Tensor, dist: torch.Tensor, window: torch.Tensor) -> torch.Tensor:
        """Steps (2)-(3) of :meth:`cast_circles_culled` (tensors only: this is what compiles)."""
        b, n, r_beams = t.shape
        o = self.origins(poses)
        ox, oy = o[..., 0:1].unsqueeze(-1), o[..., 1:2].unsqueeze(-1)  # (B, N, 1, 1)
        step = 2 * math.pi / r_beams
        half = torch.asin((circles[..., 2] / dist).clamp(max=1.0)).where(keep, torch.zeros_like(dist))
        bearing = torch.atan2(rel[..., 1], rel[..., 0]) - poses[..., 2:3]
        first = torch.remainder(torch.floor((bearing - half) / step).long() - 1, r_beams)  # one spare beam
        beams = first.unsqueeze(-1) + window  # (B, N, K, W), < 2 R
        beams = torch.where(beams >= r_beams, beams - r_beams, beams)
        yaw = poses[..., 2:3].unsqueeze(-1)
        cy, sy = torch.cos(yaw), torch.sin(yaw)
        trig = self._trig_rows[:, : window.shape[0]][first]  # (B, N, K, W, 2): cos, sin of each beam's angle
        cos_b, sin_b = trig[..., 0], trig[..., 1]
        dx = cy * cos_b - sy * sin_b  # exactly the full cast's direction of each beam
        dy = sy * cos_b + cy * sin_b
        hit = circle_hits(ox, oy, dx, dy, circles)
        hit = torch.where(keep.unsqueeze(-1), hit, torch.full_like(hit, float("inf")))
        flat = t.reshape(b * n, r_beams).clone()
        flat.scatter_reduce_(1, beams.reshape(b * n, -1), hit.reshape(b * n, -1), "amin")
        return flat.view(b, n, r_beams)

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

    def state_dict(self) -> dict[str, torch.Tensor | int | None]:
        """Noise-pool state, so that a resumed run draws the same noise."""
        return {"pool": self._pool, "pool_age": self._pool_age}

    def load_state_dict(self, state: dict) -> None:
        self._pool, self._pool_age = state["pool"], int(state["pool_age"])
