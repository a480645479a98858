"""The episode budget (``--episodes N``) and the warnings of a budget too small to read."""

import json

import numpy as np
import pytest

from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.env.episode import SUCCESS
from mrtanav.eval.protocol import check_budget, run_protocol
from mrtanav.eval.run import evaluate
from mrtanav.eval.sequences import SequenceBook
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import MIN_EPISODES, budget_warnings
from mrtanav.policies import NearestGoalPolicy
from tests.conftest import fixed_scenario


def test_book_counts_the_first_n_on_the_timeline():
    """Places on the one-world timeline: finished sequences count their episodes, running ones at
    least those begun; a world whose current episode is N or later stops counting."""
    book = SequenceBook(2, 0.0, max_episodes=3)
    el = np.zeros(2)
    assert book.may_start(el).tolist() == [True, True]
    book.end_episode(1, 1.0, False, 0)  # (seq 1, pos 0); world 1 repeats its goals
    assert book.place_lower_bound().tolist() == [0, 2]
    book.end_episode(1, 1.0, True, 1)  # (1, 1); world 1 starts sequence 2, at place >= 1 + 2
    assert book.place_lower_bound().tolist() == [0, 3] and book.may_start(el).tolist() == [True, False]
    book.end_episode(0, 5.0, True, 2)  # (0, 0); world 0 starts sequence 3
    assert not book.may_start(el).any()
    assert book.counted() == [2, 0, 1]  # (0, 0), (1, 0), (1, 1): sequence order, not the order they ended


@pytest.mark.parametrize("envs", [1, 3, 7])
def test_exactly_n_episodes_whatever_the_worlds(envs):
    scen = fixed_scenario([(0.0, 0.0, 0.0)], [(1.0, 0.0)])  # every episode a success of the same length
    res = run_protocol(NearestGoalPolicy(17), scen, None, num_envs=envs, seed=0, episodes=11)
    assert res.log.n_episodes == 11 and (res.log.outcome == SUCCESS).all()
    assert res.budget_episodes == 11 and res.budget_s == 0.0
    L = int(res.log.length[0])
    # the run stops once the counted episodes ended: no world plays a full episode more than it must
    assert res.steps <= L * (-(-11 // envs) + 1)


def test_episode_budget_is_a_prefix_of_the_time_budget():
    """The same worlds play the same episodes; N counts a prefix of the timeline the hours count."""
    scen = load_scenario("paper-test")
    key = lambda lg: {(int(e), int(s)) for e, s in zip(lg.env, lg.start_step)}  # noqa: E731
    by_time = run_protocol(NearestGoalPolicy(17), scen, 0.05, num_envs=4, seed=1).log
    small = run_protocol(NearestGoalPolicy(17), scen, None, num_envs=4, seed=1, episodes=8).log
    big = run_protocol(NearestGoalPolicy(17), scen, None, num_envs=4, seed=1, episodes=20).log
    assert by_time.n_episodes > 20 and small.n_episodes == 8 and big.n_episodes == 20
    assert key(small) < key(big) < key(by_time)


@pytest.mark.parametrize("hours, episodes, msg", [
    (None, None, "give one budget"), (1.0, 5, "not both"), (None, 0, "episodes must be a positive integer"),
    (None, 2.5, "episodes must be a positive integer"), (0.0, None, "sim_hours must be a positive number")])
def test_budget_refused(hours, episodes, msg):
    with pytest.raises(ValueError, match=msg):
        check_budget(hours, episodes)


def test_settings_episodes():
    s = EvalSettings(episodes=40)
    assert s.budget_hours is None and EvalSettings().budget_hours == 2.0
    with pytest.raises(ValueError, match="episodes must be a positive integer or None, got 0"):
        EvalSettings(episodes=0)


def test_results_record_the_budget(tmp_path):
    r = evaluate("nearest-goal", "paper-test", None, None, num_envs=2, episodes=3)
    assert (r["budget"], r["episodes_budget"], r["episodes"]) == ("episodes", 3, 3) and "sim_hours_budget" not in r
    r = evaluate("nearest-goal", "paper-test", 0.01, None, num_envs=2)
    assert r["budget"] == "sim_hours" and r["sim_hours_budget"] == 0.01 and "episodes_budget" not in r


def test_warnings_of_each_condition():
    row = {"episodes": MIN_EPISODES, "sim_seconds": 60.0, "simulated_s": 100.0, "num_envs": 8, "budget": "sim_hours"}
    assert budget_warnings(row) == []
    few = budget_warnings({**row, "episodes": MIN_EPISODES - 1})
    assert len(few) == 1 and f"only {MIN_EPISODES - 1} episodes counted" in few[0]
    lost = budget_warnings({**row, "sim_seconds": 40.0})
    assert len(lost) == 1 and "60% of the" in lost[0] and "fewer --envs (now 8)" in lost[0]


@pytest.mark.slow
def test_tiny_budgets_warn():
    """5 episodes in one world (too few, nothing discarded); 30 episodes over 64 worlds (enough, but
    most worlds' episodes start past the 30th); 0.005 h over 16 worlds (both); 0.2 h over 2 (neither)."""
    def warns(hours, episodes, envs):
        return evaluate("nearest-goal", "paper-test", hours, None, num_envs=envs, episodes=episodes)["warnings"]

    w = warns(None, 5, 1)
    assert len(w) == 1 and "only 5 episodes counted" in w[0] and w[0].endswith("raise --episodes")
    w = warns(None, 30, 64)
    assert len(w) == 1 and "was discarded" in w[0] and "use fewer --envs (now 64) or more --episodes" in w[0]
    w = warns(0.005, None, 16)
    assert len(w) == 2 and "--sim-hours" in w[0] and "--sim-hours" in w[1]
    assert warns(0.2, None, 2) == []


@pytest.mark.slow
def test_cli_prints_the_warning_once(tmp_path, capsys):
    out = tmp_path / "e"
    assert main(["eval", "--policy", "nearest-goal", "--out", str(out), "--quiet", "--episodes", "5",
                 "--envs", "4"]) == 0
    r = json.loads((out / "results.json").read_text())
    assert (r["budget"], r["episodes_budget"], r["episodes"]) == ("episodes", 5, 5) and len(r["warnings"]) == 2
    captured = capsys.readouterr()
    assert [x for x in captured.err.splitlines() if "warning" in x] == \
        [f"mrtanav: warning: {'; '.join(r['warnings'])}"]  # once, one line
    assert "5 episodes (the first 5 to start, --episodes)" in captured.out


def test_cli_budgets_are_exclusive(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["eval", "--policy", "random", "--out", str(tmp_path / "x"), "--sim-hours", "1", "--episodes", "3"])
    assert "not allowed with argument" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["eval", "--policy", "random", "--out", str(tmp_path / "x"), "--episodes", "0"])
    assert "--episodes must be >= 1" in capsys.readouterr().err
