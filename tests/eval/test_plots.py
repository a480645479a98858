"""Every figure function writes a valid, non-empty PNG (and copes with missing episode kinds)."""

import csv

import numpy as np
import pytest

from mrtanav.env.episode import COLLISION, SUCCESS
from mrtanav.eval import plots
from tests.eval.synthetic import synthetic_log

PNG = b"\x89PNG\r\n\x1a\n"


def _check_png(path):
    data = path.read_bytes()
    assert data[:8] == PNG and len(data) > 5000
    import matplotlib.image as mpimg

    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    assert np.ptp(img[..., :3]) > 0.2  # not a blank canvas


def test_episode_figures(tmp_path):
    log = synthetic_log()
    _check_png(plots.fig6_collision_trajectories(log, tmp_path / "f6.png"))
    _check_png(plots.fig7_collision_map({"a": log, "b": log}, tmp_path / "f7.png"))
    _check_png(plots.fig8_success_trajectories(log, tmp_path / "f8.png"))
    _check_png(plots.fig9_goal_distribution(log, tmp_path / "f9.png"))
    _check_png(plots.fig_reward_terms(log, SUCCESS, tmp_path / "f10.png"))
    _check_png(plots.fig_reward_terms(log, COLLISION, tmp_path / "f11.png"))


def test_bar_and_training_figures(tmp_path):
    res = [{"method": m, "success_rate": s, "success_rate_ci95": [s - 0.1, s + 0.05], "collision_pct": 3.0,
            "collision_pct_ci95": [1.0, 5.0], "tai": t, "tai_ci95": [t, t]}
           for m, s, t in (("x", 0.9, 0.9), ("y", 0.5, 0))]
    _check_png(plots.fig5_metric_bars(res, tmp_path / "f5.png"))
    stages = []
    for k, n in enumerate((40, 25)):
        progress = tmp_path / f"stage{k}.csv"
        with open(progress, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["iteration", "robot_steps", "wall_time_s", "episode_reward"])
            for i in range(n):
                w.writerow([i + 1, 4096 * (i + 1), 60.0 * i, 10 * np.log1p(i)])
        stages.append(progress)
    _check_png(plots.fig4_training_curve(stages[0], tmp_path / "f4.png"))
    _check_png(plots.fig4_training_curve(stages, tmp_path / "f4s.png", labels=["stage 1", "stage 2"]))
    assert plots.stage_offsets(stages) == [0.0, 40 * 4096.0]  # stage 2 continues where stage 1 ended


@pytest.mark.parametrize("outcome", [SUCCESS, COLLISION])
def test_figures_without_matching_episodes(tmp_path, outcome):
    log = synthetic_log()
    keep = log.outcome != outcome
    sub = type(log)(**{**{k: (v[keep] if isinstance(v, np.ndarray) else v) for k, v in log.__dict__.items()},
                       "paths": [p for p, k in zip(log.paths, keep) if k],
                       "terms": [t for t, k in zip(log.terms, keep) if k]})
    assert plots.fig_reward_terms(sub, outcome, tmp_path / "r.png").stat().st_size > 0
    grid = plots.fig6_collision_trajectories if outcome == COLLISION else plots.fig8_success_trajectories
    assert grid(sub, tmp_path / "g.png").stat().st_size > 0


def test_parallel_rendering_writes_the_same_files(tmp_path):
    """Figures drawn by forked workers are byte-identical to figures drawn in this process."""
    log = synthetic_log()

    def jobs(d):
        return [("f6", plots.fig6_collision_trajectories, (log, d / "f6.png"), 1.0),
                ("f9", plots.fig9_goal_distribution, (log, d / "f9.png"), 2.0),  # drawn first by the pool
                ("f10", plots.fig_reward_terms, (log, SUCCESS, d / "f10.png"), 1.0)]

    one = plots.render(jobs(tmp_path / "one"), workers=1)
    two = plots.render(jobs(tmp_path / "two"), workers=2)
    assert list(one) == list(two) == ["f6", "f9", "f10"]
    for k in one:
        assert one[k].read_bytes() == two[k].read_bytes() and two[k].parent == tmp_path / "two"


def test_training_curve_is_a_running_mean_with_a_band(tmp_path):
    """Fig. 4: a stage of >= 5 points is its running mean with a +-1 s.d. band (not a faint line
    only), axes labelled; a stage of fewer points is its points joined."""
    from matplotlib.collections import PolyCollection

    from mrtanav.eval.fig_training import draw_training_curve, rolling_band

    rng = np.random.default_rng(0)
    files = []
    for k, n in enumerate((60, 3)):
        progress = tmp_path / f"s{k}" / "progress.csv"
        progress.parent.mkdir()
        with open(progress, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["iteration", "robot_steps", "episode_reward"])
            for i in range(n):
                w.writerow([i + 1, 1000 * (i + 1), i + rng.normal(0, 2)])
        files.append(progress)
    fig = draw_training_curve(files, labels=["long", "short"])
    ax = fig.axes[0]
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) == 1  # the long stage's band; the short stage has none
    assert ax.get_xlabel().startswith("robot-steps [millions]") and ax.get_ylabel() == "mean episode reward per robot"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["long: +-1 s.d. over 3 iterations", "long: running mean", "short"]
    short = next(ln for ln in ax.get_lines() if ln.get_label() == "short")
    assert short.get_marker() == "o" and len(short.get_xdata()) == 3
    plots.plt.close(fig)
    mean, sd = rolling_band(np.array([1.0, 3.0, 5.0, 7.0]), 2)
    np.testing.assert_allclose(mean, [2.0, 4.0, 6.0])
    np.testing.assert_allclose(sd, [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="window"):
        rolling_band(np.ones(3), 4)
