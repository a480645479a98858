"""Arena figures of an episode log: episodes' trajectories (Figs. 6 and 8), where robots collided
(Fig. 7) and which goals each robot reached (Fig. 9). Per-robot panels wrap into rows of at most
:data:`~mrtanav.eval.fig_common.MAX_COLUMNS`, so that the figures stay readable at any N."""

from __future__ import annotations

import numpy as np

from mrtanav.eval.fig_common import (
    MAX_COLUMNS,
    arena,
    arena_layout,
    legend_room,
    panel_grid,
    plt,
    robot_color,
    robot_legend,
    trajectory,
)
from mrtanav.eval.log import EpisodeLog

MAX_ROBOT_PANELS = 16  # Fig. 7 draws one panel per method and robot up to this many, else one per method


def draw_episode_grid(log: EpisodeLog, which: np.ndarray, title: str, mark: bool, max_episodes: int) -> plt.Figure:
    """Up to ``max_episodes`` of the episodes ``which``, three a row (``mark``: an x where robots collided)."""
    idx = list(which[:max_episodes])
    cols = min(3, max(1, len(idx)))
    rows = max(1, -(-len(idx) // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.3 * rows), squeeze=False)
    for ax in axes.flat:
        ax.set_visible(False)
    for ax, e in zip(axes.flat, idx):
        ax.set_visible(True)
        arena(ax, f"episode {e}: {log.time_s[e]:.1f} s", log.world,
              None if log.obstacles is None else log.obstacles[int(e)],
              None if log.obstacle_boxes is None else log.obstacle_boxes[int(e)])
        trajectory(ax, log, int(e), mark)
    if not idx:
        axes[0, 0].set_visible(True)
        arena(axes[0, 0], "no such episodes", log.world)
    fig.suptitle(title, fontsize=10)
    arena_layout(fig, rows, cols, 3.3, suptitle=True)
    extra = [("start", {"marker": "s", "mfc": "none", "mec": "0.3", "lw": 0}),
             ("goal (radius)", {"marker": "o", "mfc": "none", "mec": "k", "lw": 0, "ms": 9}),
             ("path (fainter = earlier)", {"color": "0.4", "lw": 2})]
    if mark:
        extra.append(("collision", {"marker": "x", "color": "0.3", "lw": 0, "mew": 2}))
    legend_room(fig, robot_legend(fig, log.n_robots, extra))
    return fig


def draw_collision_map(logs: dict[str, EpisodeLog]) -> plt.Figure:
    """Fig. 7: where robots collided. One panel per method and robot (a method's robots in rows of
    at most four) while that makes at most :data:`MAX_ROBOT_PANELS` panels; beyond, one panel per
    method with every robot in its colour (at most four a row)."""
    methods = list(logs)
    n = max(log.n_robots for log in logs.values()) if logs else 1
    if len(methods) * n > MAX_ROBOT_PANELS:
        return _collision_map_per_method(logs, n)
    per_method, cols = panel_grid(n, MAX_COLUMNS)
    rows = per_method * max(1, len(methods))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat:
        ax.set_visible(False)
    for r, m in enumerate(methods):
        log = logs[m]
        for i in range(n):
            ax = axes[r * per_method + i // cols, i % cols]
            ax.set_visible(True)
            arena(ax, f"{m}: robot {i}", log.world)
            if i < log.n_robots:
                hit = log.robot_category[:, i] > 0
                ax.scatter(log.final[hit, i, 0], log.final[hit, i, 1], marker="x", s=25, color=robot_color(i))
                ax.text(0.02, 0.95, f"{int(hit.sum())} collisions", fontsize=7, transform=ax.transAxes)
    arena_layout(fig, rows, cols, 3.2)
    return fig


def _collision_map_per_method(logs: dict[str, EpisodeLog], n: int) -> plt.Figure:
    """Fig. 7 with one panel per method: every robot's collisions in its colour, a robot legend below."""
    methods = list(logs)
    rows, cols = panel_grid(len(methods), MAX_COLUMNS)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat[len(methods):]:
        ax.set_visible(False)
    for ax, m in zip(axes.flat, methods):
        log = logs[m]
        arena(ax, f"{m}: {log.n_robots} robots", log.world)
        hit = log.robot_category > 0
        for i in range(log.n_robots):
            ax.scatter(log.final[hit[:, i], i, 0], log.final[hit[:, i], i, 1], marker="x", s=25, color=robot_color(i))
        ax.text(0.02, 0.95, f"{int(hit.sum())} robot collisions", fontsize=7, transform=ax.transAxes)
    arena_layout(fig, rows, cols, 3.2)
    legend_room(fig, robot_legend(fig, n, [("where it collided", {"marker": "x", "color": "0.3", "lw": 0})]))
    return fig


def draw_goal_distribution(log: EpisodeLog) -> plt.Figure:
    """Fig. 9: which goal positions each robot reached (marker area ~ count), a panel per robot."""
    n = log.n_robots
    rows, cols = panel_grid(n, MAX_COLUMNS)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    xy = log.reached_goal_xy()
    for i in range(n):
        ax = axes.flat[i]
        pts = xy[:, i][log.reached[:, i]]
        arena(ax, f"robot {i}: {len(pts)} goals reached", log.world)
        if len(pts):
            uniq, counts = np.unique(np.round(pts, 3), axis=0, return_counts=True)
            ax.scatter(uniq[:, 0], uniq[:, 1], s=15 + 200 * counts / counts.max(), color=robot_color(i), alpha=0.6)
        if log.n_episodes:
            ax.plot(*log.start[0, i, :2], marker="s", ms=7, mfc="none", mec=robot_color(i))
    arena_layout(fig, rows, cols, 3.4)
    legend_room(fig, robot_legend(fig, n, [
        ("goal reached (area ~ count)", {"marker": "o", "color": "0.5", "alpha": 0.6, "lw": 0}),
        ("first episode's start", {"marker": "s", "mfc": "none", "mec": "0.3", "lw": 0})]))
    return fig
