"""The episode log carries the world; episodes.csv round-trips; figures draw the simulated arena."""

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from mrtanav.env.config import load_scenario  # noqa: E402
from mrtanav.eval import plots  # noqa: E402
from mrtanav.eval.log import read_episode_csv  # noqa: E402
from mrtanav.eval.protocol import run_protocol  # noqa: E402
from mrtanav.policies.scripted import NearestGoalPolicy  # noqa: E402

WIDE = {"geometry": {"arena": {"xmin": -3.0, "xmax": 2.0, "ymin": -1.0, "ymax": 1.5}, "boxes": [[1.0, 1.0, 0.2, 0.1]],
                     "circles": [[-2.0, 0.5, 0.25]]},
        "starts": {"mode": "random"}, "goals": {"mode": "random", "E_g": 1}, "n_robots": 2, "n_goals": 3,
        "task": {"goal_radius": 0.25}}


@pytest.fixture(scope="module")
def result():
    return run_protocol(NearestGoalPolicy(17), load_scenario(WIDE), 0.05, num_envs=4, seed=0)


def test_log_holds_the_world(result):
    w = result.log.world
    assert w["arena"] == {"xmin": -3.0, "xmax": 2.0, "ymin": -1.0, "ymax": 1.5, "wall_thickness": 0.15}
    assert w["boxes"] == [[1.0, 1.0, 0.2, 0.1]] and w["circles"] == [[-2.0, 0.5, 0.25]]
    assert w["goal_radius"] == 0.25 and w["n_goals"] == 3 and result.log.goals.shape[1:] == (3, 2)


def test_episodes_csv_round_trip(result, tmp_path):
    log = result.log
    log.write_csv(tmp_path / "episodes.csv")
    log.write_world(tmp_path / "world.json")
    back = read_episode_csv(tmp_path / "episodes.csv")
    assert back.n_episodes == log.n_episodes and back.n_goals == 3 and back.world["arena"] == log.world["arena"]
    assert back.reward_terms == log.reward_terms
    for name, tol in (("start", 1e-4), ("goals", 1e-4), ("final", 1e-4), ("distance_m", 1e-4), ("returns", 1e-4),
                      ("time_s", 0.05), ("arrival_time_s", 0.05)):
        np.testing.assert_allclose(getattr(back, name), getattr(log, name), atol=tol, err_msg=name)
    for name in ("env", "start_step", "length", "outcome", "category", "combo", "goal", "robot_category"):
        np.testing.assert_array_equal(getattr(back, name), getattr(log, name), err_msg=name)
    assert np.abs(log.final[..., 2]).max() > 0  # the final yaw is really there and came back


def test_figures_draw_the_simulated_arena(result, tmp_path):
    captured = {}
    real_save = plots.save_figure

    def spy(fig, path):
        ax = fig.axes[0]
        captured[path.name] = (ax.get_xlim(), ax.get_ylim(), len(ax.patches))
        return real_save(fig, path)

    plots.save_figure = spy
    try:
        plots.fig8_success_trajectories(result.log, tmp_path / "f8.png")
        plots.fig9_goal_distribution(result.log, tmp_path / "f9.png")
    finally:
        plots.save_figure = real_save
    (x0, x1), (y0, y1), n_patches = captured["f8.png"]
    assert x0 == pytest.approx(-3.25) and x1 == pytest.approx(2.25) and y0 == pytest.approx(-1.25)
    assert y1 == pytest.approx(1.75)
    assert n_patches >= 2 + 1 + 1 + 3  # fence (2), box, circle, 3 goal discs
