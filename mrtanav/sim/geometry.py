"""Batched 2-D geometry: distances from points to surfaces and ray casts.

All functions broadcast over leading dimensions and work on any device. Shapes use
``...`` for the leading batch (typically B envs x N robots [x R rays]) and ``M`` for the
number of shapes. Conventions: an axis-aligned box is (cx, cy, hx, hy) with half sizes;
a circle is (cx, cy, r); the arena is the inside of a rectangle (its fence's inner faces).
Rays return the hit distance along a unit direction, ``inf`` where nothing is hit.
"""

from __future__ import annotations

import torch

_EPS = 1e-12
MISS = 1e9  # distance standing for "no hit" in branch-free ray casts


def arena_distance(p: torch.Tensor, bounds: torch.Tensor) -> torch.Tensor:
    """Distance from points ``p`` (..., 2) inside the arena to its nearest wall face.

    ``bounds`` = (xmin, xmax, ymin, ymax). Negative outside the arena. Written as four whole-tensor
    operations (``min(p - lo, hi - p)`` per axis, then the nearer axis), the same arithmetic as
    the per-coordinate form.
    """
    b = bounds.view(2, 2)  # rows (xmin, xmax), (ymin, ymax)
    return torch.minimum(p - b[:, 0], b[:, 1] - p).amin(-1)


def box_distance(p: torch.Tensor, boxes: torch.Tensor) -> torch.Tensor:
    """Signed distance (..., M) from points ``p`` (..., 2) to boxes (..., M, 4); < 0 inside."""
    q = (p.unsqueeze(-2) - boxes[..., :2]).abs() - boxes[..., 2:]
    outside = q.clamp_min(0.0).norm(dim=-1)
    inside = q.max(dim=-1).values.clamp_max(0.0)
    return outside + inside


def circle_distance(p: torch.Tensor, circles: torch.Tensor) -> torch.Tensor:
    """Signed distance (..., M) from points ``p`` (..., 2) to circles (..., M, 3); < 0 inside."""
    return (p.unsqueeze(-2) - circles[..., :2]).norm(dim=-1) - circles[..., 2]


def ray_arena(ox: torch.Tensor, oy: torch.Tensor, dx: torch.Tensor, dy: torch.Tensor,
              bounds: torch.Tensor) -> torch.Tensor:
    """Hit distance of rays from inside the arena to its walls.

    ``ox, oy`` broadcast against the direction components ``dx, dy`` (e.g. (B, N, 1) and
    (B, N, R)). Along x the wall ahead is at ``max((xmax - ox)/dx, (xmin - ox)/dx)`` (one term is
    negative); likewise along y; the hit is the nearer of the two. Branch-free on purpose: boolean
    masks are several times slower than arithmetic on the CPU. Finite for every ray from inside.
    """
    ax = (bounds[1] - ox).clamp_min(1e-9)
    bx = (bounds[0] - ox).clamp_max(-1e-9)
    ay = (bounds[3] - oy).clamp_min(1e-9)
    by = (bounds[2] - oy).clamp_max(-1e-9)
    inv_x, inv_y = dx.reciprocal(), dy.reciprocal()
    tx = torch.maximum(ax * inv_x, bx * inv_x)
    ty = torch.maximum(ay * inv_y, by * inv_y)
    return torch.minimum(tx, ty)


def ray_boxes(ox: torch.Tensor, oy: torch.Tensor, dx: torch.Tensor, dy: torch.Tensor,
              boxes: torch.Tensor) -> torch.Tensor:
    """Nearest hit distance of rays against axis-aligned boxes (slab method).

    ``ox, oy, dx, dy`` broadcast to the ray shape S; ``boxes`` is (..., M, 4) with its leading
    dimensions broadcastable to S minus the ray axis, e.g. rays (B, N, R) and boxes (B, 1, 1, M, 4).
    A ray starting inside a box hits it at distance 0. Returns (S) with ``inf`` for no hit.
    """
    o_x, o_y = ox.unsqueeze(-1), oy.unsqueeze(-1)
    inv_x = 1.0 / torch.where(dx.abs() < _EPS, torch.full_like(dx, _EPS), dx).unsqueeze(-1)
    inv_y = 1.0 / torch.where(dy.abs() < _EPS, torch.full_like(dy, _EPS), dy).unsqueeze(-1)
    lo_x = (boxes[..., 0] - boxes[..., 2] - o_x) * inv_x
    hi_x = (boxes[..., 0] + boxes[..., 2] - o_x) * inv_x
    lo_y = (boxes[..., 1] - boxes[..., 3] - o_y) * inv_y
    hi_y = (boxes[..., 1] + boxes[..., 3] - o_y) * inv_y
    t_near = torch.maximum(torch.minimum(lo_x, hi_x), torch.minimum(lo_y, hi_y))
    t_far = torch.minimum(torch.maximum(lo_x, hi_x), torch.maximum(lo_y, hi_y))
    hit = (t_far >= t_near) & (t_far >= 0)
    t = torch.where(hit, t_near.clamp_min(0.0), torch.full_like(t_near, float("inf")))
    return t.amin(dim=-1)


def ray_circles(ox: torch.Tensor, oy: torch.Tensor, dx: torch.Tensor, dy: torch.Tensor,
                circles: torch.Tensor) -> torch.Tensor:
    """Nearest hit distance of rays against circles.

    ``ox, oy`` (..., 1) and ``dx, dy`` (..., R) as in :func:`ray_arena`; ``circles`` (..., M, 3)
    with the same leading dimensions (e.g. (B, N, M, 3): per observing robot, what it can see).
    Padding circles have radius 0 (they are never hit: a zero-width chord counts as a miss).
    Returns (..., R); a miss is a distance >= ``MISS`` (1e9).

    The loop runs over the few circles (M), never over environments, robots or beams. A miss
    (the ray's line passes the circle: ``r^2 - perp^2 < 0``; or the circle lies behind: the near
    hit is negative) adds a large penalty computed with clamps, which on a CPU is several times
    faster than boolean masks or NaN tricks. A lidar inside a circle does not see it.
    """
    t = torch.full_like(dx, float("inf"))
    for m in range(circles.shape[-2]):
        t = torch.minimum(t, circle_hits(ox, oy, dx, dy, circles[..., m, :]))
    return t


def circle_hits(ox: torch.Tensor, oy: torch.Tensor, dx: torch.Tensor, dy: torch.Tensor,
                circle: torch.Tensor) -> torch.Tensor:
    """Hit distances of rays against one circle per leading index (the arithmetic of
    :func:`ray_circles`): ``circle`` (..., 3) broadcast against ``dx, dy`` (..., R) as (..., 1)."""
    rel_x = circle[..., 0:1] - ox
    rel_y = circle[..., 1:2] - oy
    r_sq = circle[..., 2:3].square()
    along = rel_x * dx + rel_y * dy
    perp = rel_x * dy - rel_y * dx
    disc = r_sq - perp * perp
    hit = along - disc.clamp_min(1e-30).sqrt()  # not 0: sqrt(0) is ~6x slower on x86 CPUs
    miss = (disc - 1e-12).clamp_max(0.0) + hit.clamp_max(0.0)  # < 0 exactly for misses
    return hit - MISS * miss.sign()
