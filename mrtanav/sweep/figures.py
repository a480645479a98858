"""The figures of ``mrtanav sweep-report``: learning curves across seeds and performance profiles."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mrtanav.eval.plots import plt, save_figure
from mrtanav.sweep import stats

BAND_REPS = 500


def _iqm_band(grid_values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """IQM and 95% bootstrap band of (seeds, points) values, point by point (one task)."""
    mid, lo, hi = [], [], []
    for col in grid_values.T:
        mid.append(stats.iqm(col))
        a, b = stats.stratified_bootstrap_ci(col, reps=BAND_REPS) if len(col) > 1 else (col[0], col[0])
        lo.append(a)
        hi.append(b)
    return np.array(mid), np.array(lo), np.array(hi)


def curves_figure(rep: dict, path: str | Path) -> Path:
    """The quick-evaluation score of each seed against robot-steps, and the IQM across seeds."""
    key = rep["score"]["metric"]
    fig, ax = plt.subplots(figsize=(7, 4))
    drawn = False
    for i, s in enumerate(rep["settings"]):
        color = f"C{i % 10}"
        finished = {str(p["seed"]) for p in s["per_seed"]}
        for seed, c in s["curves"].items():
            if c:  # a seed still training: dashed, and left out of the IQM
                ax.plot([r["robot_steps"] / 1e6 for r in c], [r[key] for r in c], color=color, lw=0.7, alpha=0.35,
                        ls="-" if seed in finished else "--")
                drawn = True
        curves = [c for seed, c in s["curves"].items() if c and seed in finished]
        if len(curves) >= 2:
            end = min(c[-1]["robot_steps"] for c in curves)
            start = max(c[0]["robot_steps"] for c in curves)
            if end > start:
                x = np.linspace(start, end, 50)
                vals = np.array([np.interp(x, [r["robot_steps"] for r in c], [r[key] for r in c]) for c in curves])
                mid, lo, hi = _iqm_band(vals)
                ax.plot(x / 1e6, mid, color=color, lw=2, label=f"{s['label']}: IQM of {len(curves)} finished seeds")
                ax.fill_between(x / 1e6, lo, hi, color=color, alpha=0.2, lw=0)
    if not drawn:
        ax.text(0.5, 0.5, "no quick evaluations yet", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("robot-steps [M] (stages end to end)")
    ax.set_ylabel(f"{key}\n(quick evaluations, {rep['score']['scenario']})")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def profiles_figure(rep: dict, path: str | Path) -> Path:
    """Performance profiles of the report's metric over runs x final scenarios, with 95% bands."""
    key = rep["metric"]
    fig, ax = plt.subplots(figsize=(6, 4))
    values = [p["final"][sc][key] for s in rep["settings"] for p in s["per_seed"] for sc in rep["final_scenarios"]]
    if not values:
        ax.text(0.5, 0.5, "no finished seeds yet", ha="center", va="center", transform=ax.transAxes)
    else:
        lo_v, hi_v = min(values), max(values)
        pad = max(1e-3, 0.05 * (hi_v - lo_v))
        taus = np.linspace(lo_v - pad, hi_v + pad, 101)
        for i, s in enumerate(rep["settings"]):
            if not s["per_seed"]:
                continue
            m = np.array([[p["final"][sc][key] for sc in rep["final_scenarios"]] for p in s["per_seed"]])
            prof, band = stats.performance_profile(m, taus, reps=BAND_REPS if m.shape[0] > 1 else 0)
            ax.plot(taus, prof, color=f"C{i % 10}", label=f"{s['label']} ({m.shape[0]} seeds)")
            if band is not None:
                ax.fill_between(taus, band[0], band[1], color=f"C{i % 10}", alpha=0.2, lw=0)
        ax.legend(fontsize=7)
    ax.set_xlabel(f"{key} threshold tau")
    ax.set_ylabel("fraction of runs x scenarios > tau")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)
