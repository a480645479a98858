"""Every per-robot figure stays readable at N = 2, 6 and 16: the saved PNG is at most 2000 px wide,
no more than 3.5 times longer one way than the other, and each panel keeps a minimum size (the
panels wrap into rows of at most four instead of one long row)."""

import matplotlib.image as mpimg
import numpy as np
import pytest

from mrtanav.env.episode import COLLISION, SUCCESS, TIMEOUT
from mrtanav.eval import fig_arena, fig_bars, fig_rewards, plots
from mrtanav.eval.fig_common import panel_grid
from mrtanav.eval.log import EpisodeLog

MAX_WIDTH_PX, MAX_ASPECT, MIN_PANEL_PX = 2000, 3.5, 200
DPI = 110  # save_figure's


def synthetic_log_n(n: int, seed: int = 0) -> EpisodeLog:
    """Four short episodes of ``n`` robots in the default arena (successes, a collision, a time-out),
    every robot reaching a goal in the first episode; seeded."""
    rng = np.random.default_rng(seed)
    E, L = 4, 10
    start = np.concatenate([rng.uniform(-1.5, 1.5, (E, n, 2)), np.zeros((E, n, 1))], -1)
    goals = rng.uniform(-1.5, 1.5, (E, n, 2))
    goal = np.full((E, n), -1)
    goal[0] = np.arange(n)
    outcome = np.array([SUCCESS, COLLISION, TIMEOUT, SUCCESS])
    robot_cat = np.zeros((E, n), int)
    robot_cat[1, 0] = robot_cat[1, n - 1] = 2
    ends = np.concatenate([goals, np.zeros((E, n, 1))], -1)
    paths = [np.linspace(start[e], ends[e], L + 1) for e in range(E)]
    terms = [rng.normal(0.0, 0.3, (L, n, 4)) for _ in range(E)]
    return EpisodeLog(n_robots=n, dt=0.2, env=np.arange(E), start_step=np.zeros(E, int), length=np.full(E, L),
                      time_s=np.full(E, L * 0.2), outcome=outcome, category=(outcome == COLLISION) * 2,
                      combo=np.zeros(E, int), start=start, goals=goals, goal=goal,
                      arrival_time_s=np.where(goal >= 0, 5.0, np.nan), distance_m=np.ones((E, n)),
                      robot_category=robot_cat, final=ends, returns=np.zeros((E, n, 4)), paths=paths, terms=terms)


def _figures(log: EpisodeLog):
    """(name, Figure) of every figure drawn per robot or per episode of one log."""
    return [("fig6", fig_arena.draw_episode_grid(log, np.flatnonzero(log.outcome == COLLISION), "c", True, 6)),
            ("fig7", fig_arena.draw_collision_map({"a": log})),
            ("fig7 (3 methods)", fig_arena.draw_collision_map({"a": log, "b": log, "c": log})),
            ("fig8", fig_arena.draw_episode_grid(log, np.flatnonzero(log.outcome == SUCCESS), "s", False, 6)),
            ("fig9", fig_arena.draw_goal_distribution(log)),
            ("fig10", fig_rewards.draw_reward_terms(log, SUCCESS)),
            ("fig11", fig_rewards.draw_reward_terms(log, COLLISION))]


def _visible_panels(fig):
    return [ax for ax in fig.axes if ax.get_visible()]


@pytest.mark.parametrize("n", [2, pytest.param(6, marks=pytest.mark.slow), pytest.param(16, marks=pytest.mark.slow)])
def test_per_robot_figures_are_readable_at_any_n(tmp_path, n):
    log = synthetic_log_n(n)
    for name, fig in _figures(log):
        w_in, h_in = fig.get_size_inches()
        panels = _visible_panels(fig)
        sizes = [(ax.get_position().width * w_in * DPI, ax.get_position().height * h_in * DPI) for ax in panels]
        path = plots.save_figure(fig, tmp_path / f"{name}.png")
        h, w = mpimg.imread(path).shape[:2]
        assert abs(w - w_in * DPI) <= 1 and abs(h - h_in * DPI) <= 1, name  # the PNG is the figure
        assert w <= MAX_WIDTH_PX, f"{name} at N={n}: {w} x {h} px"
        assert max(w / h, h / w) <= MAX_ASPECT, f"{name} at N={n}: {w} x {h} px"
        assert min(min(s) for s in sizes) >= MIN_PANEL_PX, f"{name} at N={n}: panels {min(sizes)} px"
        cols = len({round(ax.get_position().x0, 3) for ax in panels})
        assert cols <= 4, f"{name} at N={n}: {cols} columns"


def test_six_robots_wrap_into_two_rows_of_three():
    """The issue's case: Figs. 9 and 10 at N = 6 were one row of six panels (2772 x 352 px)."""
    log = synthetic_log_n(6)
    for fig in (fig_arena.draw_goal_distribution(log), fig_rewards.draw_reward_terms(log, SUCCESS)):
        panels = _visible_panels(fig)
        assert len(panels) == 6
        assert len({round(ax.get_position().x0, 3) for ax in panels}) == 3
        assert len({round(ax.get_position().y0, 3) for ax in panels}) == 2
        plots.plt.close(fig)
    assert panel_grid(2) == (1, 2) and panel_grid(6) == (2, 3) and panel_grid(16) == (4, 4)
    assert panel_grid(5) == (2, 3) and panel_grid(1) == (1, 1) and panel_grid(4) == (1, 4)
    with pytest.raises(ValueError, match="max_cols"):
        panel_grid(3, 0)


def test_reward_terms_have_a_y_label_on_each_row():
    fig = fig_rewards.draw_reward_terms(synthetic_log_n(6), COLLISION)
    labelled = [ax for ax in _visible_panels(fig) if ax.get_ylabel()]
    assert len(labelled) == 2 and all(ax.get_ylabel() == "reward per step" for ax in labelled)
    plots.plt.close(fig)


def test_many_methods_at_many_robots_get_one_panel_per_method():
    log = synthetic_log_n(16)
    fig = fig_arena.draw_collision_map({f"m{k}": log for k in range(3)})
    assert [ax.get_title() for ax in _visible_panels(fig)] == ["m0: 16 robots", "m1: 16 robots", "m2: 16 robots"]
    plots.plt.close(fig)


def test_timeout_figure_names_each_method_and_its_share(tmp_path):
    rows = [{"method": m, "timeout_pct": t, "timeout_pct_ci95": [max(0.0, t - 5), t + 5], "episodes": 40}
            for m, t in (("fan", 12.5), ("long", 0.0), ("pretrained", 55.0))]
    rows.append({"method": "missing", "episodes": 3})  # no time-out figure: drawn as n/a, not a crash
    fig = fig_bars.draw_timeouts(rows)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["fan", "long", "pretrained", "missing"]
    assert [p.get_height() for p in ax.patches] == [12.5, 0.0, 55.0, 0.0]
    assert "12.5%\nof 40" in [t.get_text() for t in ax.texts] and "n/a\nof 3" in [t.get_text() for t in ax.texts]
    assert ax.get_ylabel() == "episodes timed out [%]"
    path = plots.save_figure(fig, tmp_path / "t.png")
    assert mpimg.imread(path).shape[1] <= MAX_WIDTH_PX
