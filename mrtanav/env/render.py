"""Matplotlib drawing of one world: arena, obstacles, robots, goals, lidar and trails."""

from __future__ import annotations

import numpy as np

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.rules import CATEGORY_NAMES

ROBOT_COLOURS = [(1.0, 0.0, 0.0), (0.1, 0.8, 0.1), (0.1, 0.3, 1.0), (0.9, 0.6, 0.0),
                 (0.6, 0.0, 0.8), (0.0, 0.7, 0.7), (0.5, 0.3, 0.1), (0.9, 0.3, 0.6)]


def render_frame(cfg: ScenarioConfig, poses: np.ndarray, goals: np.ndarray, parked: np.ndarray,
                 scan: np.ndarray | None, trails: np.ndarray, lidar_offset: float, time_s: float,
                 size_px: int = 480, circles: np.ndarray | None = None, movers: np.ndarray | None = None,
                 caption: str | None = None, boxes: np.ndarray | None = None,
                 collided: np.ndarray | None = None) -> np.ndarray:
    """An RGB image (H, W, 3) uint8 of the world (Agg backend, no display needed).

    ``circles`` (M, 3) are this world's static circles (the scenario's and its random obstacles;
    default: the scenario's), ``movers`` (Mm, 3) the moving obstacles' centres and radii (drawn
    hatched), ``boxes`` (Mb, 4) this world's boxes (default: the scenario's), ``scan`` the robots'
    last lidar ranges (None: no rays drawn), ``collided`` (N,) each robot's collision category
    (0: none; 1, 2, 3: A, B, C), drawn as a red X over the robot with the category's letter."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, Rectangle

    fig = Figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    a = cfg.geometry.arena
    w = a.wall_thickness
    ax.add_patch(Rectangle((a.xmin - w, a.ymin - w), a.xmax - a.xmin + 2 * w, a.ymax - a.ymin + 2 * w,
                           color="0.35"))
    ax.add_patch(Rectangle((a.xmin, a.ymin), a.xmax - a.xmin, a.ymax - a.ymin, color="white"))
    for cx, cy, hx, hy in (cfg.geometry.boxes if boxes is None else [b for b in boxes if b[2] > 0]):
        ax.add_patch(Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color="0.35"))
    for cx, cy, r in (cfg.geometry.circles if circles is None else circles):
        ax.add_patch(Circle((cx, cy), r, color="0.35"))
    for cx, cy, r in ([] if movers is None else movers):
        ax.add_patch(Circle((cx, cy), r, facecolor=(1.0, 0.85, 0.6), edgecolor="0.3", hatch="///", lw=1))
    for k, (gx, gy) in enumerate(goals):
        ax.add_patch(Circle((gx, gy), cfg.task.goal_radius, fill=False, lw=1.5, ls="--", color="0.2"))
        ax.text(gx, gy, f"g{k}", ha="center", va="center", fontsize=8)
    beams = len(scan[0]) if scan is not None and len(scan) else 0
    ang = np.arange(beams) * 2 * np.pi / max(beams, 1)
    for i, (x, y, yaw) in enumerate(poses):
        col = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        if len(trails) > 1:
            ax.plot(trails[:, i, 0], trails[:, i, 1], color=col, lw=1, alpha=0.6)
        lx, ly = x - lidar_offset * np.cos(yaw), y - lidar_offset * np.sin(yaw)
        if beams:
            ret = scan[i] < cfg.lidar.range_max - 1e-6  # draw real returns only
            hx = lx + scan[i][ret] * np.cos(yaw + ang[ret])
            hy = ly + scan[i][ret] * np.sin(yaw + ang[ret])
            ax.scatter(hx, hy, s=1, color=col, alpha=0.5)
        ax.add_patch(Circle((x, y), cfg.task.R, color=col, alpha=0.35 if parked[i] else 0.8))
        ax.plot([x, x + cfg.task.R * np.cos(yaw)], [y, y + cfg.task.R * np.sin(yaw)], color="k", lw=1.5)
        if collided is not None and collided[i] > 0:
            _mark_collision(ax, x, y, cfg.task.R, CATEGORY_NAMES.get(int(collided[i]), "?"))
    ax.text(a.xmin, a.ymax + 0.02, f"t = {time_s:.1f} s" + (f"  {caption}" if caption else ""), fontsize=8,
            va="bottom")
    ax.set_xlim(a.xmin - w - 0.05, a.xmax + w + 0.05)
    ax.set_ylim(a.ymin - w - 0.05, a.ymax + w + 0.05)
    ax.set_aspect("equal")
    ax.axis("off")
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    return img


COLLISION_MARK = (0.85, 0.0, 0.0)  # the red of a collided robot's X and its category letter


def _mark_collision(ax, x: float, y: float, r: float, letter: str) -> None:  # noqa: ANN001
    """A red X over a robot of radius ``r`` at (x, y), its collision category ``letter`` beside it."""
    from matplotlib import patheffects

    halo = [patheffects.withStroke(linewidth=4.5, foreground="white")]  # visible on a red robot too
    d = 1.3 * r
    for sx in (-1, 1):
        ax.plot([x - d, x + d], [y - sx * d, y + sx * d], color=COLLISION_MARK, lw=2.5, solid_capstyle="round",
                path_effects=halo)
    ax.text(x + d, y + d, letter, color=COLLISION_MARK, fontsize=10, fontweight="bold", ha="left", va="bottom",
            path_effects=halo)
