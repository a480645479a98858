"""Figures of result rows: Fig. 5 (a bar per method and metric), the time-out figure (the share
of episodes that timed out per method), and a family's metrics against the number of robots N."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrtanav.eval.fig_common import method_colors, plt
from mrtanav.eval.metrics import METRICS


def bar_metrics() -> list[tuple[str, str, float]]:
    """(key, title, scale) of Fig. 5's panels: the registry's metrics marked ``figure``."""
    return [(m.name, m.heading, m.scale) for m in METRICS.values() if m.figure]


def _value(r: dict, key: str) -> float:
    """``r[key]`` as a float; NaN where the row lacks it or holds None (a metric whose episodes were
    not kept, e.g. a row kept by ``compare --add``)."""
    v = r.get(key)
    return float(v) if v is not None else float("nan")


def _ci(r: dict, key: str) -> list[float]:
    c = r.get(f"{key}_ci95")
    return [float(x) if x is not None else float("nan") for x in c] if c else [float("nan"), float("nan")]


def _errors(results: Sequence[dict], key: str, scale: float) -> tuple[list[float], list[list[float]]]:
    """Each row's value of ``key`` (scaled, NaN when missing) and its CI as whisker lengths below and above."""
    vals = [_value(r, key) * scale for r in results]
    cis = [_ci(r, key) for r in results]
    lo = [max(0.0, v - c[0] * scale) if np.isfinite(v) else 0 for v, c in zip(vals, cis)]
    hi = [max(0.0, c[1] * scale - v) if np.isfinite(v) else 0 for v, c in zip(vals, cis)]
    return vals, [list(np.nan_to_num(lo)), list(np.nan_to_num(hi))]


def draw_metric_bars(results: Sequence[dict]) -> plt.Figure:
    """Fig. 5: one bar group per metric, one bar per method, with 95% CI whiskers."""
    panels = bar_metrics()
    cols = min(4, max(1, len(panels)))
    fig, axes = plt.subplots(-(-len(panels) // cols), cols, figsize=(3 * cols, 2.75 * -(-len(panels) // cols)),
                             squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (key, label, scale) in zip(axes.flat, panels):
        vals, err = _errors(results, key, scale)
        x = np.arange(len(results))
        ax.bar(x, np.nan_to_num(vals), yerr=err, capsize=3, color=method_colors(len(results)))
        ax.set_xticks(x, [r.get("method", "?") for r in results], rotation=30, ha="right", fontsize=7)
        ax.set_title(label, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def draw_timeouts(results: Sequence[dict]) -> plt.Figure:
    """The share of episodes that timed out, one bar per method (``timeout_pct`` with its 95% CI),
    each labelled with its value and episode count; methods with long names get a wider figure."""
    names = [str(r.get("method", "?")) for r in results]
    vals, err = _errors(results, "timeout_pct", 1.0)
    fig, ax = plt.subplots(figsize=(min(12.0, max(4.5, 0.9 * len(results) + 2.5)), 3.6))
    x = np.arange(len(results))
    ax.bar(x, np.nan_to_num(vals), yerr=err, capsize=3, color=method_colors(len(results)))
    for i, (v, up, r) in enumerate(zip(vals, err[1], results)):  # the value and count above the whisker
        ep = r.get("episodes")
        text = ("n/a" if not np.isfinite(v) else f"{v:.3g}%") + (f"\nof {int(ep)}" if ep is not None else "")
        ax.annotate(text, (i, 0 if not np.isfinite(v) else v + up), xytext=(0, 3), textcoords="offset points",
                    ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [n if len(n) <= 24 else "..." + n[-21:] for n in names], rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("episodes timed out [%]")
    top = max([v + e for v, e in zip(np.nan_to_num(vals), err[1])] + [1.0])
    ax.set_ylim(0, top * 1.3)
    ax.set_title("time-outs (episodes that reached the time limit)", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def family_of(scenario: str) -> str:
    """``scale-16`` -> ``scale``, ``dense-4`` -> ``dense``; a name without ``-N`` is its own family."""
    head, _, tail = scenario.rpartition("-")
    return head if head and tail.isdigit() else scenario


def _method_lines(ax: plt.Axes, rows: Sequence[dict], key: str, scale: float, methods: list[str],
                  families: list[str], styles: tuple[str, ...]) -> None:
    """One line per method and family of ``key`` against N, with 95% CI whiskers."""
    colors = method_colors(len(methods))
    for i, m in enumerate(methods):
        name = f"{Path(m).parent.name}/{Path(m).stem}" if Path(m).suffix else m  # a policy file: short
        drawn = False
        for j, fam in enumerate(families):
            pts = sorted((r["N"], _value(r, key) * scale, _ci(r, key))
                         for r in rows if r["method"] == m and family_of(r.get("scenario", "")) == fam)
            if not pts:
                continue
            n = np.array([p[0] for p in pts], dtype=float)
            v = np.array([p[1] for p in pts])
            lo = np.array([p[2][0] * scale for p in pts], dtype=float)
            hi = np.array([p[2][1] * scale for p in pts], dtype=float)
            err = np.nan_to_num(np.stack((np.clip(v - lo, 0, None), np.clip(hi - v, 0, None))))
            ax.errorbar(n, v, yerr=err, marker="o", ms=3, capsize=2, lw=1.2, color=colors[i],
                        ls=styles[j % len(styles)], label=None if drawn else name)
            drawn = True


def draw_family_lines(rows: Sequence[dict], panels: Sequence[tuple[str, str, float]],
                      ylabels: Sequence[str] | None = None) -> plt.Figure:
    """Each metric (key, title, scale) against the number of robots N, one line per method with
    95% CI whiskers (``mrtanav compare --scenario FAMILY``). Rows of several families (``scale-N``
    and ``dense-N``: the name without its ``-N``) are drawn as separate lines of the method's colour,
    one line style per family, so that two rows at the same N are never joined. ``ylabels``: one
    y-axis label per panel (none by default)."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    families = list(dict.fromkeys(family_of(r.get("scenario", "")) for r in rows))
    styles = ("-", "--", ":", "-.")
    cols = min(3, max(1, len(panels)))
    n_rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(n_rows, cols, figsize=(3.6 * cols, 2.9 * n_rows), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for k, (ax, (key, title, scale)) in enumerate(zip(axes.flat, panels)):
        _method_lines(ax, rows, key, scale, methods, families, styles)
        ns = sorted({r["N"] for r in rows})
        ax.set_xscale("log", base=2)
        ax.set_xticks(ns, [str(x) for x in ns])
        ax.minorticks_off()
        ax.set_xlabel("robots N", fontsize=8)
        if ylabels:
            ax.set_ylabel(ylabels[k], fontsize=8)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    first = axes.flat[0]
    methods_legend = first.legend(fontsize=6, loc="best")
    if len(families) > 1:  # which line style is which family, in the second panel
        handles = [plt.Line2D([], [], color="0.3", ls=styles[j % len(styles)], lw=1.2) for j in range(len(families))]
        axes.flat[min(1, len(panels) - 1)].legend(handles, families, fontsize=6, loc="best", title="scenarios",
                                                   title_fontsize=6)
        first.add_artist(methods_legend)
    fig.tight_layout()
    return fig
