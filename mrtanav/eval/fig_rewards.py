"""Figs. 10 and 11: each robot's reward terms over one episode (a successful one, a collision one),
a panel per robot in rows of at most :data:`~mrtanav.eval.fig_common.MAX_COLUMNS`."""

from __future__ import annotations

import numpy as np

from mrtanav.eval.fig_common import MAX_COLUMNS, TERM_LABELS, panel_grid, plt
from mrtanav.eval.log import EpisodeLog

PANEL_W, PANEL_H = 4.2, 3.2  # inches of one robot's panel, its margins included
LEFT, RIGHT, BOTTOM, TOP = 0.85, 0.15, 0.5, 0.32  # inches: y label and ticks, -, x label, title
GAP_X, GAP_Y = 0.75, BOTTOM + TOP  # inches between panels: y tick labels; x label and the next title


def draw_reward_terms(log: EpisodeLog, outcome: int) -> plt.Figure:
    """Fig. 10 (outcome SUCCESS) / Fig. 11 (COLLISION): per-robot reward terms over the first
    episode of that outcome (the reward of each step, by term; the y axis labelled on the left column)."""
    which = np.flatnonzero(log.outcome == outcome)
    n = log.n_robots
    rows, cols = panel_grid(n, MAX_COLUMNS)
    w, h = PANEL_W * cols, PANEL_H * rows
    fig, axes = plt.subplots(rows, cols, figsize=(w, h), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for i in range(n):
        ax = axes.flat[i]
        if len(which):
            e = int(which[0])
            terms = log.terms[e]
            t = np.arange(1, len(terms) + 1)
            for k, name in enumerate(log.reward_terms):
                ax.plot(t, terms[:, i, k], lw=1.2, label=TERM_LABELS.get(name, name))
            ax.set_title(f"robot {i}, episode {e}", fontsize=9)
        else:
            ax.set_title("no such episode", fontsize=9)
        ax.set_xlabel("time step")
        if i % cols == 0:
            ax.set_ylabel("reward per step", fontsize=9)
        ax.grid(alpha=0.3)
        if ax.get_lines():
            ax.legend(fontsize=7)
    # fixed margins (inches), so that panels keep their size at any N
    axes_w = (w - LEFT - RIGHT - (cols - 1) * GAP_X) / cols
    axes_h = (h - BOTTOM - TOP - (rows - 1) * GAP_Y) / rows
    fig.subplots_adjust(left=LEFT / w, right=1 - RIGHT / w, bottom=BOTTOM / h, top=1 - TOP / h,
                        wspace=GAP_X / axes_w, hspace=GAP_Y / axes_h)
    return fig
