"""The paper's figures (Fig. 4-11) from training logs and evaluation episode logs (matplotlib, PNG).

Arena plots draw the world of the episode log (``log.world``: fence, boxes, circles, the random
obstacles of each episode, movers' start positions, the goal radius); robot i has colour
``ROBOT_COLORS[i]``.
"""

from __future__ import annotations

import csv
import multiprocessing as mp
import os
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

from mrtanav.env.episode import COLLISION, SUCCESS  # noqa: E402
from mrtanav.env.render import ROBOT_COLOURS  # noqa: E402
from mrtanav.eval.log import DEFAULT_WORLD, EpisodeLog  # noqa: E402
from mrtanav.eval.metrics import METRICS  # noqa: E402
from mrtanav.utils.files import atomic_path  # noqa: E402

ROBOT_COLORS = ROBOT_COLOURS  # robot 0 red, robot 1 green, as in the paper's Fig. 6 (one palette for the package)
TERM_LABELS = {"r_d": "$r^d$", "r_col": "$r^{col}$", "r_o": "$r^o$", "r_t": "$r^t$"}  # others: their name


Job = tuple[str, Callable[..., Path], tuple, float]  # (label, figure function, its args, relative cost)
_JOBS: Sequence[Job] = ()  # read by forked workers (never pickled)


def _run(i: int) -> Path:
    _, fn, args, _ = _JOBS[i]
    return fn(*args)


def render(jobs: Sequence[Job], workers: int | None = None, done: Callable[[], None] | None = None
           ) -> dict[str, Path]:
    """Draw the figure jobs; returns {label: path} in job order.

    With two or more CPU cores (and ``fork`` available) the figures are drawn by forked worker
    processes, which inherit the jobs (the episode log is not copied or pickled) and start with
    the costliest; matplotlib work is single-threaded Python, so threads would not help.
    ``workers=1`` draws them here. ``done()`` is called as each figure is finished (progress).
    """
    tick = done or (lambda: None)
    global _JOBS
    n = min(len(jobs), workers if workers is not None else (os.cpu_count() or 1))
    paths: dict[int, Path] | None = None
    if n > 1 and "fork" in mp.get_all_start_methods():
        _JOBS = jobs
        order = sorted(range(len(jobs)), key=lambda i: -jobs[i][3])
        try:
            with warnings.catch_warnings():  # Python >= 3.12 warns on fork() in a threaded process;
                warnings.filterwarnings("ignore", message=".*fork", category=DeprecationWarning)  # workers only plot
                with ProcessPoolExecutor(max_workers=n, mp_context=mp.get_context("fork")) as pool:
                    futures = {pool.submit(_run, i): i for i in order}
                    paths = {}
                    for fut in as_completed(futures):
                        paths[futures[fut]] = fut.result()
                        tick()
        except (BrokenProcessPool, OSError):  # no workers here (e.g. a sandbox without fork): draw in-process
            paths = None
        finally:
            _JOBS = ()
    if paths is None:
        paths = {}
        for i, (_, fn, args, _) in enumerate(jobs):
            paths[i] = fn(*args)
            tick()
    return {jobs[i][0]: paths[i] for i in range(len(jobs))}


def bar_metrics() -> list[tuple[str, str, float]]:
    """(key, title, scale) of Fig. 5's panels: the registry's metrics marked ``figure``."""
    return [(m.name, m.heading, m.scale) for m in METRICS.values() if m.figure]


def _color(i: int) -> str:
    """Robot i's colour (the robot palette, as in the paper's Fig. 6)."""
    return ROBOT_COLORS[i % len(ROBOT_COLORS)]


def method_colors(n: int) -> list[tuple[float, float, float, float]]:
    """n distinct colours, one per method of a comparison (the same method keeps its colour in every
    figure of that comparison; no colour repeats: tab10, tab20, then evenly spaced hues)."""
    if n <= 10:
        return [plt.get_cmap("tab10")(i) for i in range(n)]
    if n <= 20:
        return [plt.get_cmap("tab20")(i) for i in range(n)]
    return [plt.get_cmap("hsv")(i / n) for i in range(n)]


def _robot_legend(fig: plt.Figure, n: int, extra: Sequence[tuple[str, dict]] = ()) -> None:
    """A legend under the panels: robot colours, then ``extra`` (label, Line2D style)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=_color(i), marker="o", lw=0, label=f"robot {i}") for i in range(n)]
    handles += [Line2D([], [], label=label, **style) for label, style in extra]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=7, frameon=False)


def save_figure(fig: plt.Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path, suffix=".png") as tmp:
        # every figure lays itself out (tight_layout); bbox_inches="tight" would draw it twice
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path


def _arena_layout(fig: plt.Figure, rows: int, cols: int, panel: float, suptitle: bool = False) -> None:
    """Fixed margins for a grid of ``panel``-inch square arena plots (titles above, tick labels at
    7 pt): the same room ``tight_layout`` finds, without measuring every tick label first (which
    is about a third of the drawing time of these figures)."""
    w, h = cols * panel, rows * panel
    top = 0.32 + (0.3 if suptitle else 0.0)
    fig.subplots_adjust(left=0.5 / w, right=1 - 0.12 / w, bottom=0.32 / h, top=1 - top / h,
                        wspace=0.55 / (panel - 0.55), hspace=0.62 / (panel - 0.62))


def _arena(ax: plt.Axes, title: str = "", world: dict | None = None, obstacles: np.ndarray | None = None,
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


def _trajectory(ax: plt.Axes, log: EpisodeLog, e: int, mark_collision: bool) -> None:
    path = log.paths[e]
    L = len(path)
    for k, (gx, gy) in enumerate(log.goals[e]):
        ax.add_patch(plt.Circle((gx, gy), log.world.get("goal_radius", 0.2), fill=False, ec="k", lw=0.8))
        ax.text(gx, gy, str(k), fontsize=6, ha="center", va="center")
    for i in range(log.n_robots):
        rgba = np.tile(to_rgba(_color(i)), (L, 1))
        rgba[:, 3] = np.linspace(0.15, 1.0, L)  # opacity grows with time
        ax.scatter(path[:, i, 0], path[:, i, 1], s=5, c=rgba, lw=0)
        ax.plot(*log.start[e, i, :2], marker="s", ms=7, mfc="none", mec=_color(i), mew=1.5)
        if mark_collision and log.robot_category[e, i] > 0:
            ax.plot(*log.final[e, i, :2], marker="x", ms=10, mew=2.5, color=_color(i))


def _training_rows(f: str | Path) -> list[dict]:
    with open(f, newline="") as fh:
        return [r for r in csv.DictReader(fh) if r.get("episode_reward")]


def stage_offsets(files: Sequence[str | Path]) -> list[float]:
    """Robot-steps at which each training stage starts when the stages are drawn in sequence."""
    out, at = [], 0.0
    for f in files:
        out.append(at)
        rows = _training_rows(f)
        at += float(rows[-1]["robot_steps"]) if rows else 0.0
    return out


def fig4_training_curve(progress_csv: str | Path | Sequence[str | Path], path: str | Path,
                        labels: Sequence[str] | None = None) -> Path:
    """Fig. 4: mean episode reward (over robots) against robot-steps. Several ``progress.csv``
    files are stages of one training, drawn in sequence: each continues where the previous ended
    (a dotted line marks the boundary), one colour per stage."""
    files = [progress_csv] if isinstance(progress_csv, (str, Path)) else list(progress_csv)
    colors = method_colors(len(files))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for k, (f, offset) in enumerate(zip(files, stage_offsets(files))):
        rows = _training_rows(f)
        steps = np.array([float(r["robot_steps"]) for r in rows])
        x = (offset + steps) / 1e6
        y = np.array([float(r["episode_reward"]) for r in rows])
        label = labels[k] if labels else Path(f).parent.name
        ax.plot(x, y, lw=0.8, alpha=0.35, color=colors[k], label=None if len(y) >= 5 else label)
        if len(y) >= 5:
            w = max(1, len(y) // 25)
            ax.plot(x[w - 1:], np.convolve(y, np.ones(w) / w, mode="valid"), lw=1.8, color=colors[k], label=label)
        if k and len(x):
            ax.axvline(offset / 1e6, color="0.5", ls=":", lw=1)
    ax.set_xlabel("robot-steps [millions]" + (" (stages in sequence)" if len(files) > 1 else ""))
    ax.set_ylabel("average episode reward per robot")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def fig5_metric_bars(results: Sequence[dict], path: str | Path) -> Path:
    """Fig. 5: one bar group per metric, one bar per method, with 95% CI whiskers."""
    panels = bar_metrics()
    cols = min(4, max(1, len(panels)))
    fig, axes = plt.subplots(-(-len(panels) // cols), cols, figsize=(3 * cols, 2.75 * -(-len(panels) // cols)),
                             squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (key, label, scale) in zip(axes.flat, panels):
        vals = [float(r.get(key, np.nan)) * scale for r in results]
        cis = [r.get(f"{key}_ci95", [np.nan, np.nan]) for r in results]
        lo = [max(0.0, v - c[0] * scale) if np.isfinite(v) else 0 for v, c in zip(vals, cis)]
        hi = [max(0.0, c[1] * scale - v) if np.isfinite(v) else 0 for v, c in zip(vals, cis)]
        x = np.arange(len(results))
        ax.bar(x, np.nan_to_num(vals), yerr=[np.nan_to_num(lo), np.nan_to_num(hi)], capsize=3,
               color=method_colors(len(results)))
        ax.set_xticks(x, [r.get("method", "?") for r in results], rotation=30, ha="right", fontsize=7)
        ax.set_title(label, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)


def family_metric_lines(rows: Sequence[dict], path: str | Path, panels: Sequence[tuple[str, str, float]]) -> Path:
    """Each metric (key, title, scale) against the number of robots N, one line per method with
    95% CI whiskers (``mrtanav compare --scenario FAMILY``). Rows of several families (``scale-N``
    and ``dense-N``: the name without its ``-N``) are drawn as separate lines of the method's colour,
    one line style per family, so that two rows at the same N are never joined."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    families = list(dict.fromkeys(_family_of(r.get("scenario", "")) for r in rows))
    styles = ("-", "--", ":", "-.")
    colors = method_colors(len(methods))
    cols = min(3, max(1, len(panels)))
    n_rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(n_rows, cols, figsize=(3.6 * cols, 2.9 * n_rows), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (key, title, scale) in zip(axes.flat, panels):
        for i, m in enumerate(methods):
            name = f"{Path(m).parent.name}/{Path(m).stem}" if Path(m).suffix else m  # a policy file: short
            drawn = False
            for j, fam in enumerate(families):
                pts = sorted((r["N"], float(r.get(key, np.nan)) * scale, r.get(f"{key}_ci95") or [np.nan, np.nan])
                             for r in rows if r["method"] == m and _family_of(r.get("scenario", "")) == fam)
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
        ns = sorted({r["N"] for r in rows})
        ax.set_xscale("log", base=2)
        ax.set_xticks(ns, [str(x) for x in ns])
        ax.minorticks_off()
        ax.set_xlabel("robots N", fontsize=8)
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
    return save_figure(fig, path)


def _family_of(scenario: str) -> str:
    """``scale-16`` -> ``scale``, ``dense-4`` -> ``dense``; a name without ``-N`` is its own family."""
    head, _, tail = scenario.rpartition("-")
    return head if head and tail.isdigit() else scenario


def _episode_grid(log: EpisodeLog, which: np.ndarray, title: str, path: str | Path, mark: bool,
                  max_episodes: int) -> Path:
    idx = list(which[:max_episodes])
    cols = min(3, max(1, len(idx)))
    rows = max(1, -(-len(idx) // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.3 * rows), squeeze=False)
    for ax in axes.flat:
        ax.set_visible(False)
    for ax, e in zip(axes.flat, idx):
        ax.set_visible(True)
        _arena(ax, f"episode {e}: {log.time_s[e]:.1f} s", log.world,
               None if log.obstacles is None else log.obstacles[int(e)],
               None if log.obstacle_boxes is None else log.obstacle_boxes[int(e)])
        _trajectory(ax, log, int(e), mark)
    if not idx:
        axes[0, 0].set_visible(True)
        _arena(axes[0, 0], "no such episodes", log.world)
    fig.suptitle(title, fontsize=10)
    _arena_layout(fig, rows, cols, 3.3, suptitle=True)
    extra = [("start", {"marker": "s", "mfc": "none", "mec": "0.3", "lw": 0}),
             ("goal (radius)", {"marker": "o", "mfc": "none", "mec": "k", "lw": 0, "ms": 9}),
             ("path (fainter = earlier)", {"color": "0.4", "lw": 2})]
    if mark:
        extra.append(("collision", {"marker": "x", "color": "0.3", "lw": 0, "mew": 2}))
    _robot_legend(fig, log.n_robots, extra)
    fig.subplots_adjust(bottom=fig.subplotpars.bottom + 0.3 / (3.3 * rows))
    return save_figure(fig, path)


def fig6_collision_trajectories(log: EpisodeLog, path: str | Path, max_episodes: int = 6) -> Path:
    """Fig. 6: trajectories of episodes that ended in a collision (x marks where)."""
    return _episode_grid(log, np.flatnonzero(log.outcome == COLLISION), "episodes ending in collisions", path,
                         True, max_episodes)


def fig8_success_trajectories(log: EpisodeLog, path: str | Path, max_episodes: int = 6) -> Path:
    """Fig. 8: trajectories of successful episodes."""
    return _episode_grid(log, np.flatnonzero(log.outcome == SUCCESS), "successful episodes", path, False,
                         max_episodes)


def fig7_collision_map(logs: dict[str, EpisodeLog], path: str | Path) -> Path:
    """Fig. 7: where robots collided, one panel per method and robot."""
    methods = list(logs)
    n = max(log.n_robots for log in logs.values()) if logs else 1
    fig, axes = plt.subplots(max(1, len(methods)), n, figsize=(3.2 * n, 3.2 * max(1, len(methods))), squeeze=False)
    for r, m in enumerate(methods):
        log = logs[m]
        for i in range(n):
            ax = axes[r, i]
            _arena(ax, f"{m}: robot {i}", log.world)
            if i < log.n_robots:
                hit = log.robot_category[:, i] > 0
                ax.scatter(log.final[hit, i, 0], log.final[hit, i, 1], marker="x", s=25, color=_color(i))
                ax.text(0.02, 0.95, f"{int(hit.sum())} collisions", fontsize=7, transform=ax.transAxes)
    _arena_layout(fig, max(1, len(methods)), n, 3.2)
    return save_figure(fig, path)


def fig9_goal_distribution(log: EpisodeLog, path: str | Path) -> Path:
    """Fig. 9: which goal positions each robot reached (marker area ~ count)."""
    n = log.n_robots
    fig, axes = plt.subplots(1, n, figsize=(3.4 * n, 3.4), squeeze=False)
    xy = log.reached_goal_xy()
    for i in range(n):
        ax = axes[0, i]
        pts = xy[:, i][log.reached[:, i]]
        _arena(ax, f"robot {i}: {len(pts)} goals reached", log.world)
        if len(pts):
            uniq, counts = np.unique(np.round(pts, 3), axis=0, return_counts=True)
            ax.scatter(uniq[:, 0], uniq[:, 1], s=15 + 200 * counts / counts.max(), color=_color(i), alpha=0.6)
        if log.n_episodes:
            ax.plot(*log.start[0, i, :2], marker="s", ms=7, mfc="none", mec=_color(i))
    _arena_layout(fig, 1, n, 3.4)
    _robot_legend(fig, n, [("goal reached (area ~ count)", {"marker": "o", "color": "0.5", "alpha": 0.6, "lw": 0}),
                           ("first episode's start", {"marker": "s", "mfc": "none", "mec": "0.3", "lw": 0})])
    fig.subplots_adjust(bottom=fig.subplotpars.bottom + 0.3 / 3.4)
    return save_figure(fig, path)


def fig_reward_terms(log: EpisodeLog, outcome: int, path: str | Path) -> Path:
    """Fig. 10 (outcome SUCCESS) / Fig. 11 (COLLISION): per-robot reward terms over one episode."""
    which = np.flatnonzero(log.outcome == outcome)
    n = log.n_robots
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.2), squeeze=False)
    for i in range(n):
        ax = axes[0, i]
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
        ax.grid(alpha=0.3)
        if ax.get_lines():
            ax.legend(fontsize=7)
    w = 4.2 * n  # fixed margins (inches): y tick labels left, the x label below, the title above
    fig.subplots_adjust(left=0.6 / w, right=1 - 0.15 / w, bottom=0.5 / 3.2, top=1 - 0.32 / 3.2,
                        wspace=0.75 / (4.2 - 0.75))
    return save_figure(fig, path)
