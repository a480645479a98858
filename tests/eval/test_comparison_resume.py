"""A stopped comparison keeps the evaluations it finished: exact episode logs, the same table."""

import numpy as np
import pytest

from mrtanav.env.config import load_scenario
from mrtanav.eval.comparison import run_comparison
from mrtanav.eval.log import load_log, save_log
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies.registry import make_policy


@pytest.mark.slow
def test_episode_log_round_trips_exactly(tmp_path):
    scen = load_scenario("clutter-2")  # random cylinders and boxes: every optional field is there
    log = run_protocol(make_policy("hungarian-orca", scen, seed=1)[0], scen, 0.01, num_envs=4, seed=1).log
    save_log(log, tmp_path / "l.npz")
    back = load_log(tmp_path / "l.npz")
    for name in ("outcome", "start", "goals", "final", "returns", "arrival_time_s", "obstacles", "obstacle_boxes"):
        a, b = getattr(log, name), getattr(back, name)
        assert (a is None and b is None) or np.array_equal(a, b, equal_nan=True), name
    assert len(back.paths) == len(log.paths) and all(np.array_equal(p, q) for p, q in zip(log.paths, back.paths))
    assert all(np.array_equal(p, q) for p, q in zip(log.terms, back.terms))
    assert back.world == log.world and back.reward_terms == log.reward_terms and back.dt == log.dt


@pytest.mark.slow
def test_resume_reads_finished_runs_back(tmp_path):
    args = (["nearest-goal", "hungarian-orca"], "paper-test", 0.005, (0, 1))
    full = run_comparison(*args, out=tmp_path / "a", num_envs=4, with_paper=False, log=lambda m: None)
    run_comparison(*args, out=tmp_path / "b", num_envs=4, with_paper=False, log=lambda m: None)
    runs = tmp_path / "b" / "runs"
    (runs / "hungarian-orca-seed1.json").unlink()  # the run that was going when it stopped
    said: list[str] = []
    again = run_comparison(*args, out=tmp_path / "b", num_envs=4, with_paper=False, log=said.append, resume=True)
    assert again == full
    assert sum("read back from" in m for m in said) == 3 and any("hungarian-orca seed 1:" in m for m in said)
    said.clear()
    run_comparison(["nearest-goal"], "paper-test", 0.01, (0,), out=tmp_path / "b", num_envs=4, with_paper=False,
                   log=said.append, resume=True)  # other settings: not reused
    assert not any("read back from" in m for m in said)
