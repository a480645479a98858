"""Pictures of a scenario's world (``mrtanav scenario draw``, the gallery of ``docs/scenarios.md``).

Two views, drawn with matplotlib's Agg backend (no display needed):

* the **plan** (``layouts=0``): the arena and its fence, the static boxes and circles, the moving
  obstacles (hatched, with their velocity or waypoint loop), the fixed starts (robot discs with
  their heading) or the region random starts are drawn from (blue), the fixed goals, the table's
  goal candidates (one colour per goal) or the region random goals are drawn from (green). Random
  starts, goals and obstacles are shown as one draw of them (seed ``seed``; obstacles hatched);
* ``layouts=K`` **sampled layouts**: K worlds of the environment as its first reset (seed
  ``seed``) draws them: starts, goals and every obstacle, one panel each.

Every panel is ``size_px`` pixels square; K panels are laid out on a grid of ceil(sqrt(K)) columns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.render import ROBOT_COLOURS
from mrtanav.utils.files import atomic_path

MAX_LAYOUTS = 16
WALL, START, GOAL, RANDOM = "0.35", (0.55, 0.7, 1.0), (0.45, 0.8, 0.45), "0.6"
GOAL_COLOURS = [(0.85, 0.1, 0.1), (0.1, 0.35, 0.9), (0.1, 0.6, 0.1), (0.85, 0.55, 0.0), (0.55, 0.0, 0.75),
                (0.0, 0.6, 0.6), (0.5, 0.3, 0.1), (0.85, 0.3, 0.55)]


@dataclass(frozen=True)
class Layout:
    """One drawn world: robot starts (N, 3), goals (G, 2), every circle (M, 3) and box (Mb, 4)."""

    starts: np.ndarray
    goals: np.ndarray
    circles: np.ndarray
    boxes: np.ndarray


def sample_layouts(cfg: ScenarioConfig, k: int, seed: int) -> list[Layout]:
    """The first ``k`` worlds that the environment's first reset draws with ``seed``."""
    from mrtanav.env.vec_env import BatchedEnv

    env = BatchedEnv(cfg, num_envs=k, device="cpu", seed=seed, compile=False)
    env.reset()
    out = []
    for b in range(k):
        circles = env.sim.circles[b][env.sim.circle_valid[b]].numpy().reshape(-1, 3)
        boxes = env.sim.boxes[min(b, env.sim.boxes.shape[0] - 1)].numpy().reshape(-1, 4)  # (1, M, 4) when shared
        out.append(Layout(env.poses[b].numpy(), env.goals[b].numpy(), circles, boxes[boxes[:, 2] > 0]))
    env.close()
    return out


def check_layouts(layouts: Any, what: str = "--layouts") -> int:
    """``layouts``: an integer in 0..MAX_LAYOUTS (0 = the plan), else a ValueError naming ``what``."""
    if isinstance(layouts, bool) or not isinstance(layouts, int) or not 0 <= layouts <= MAX_LAYOUTS:
        raise ValueError(f"{what} must be an integer in 0..{MAX_LAYOUTS} (0: the plan), got {layouts!r}")
    return layouts


def world_figure(cfg: ScenarioConfig, layouts: int = 0, seed: int = 0, size_px: int = 480) -> Any:
    """A matplotlib Figure of the plan (``layouts`` 0) or of ``layouts`` sampled worlds."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    check_layouts(layouts, "layouts")
    if isinstance(size_px, bool) or not isinstance(size_px, int) or not 64 <= size_px <= 4096:
        raise ValueError(f"size_px must be an integer in 64..4096, got {size_px!r}")
    panels = max(layouts, 1)
    cols = math.ceil(math.sqrt(panels))
    rows = math.ceil(panels / cols)
    fig = Figure(figsize=(cols * size_px / 100, rows * size_px / 100), dpi=100)
    FigureCanvasAgg(fig)
    font = max(5.0, 7.0 * size_px / 480)
    if layouts == 0:
        drawn = cfg.obstacles.count or cfg.obstacles.boxes or "random" in (cfg.starts.mode, cfg.goals.mode)
        random = sample_layouts(cfg, 1, seed)[0] if drawn else None
        _plan(_panel(fig, cfg, 0, rows, cols), cfg, random, seed, font)
        return fig
    for i, lay in enumerate(sample_layouts(cfg, layouts, seed)):
        ax = _panel(fig, cfg, i, rows, cols)
        _static(ax, cfg, lay.circles, lay.boxes)
        _robots(ax, cfg, lay.starts, font)
        _goals(ax, cfg, lay.goals, font)
        _caption(ax, f"{cfg.name}: layout {i + 1} (seed {seed})", font)
    return fig


def save_world(cfg: ScenarioConfig, path: str | Path, layouts: int = 0, seed: int = 0, size_px: int = 480) -> Path:
    """Draw (:func:`world_figure`) and write ``path`` as a PNG atomically; returns the path."""
    fig = world_figure(cfg, layouts, seed, size_px)
    path = Path(path)
    with atomic_path(path, ".png") as tmp:
        fig.savefig(tmp, format="png", dpi=100, metadata={"Software": None})
    return path


def _panel(fig: Any, cfg: ScenarioConfig, i: int, rows: int, cols: int) -> Any:
    """Axes ``i`` of the grid, framed on the arena and its fence (room for a title and a legend)."""
    r, c = divmod(i, cols)
    ax = fig.add_axes((c / cols, 1 - (r + 1) / rows, 1 / cols, 1 / rows))
    a = cfg.geometry.arena
    w, m = a.wall_thickness, 0.06 * max(a.xmax - a.xmin, a.ymax - a.ymin)
    x0, x1, y0, y1 = a.xmin - w - 0.02, a.xmax + w + 0.02, a.ymin - w - 1.6 * m, a.ymax + w + m
    half = max(x1 - x0, y1 - y0) / 2  # a square view: the panel is square
    xc, yc = (x0 + x1) / 2, (y0 + y1) / 2
    ax.set_xlim(xc - half, xc + half)
    ax.set_ylim(yc - half, yc + half)
    ax.set_aspect("equal")
    ax.axis("off")
    return ax


def _caption(ax: Any, text: str, font: float) -> None:
    """``text`` centred in the strip above the fence."""
    ax.text(0.5, 0.995, text, transform=ax.transAxes, ha="center", va="top", fontsize=font)


def _static(ax: Any, cfg: ScenarioConfig, circles: Any = None, boxes: Any = None) -> None:
    """The fence, the free floor, the boxes and circles (default: the scenario's) and the movers."""
    from matplotlib.patches import Circle, Rectangle

    a = cfg.geometry.arena
    w = a.wall_thickness
    ax.add_patch(Rectangle((a.xmin - w, a.ymin - w), a.xmax - a.xmin + 2 * w, a.ymax - a.ymin + 2 * w, color=WALL))
    ax.add_patch(Rectangle((a.xmin, a.ymin), a.xmax - a.xmin, a.ymax - a.ymin, color="white"))
    for cx, cy, hx, hy in cfg.geometry.boxes if boxes is None else boxes:
        ax.add_patch(Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color=WALL))
    for cx, cy, r in cfg.geometry.circles if circles is None else circles:
        ax.add_patch(Circle((cx, cy), r, color=WALL))
    for mv in cfg.geometry.movers:
        x, y = mv.position if mv.mode == "bounce" else mv.waypoints[0]
        ax.add_patch(Circle((x, y), mv.radius, facecolor=(1.0, 0.85, 0.6), edgecolor="0.3", hatch="///", lw=0.8))
        if mv.mode == "waypoints":
            loop = np.asarray([*mv.waypoints, mv.waypoints[0]])
            ax.plot(loop[:, 0], loop[:, 1], ls=":", lw=0.8, color=(0.9, 0.5, 0.0))
        else:
            ax.arrow(x, y, 4 * mv.velocity[0], 4 * mv.velocity[1], width=0.01, color=(0.9, 0.5, 0.0),
                     length_includes_head=True)


def _robots(ax: Any, cfg: ScenarioConfig, poses: Any, font: float) -> None:
    """Robot discs (radius ``task.R``) at ``poses`` with a heading line and their index."""
    from matplotlib.patches import Circle

    for i, (x, y, yaw) in enumerate(poses):
        ax.add_patch(Circle((x, y), cfg.task.R, color=ROBOT_COLOURS[i % len(ROBOT_COLOURS)], alpha=0.8))
        ax.plot([x, x + cfg.task.R * math.cos(yaw)], [y, y + cfg.task.R * math.sin(yaw)], color="k", lw=1)
        ax.text(x, y, str(i), ha="center", va="center", fontsize=font * 0.8, color="white")


def _goals(ax: Any, cfg: ScenarioConfig, goals: Any, font: float) -> None:
    """Dashed circles of radius ``task.goal_radius`` (at least 0.1 m drawn) at ``goals``, labelled g0, g1, ..."""
    from matplotlib.patches import Circle

    for k, (gx, gy) in enumerate(goals):
        ax.add_patch(Circle((gx, gy), max(cfg.task.goal_radius, 0.1), fill=False, lw=1.0, ls="--", color="0.15"))
        ax.text(gx, gy, f"g{k}", ha="center", va="center", fontsize=font * 0.8)


def _region(ax: Any, cfg: ScenarioConfig, clearance: float, colour: Any, hatch: str | None) -> None:
    """The arena shrunk by ``clearance``: where random starts or goals may be drawn (less the obstacles)."""
    from matplotlib.patches import Rectangle

    a = cfg.geometry.arena
    ax.add_patch(Rectangle((a.xmin + clearance, a.ymin + clearance), a.xmax - a.xmin - 2 * clearance,
                           a.ymax - a.ymin - 2 * clearance, facecolor=(*colour, 0.25) if hatch is None else "none",
                           edgecolor=colour, hatch=hatch, lw=0.8))


def _plan(ax: Any, cfg: ScenarioConfig, random: Layout | None, seed: int, font: float) -> None:
    """The plan view: static world, start and goal places or regions, one draw of random obstacles."""
    from matplotlib.patches import Circle, Patch, Rectangle

    _static(ax, cfg)
    s, g = cfg.starts, cfg.goals
    if s.mode == "random":
        _region(ax, cfg, s.wall_clearance, START, None)
    if g.mode == "random":
        _region(ax, cfg, g.wall_clearance, GOAL, "....")
    if random is not None:  # the random obstacles of the draw (the scenario's own are drawn already)
        extra_c = random.circles[len(cfg.geometry.circles):]
        extra_b = random.boxes[len(cfg.geometry.boxes):]
        for cx, cy, r in extra_c:
            ax.add_patch(Circle((cx, cy), r, facecolor="0.8", edgecolor=RANDOM, hatch="xx", lw=0.6))
        for cx, cy, hx, hy in extra_b:
            ax.add_patch(Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, facecolor="0.8", edgecolor=RANDOM,
                                   hatch="xx", lw=0.6))
    if g.mode == "table":
        for k, cands in enumerate(g.candidates):
            pts = np.asarray(cands, float).reshape(-1, 2)
            ax.scatter(pts[:, 0], pts[:, 1], s=font * 1.6, color=GOAL_COLOURS[k % len(GOAL_COLOURS)],
                       marker="x", lw=0.8)
    elif g.mode == "fixed" or random is not None:  # fixed goals, or one draw of the random ones
        _goals(ax, cfg, g.positions if g.mode == "fixed" else random.goals, font)
    _robots(ax, cfg, s.poses if s.mode == "fixed" or random is None else random.starts, font)
    handles = [Patch(facecolor=(*START, 0.25) if s.mode == "random" else ROBOT_COLOURS[0], edgecolor=START,
                     label="random starts" if s.mode == "random" else "starts"),
               Patch(facecolor="none", edgecolor=GOAL if g.mode == "random" else "0.15",
                     hatch="...." if g.mode == "random" else None,
                     label={"random": "random goals", "fixed": "goals", "table": "goal candidates (x)"}[g.mode])]
    if cfg.obstacles.count or cfg.obstacles.boxes:
        handles.append(Patch(facecolor="0.8", edgecolor=RANDOM, hatch="xx", label="random obstacles"))
    if cfg.geometry.movers:
        handles.append(Patch(facecolor=(1.0, 0.85, 0.6), edgecolor="0.3", hatch="///", label="moving"))
    ax.legend(handles=handles, loc="lower center", ncol=min(len(handles), 2), fontsize=font, frameon=False,
              borderpad=0.1, handlelength=1.2, columnspacing=0.8)
    drew = f"; random places: one draw, seed {seed}" if random is not None else ""
    _caption(ax, f"{cfg.name}: {cfg.n_robots} robots, {cfg.G} goals{drew}", font)
