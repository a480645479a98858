"""Fig. 4: the mean episode reward during training (one or several ``progress.csv`` stages)."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrtanav.eval.fig_common import method_colors, plt


def training_rows(f: str | Path) -> list[dict]:
    """The rows of a ``progress.csv`` that hold an episode reward."""
    with open(f, newline="") as fh:
        return [r for r in csv.DictReader(fh) if r.get("episode_reward")]


def stage_offsets(files: Sequence[str | Path]) -> list[float]:
    """Robot-steps at which each training stage starts when the stages are drawn in sequence."""
    out, at = [], 0.0
    for f in files:
        out.append(at)
        rows = training_rows(f)
        at += float(rows[-1]["robot_steps"]) if rows else 0.0
    return out


def rolling_band(y: np.ndarray, w: int) -> tuple[np.ndarray, np.ndarray]:
    """The running mean and standard deviation of ``y`` over windows of ``w`` points (``len(y) - w + 1``)."""
    if w < 1 or w > len(y):
        raise ValueError(f"window: expected 1..{len(y)} points, got {w}")
    k = np.ones(w) / w
    mean = np.convolve(y, k, mode="valid")
    var = np.convolve(y * y, k, mode="valid") - mean * mean
    return mean, np.sqrt(np.clip(var, 0.0, None))


def draw_training_curve(files: Sequence[str | Path], labels: Sequence[str] | None = None) -> plt.Figure:
    """Fig. 4: mean episode reward (over robots) against robot-steps, each stage drawn after the
    previous (a dotted line marks the boundary), one colour per stage. With five or more points a
    stage is its running mean (a window of 1/25 of its points) with a band of +-1 standard
    deviation over that window, and the raw points faintly behind; with fewer, its points joined."""
    colors = method_colors(len(files))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for k, (f, offset) in enumerate(zip(files, stage_offsets(files))):
        rows = training_rows(f)
        x = (offset + np.array([float(r["robot_steps"]) for r in rows])) / 1e6
        y = np.array([float(r["episode_reward"]) for r in rows])
        label = labels[k] if labels else Path(f).parent.name
        if len(y) >= 5:
            w = max(3, len(y) // 25)
            mean, sd = rolling_band(y, w)
            ax.plot(x, y, lw=0.6, alpha=0.25, color=colors[k])
            ax.fill_between(x[w - 1:], mean - sd, mean + sd, color=colors[k], alpha=0.25, lw=0,
                            label=f"{label}: +-1 s.d. over {w} iterations")
            ax.plot(x[w - 1:], mean, lw=2.0, color=colors[k], label=f"{label}: running mean")
        else:
            ax.plot(x, y, lw=1.5, marker="o", ms=4, color=colors[k], label=label)
        if k and len(x):
            ax.axvline(offset / 1e6, color="0.5", ls=":", lw=1)
    ax.set_xlabel("robot-steps [millions]" + (" (stages in sequence)" if len(files) > 1 else ""))
    ax.set_ylabel("mean episode reward per robot")
    ax.set_title("reward during training", fontsize=10)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
