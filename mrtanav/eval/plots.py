"""The paper's figures (Fig. 4-11) and the time-out figure, from training logs, result rows and
evaluation episode logs (matplotlib, PNG): the one module callers import figures from.

Each ``fig*`` function here draws its figure with a module of its own (:mod:`~mrtanav.eval.fig_training`,
:mod:`~mrtanav.eval.fig_bars`, :mod:`~mrtanav.eval.fig_arena`, :mod:`~mrtanav.eval.fig_rewards`;
shared pieces in :mod:`~mrtanav.eval.fig_common`) and saves it with :func:`save_figure`;
:func:`render` draws a list of figure jobs, in forked workers where it can.

Arena plots draw the world of the episode log (``log.world``: fence, boxes, circles, the random
obstacles of each episode, movers' start positions, the goal radius); robot i has colour
``ROBOT_COLORS[i]``. Per-robot figures wrap their panels into rows of at most four.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np

from mrtanav.env.episode import COLLISION, SUCCESS
from mrtanav.eval.fig_arena import draw_collision_map, draw_episode_grid, draw_goal_distribution
from mrtanav.eval.fig_bars import bar_metrics, draw_family_lines, draw_metric_bars, draw_timeouts, family_of
from mrtanav.eval.fig_common import ROBOT_COLORS, TERM_LABELS, method_colors, panel_grid, plt
from mrtanav.eval.fig_rewards import draw_reward_terms
from mrtanav.eval.fig_training import draw_training_curve, stage_offsets
from mrtanav.eval.log import EpisodeLog
from mrtanav.utils.files import atomic_path

# re-exported: callers import these from here (the figures moved to fig_*.py)
__all__ = ["ROBOT_COLORS", "TERM_LABELS", "bar_metrics", "family_metric_lines", "fig4_training_curve",
           "fig5_metric_bars", "fig6_collision_trajectories", "fig7_collision_map", "fig8_success_trajectories",
           "fig9_goal_distribution", "fig_reward_terms", "fig_timeouts", "method_colors", "panel_grid", "plt",
           "render", "save_figure", "stage_offsets"]

_family_of = family_of  # the old private name (tests read it)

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


def save_figure(fig: plt.Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` (PNG at 110 dpi, atomically, making its folder) and close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path, suffix=".png") as tmp:
        # every figure lays itself out (tight_layout); bbox_inches="tight" would draw it twice
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path


def fig4_training_curve(progress_csv: str | Path | Sequence[str | Path], path: str | Path,
                        labels: Sequence[str] | None = None) -> Path:
    """Fig. 4: mean episode reward (over robots) against robot-steps, a running mean with a +-1
    s.d. band. Several ``progress.csv`` files are stages of one training, drawn in sequence: each
    continues where the previous ended (a dotted line marks the boundary), one colour per stage."""
    files = [progress_csv] if isinstance(progress_csv, (str, Path)) else list(progress_csv)
    return save_figure(draw_training_curve(files, labels), path)


def fig5_metric_bars(results: Sequence[dict], path: str | Path) -> Path:
    """Fig. 5: one bar group per metric, one bar per method, with 95% CI whiskers."""
    return save_figure(draw_metric_bars(results), path)


def fig_timeouts(results: Sequence[dict], path: str | Path) -> Path:
    """The time-out figure: the share of episodes that timed out, a bar per method with its 95% CI."""
    return save_figure(draw_timeouts(results), path)


def family_metric_lines(rows: Sequence[dict], path: str | Path, panels: Sequence[tuple[str, str, float]],
                        ylabels: Sequence[str] | None = None) -> Path:
    """Each metric (key, title, scale) against the number of robots N, one line per method (and
    line style per family) with 95% CI whiskers; see :func:`mrtanav.eval.fig_bars.draw_family_lines`."""
    return save_figure(draw_family_lines(rows, panels, ylabels), path)


def fig6_collision_trajectories(log: EpisodeLog, path: str | Path, max_episodes: int = 6) -> Path:
    """Fig. 6: trajectories of episodes that ended in a collision (x marks where)."""
    return save_figure(draw_episode_grid(log, np.flatnonzero(log.outcome == COLLISION),
                                         "episodes ending in collisions", True, max_episodes), path)


def fig8_success_trajectories(log: EpisodeLog, path: str | Path, max_episodes: int = 6) -> Path:
    """Fig. 8: trajectories of successful episodes."""
    return save_figure(draw_episode_grid(log, np.flatnonzero(log.outcome == SUCCESS), "successful episodes",
                                         False, max_episodes), path)


def fig7_collision_map(logs: dict[str, EpisodeLog], path: str | Path) -> Path:
    """Fig. 7: where robots collided, one panel per method and robot (or per method, at many robots)."""
    return save_figure(draw_collision_map(logs), path)


def fig9_goal_distribution(log: EpisodeLog, path: str | Path) -> Path:
    """Fig. 9: which goal positions each robot reached (marker area ~ count), a panel per robot."""
    return save_figure(draw_goal_distribution(log), path)


def fig_reward_terms(log: EpisodeLog, outcome: int, path: str | Path) -> Path:
    """Fig. 10 (outcome SUCCESS) / Fig. 11 (COLLISION): per-robot reward terms over one episode."""
    return save_figure(draw_reward_terms(log, outcome), path)
