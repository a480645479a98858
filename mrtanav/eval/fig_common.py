"""What the figure modules (``fig_*.py``) share: the Agg backend, the robot and method palettes,
panel grids, the robot legend and the arena drawing.

Each figure module builds a :class:`matplotlib.figure.Figure` and returns it; :mod:`mrtanav.eval.plots`
saves it (``save_figure``) and is the one place callers import the figures from.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

from mrtanav.env.render import ROBOT_COLOURS  # noqa: E402
from mrtanav.eval.log import DEFAULT_WORLD, EpisodeLog  # noqa: E402

ROBOT_COLORS = ROBOT_COLOURS  # robot 0 red, robot 1 green, as in the paper's Fig. 6 (one palette for the package)
TERM_LABELS = {"r_d": "$r^d$", "r_col": "$r^{col}$", "r_o": "$r^o$", "r_t": "$r^t$"}  # others: their name
MAX_COLUMNS = 4  # per-robot figures wrap their panels into rows of at most this many
LEGEND_ROW_IN = 0.17  # inches one more row of the legend under the panels takes
LEGEND_ENTRY_IN = 1.25  # inches one entry of that legend takes, about


def robot_color(i: int) -> tuple[float, ...]:
    """Robot i's colour: the robot palette (as in the paper's Fig. 6) for the first eight robots,
    then the 20 colours of matplotlib's ``tab20b`` (so that robots 0 and 8 differ), then again."""
    i %= len(ROBOT_COLORS) + 20
    return tuple(ROBOT_COLORS[i]) if i < len(ROBOT_COLORS) else plt.get_cmap("tab20b")(i - len(ROBOT_COLORS))


def method_colors(n: int) -> list[tuple[float, float, float, float]]:
    """n distinct colours, one per method of a comparison (the same method keeps its colour in every
    figure of that comparison; no colour repeats: tab10, tab20, then evenly spaced hues)."""
    if n <= 10:
        return [plt.get_cmap("tab10")(i) for i in range(n)]
    if n <= 20:
        return [plt.get_cmap("tab20")(i) for i in range(n)]
    return [plt.get_cmap("hsv")(i / n) for i in range(n)]


def panel_grid(n: int, max_cols: int = MAX_COLUMNS) -> tuple[int, int]:
    """(rows, columns) for ``n`` panels: at most ``max_cols`` columns, the rows as evenly filled as
    possible (6 panels: 2 x 3, 16: 4 x 4, 2: 1 x 2)."""
    if max_cols < 1:
        raise ValueError(f"max_cols: expected at least 1, got {max_cols}")
    n = max(1, n)
    rows = -(-n // max_cols)
    return rows, -(-n // rows)


def robot_legend(fig: plt.Figure, n: int, extra: Sequence[tuple[str, dict]] = ()) -> int:
    """A legend under the panels: robot colours, then ``extra`` (label, Line2D style); returns its
    number of rows (as many entries a row as fit the figure's width, at most six), so that the
    caller can make room for it (:func:`legend_room`)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=robot_color(i), marker="o", lw=0, label=f"robot {i}") for i in range(n)]
    handles += [Line2D([], [], label=label, **style) for label, style in extra]
    ncol = max(1, min(len(handles), 6, int(fig.get_figwidth() / LEGEND_ENTRY_IN)))
    fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    return -(-len(handles) // ncol)


def legend_room(fig: plt.Figure, legend_rows: int) -> None:
    """Make room under the panels for a ``legend_rows``-row legend: its first row is taken from the
    panels (0.3 in), every further row makes the figure taller, so that the panels keep their size."""
    h = fig.get_figheight()
    p = fig.subplotpars
    extra = LEGEND_ROW_IN * max(0, legend_rows - 1)
    if extra:
        fig.set_figheight(h + extra)
    top_in, bottom_in = (1 - p.top) * h, p.bottom * h + 0.3 + extra
    fig.subplots_adjust(bottom=bottom_in / (h + extra), top=1 - top_in / (h + extra))


def arena_layout(fig: plt.Figure, rows: int, cols: int, panel: float, suptitle: bool = False) -> None:
    """Fixed margins for a grid of ``panel``-inch square arena plots (titles above, tick labels at
    7 pt): the same room ``tight_layout`` finds, without measuring every tick label first (which
    is about a third of the drawing time of these figures)."""
    w, h = cols * panel, rows * panel
    top = 0.32 + (0.3 if suptitle else 0.0)
    fig.subplots_adjust(left=0.5 / w, right=1 - 0.12 / w, bottom=0.32 / h, top=1 - top / h,
                        wspace=0.55 / (panel - 0.55), hspace=0.62 / (panel - 0.62))


def arena(ax: plt.Axes, title: str = "", world: dict | None = None, obstacles: np.ndarray | None = None,
          boxes: np.ndarray | None = None) -> None:
    """The fence (outer face solid, inner face dashed), boxes, circles and movers of ``world``, and
    an episode's random ``obstacles`` (circles) and ``boxes``."""
    w = world or DEFAULT_WORLD
    a = w["arena"]
    th = a.get("wall_thickness", 0.15)
    x0, x1, y0, y1 = a["xmin"], a["xmax"], a["ymin"], a["ymax"]
    ax.add_patch(plt.Rectangle((x0 - th, y0 - th), x1 - x0 + 2 * th, y1 - y0 + 2 * th, fill=False, lw=2, ec="0.3"))
    ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=0.6, ec="0.6", ls="--"))
    for cx, cy, hx, hy in [*w.get("boxes", []), *([] if boxes is None else [b for b in boxes if b[2] > 0])]:
        ax.add_patch(plt.Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, fc="0.75", ec="0.4", lw=0.6))
    circles = [tuple(c) for c in w.get("circles", [])]
    if obstacles is not None:
        circles += [tuple(c) for c in obstacles if c[2] > 0]
    for cx, cy, r in circles:
        ax.add_patch(plt.Circle((cx, cy), r, fc="0.75", ec="0.4", lw=0.6))
    for mv in w.get("movers", []):
        p = mv["position"] if mv.get("mode") == "bounce" else mv["waypoints"][0]
        ax.add_patch(plt.Circle(tuple(p), mv["radius"], fc="none", ec="0.4", lw=0.8, ls=":"))
    m = 0.1 + th
    ax.set_xlim(x0 - m, x1 + m)
    ax.set_ylim(y0 - m, y1 + m)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    if title:
        ax.set_title(title, fontsize=9)


def trajectory(ax: plt.Axes, log: EpisodeLog, e: int, mark_collision: bool) -> None:
    """Episode ``e``'s goals (numbered discs of the goal radius), starts and paths (fainter = earlier);
    with ``mark_collision``, an x where each robot that collided ended."""
    path = log.paths[e]
    L = len(path)
    for k, (gx, gy) in enumerate(log.goals[e]):
        ax.add_patch(plt.Circle((gx, gy), log.world.get("goal_radius", 0.2), fill=False, ec="k", lw=0.8))
        ax.text(gx, gy, str(k), fontsize=6, ha="center", va="center")
    for i in range(log.n_robots):
        rgba = np.tile(to_rgba(robot_color(i)), (L, 1))
        rgba[:, 3] = np.linspace(0.15, 1.0, L)  # opacity grows with time
        ax.scatter(path[:, i, 0], path[:, i, 1], s=5, c=rgba, lw=0)
        ax.plot(*log.start[e, i, :2], marker="s", ms=7, mfc="none", mec=robot_color(i), mew=1.5)
        if mark_collision and log.robot_category[e, i] > 0:
            ax.plot(*log.final[e, i, :2], marker="x", ms=10, mew=2.5, color=robot_color(i))
