"""QuickEval (the source of every time-to-quality record): rows, columns, trimming on resume."""

import csv
from types import SimpleNamespace

import pytest

from mrtanav.eval.periodic import QuickEval, fields
from mrtanav.eval.run import evaluate
from mrtanav.policies.scripted import NearestGoalPolicy
from mrtanav.train.checkpoint import Counters


def _trainer(it):
    return SimpleNamespace(policy=SimpleNamespace(**{k: getattr(NearestGoalPolicy(17), k) for k in ("name", "task")},
                                                  n_goals_input=None, device="cpu",
                                                  act=NearestGoalPolicy(17).act),
                           counters=Counters(iteration=it, robot_steps=100 * it, wall_time_s=1.5 * it))


def test_rows_equal_a_direct_evaluation_and_trim_on_resume(tmp_path):
    q = QuickEval(tmp_path, every=2, scenario="paper-random-goals", sim_hours=0.02, num_envs=4, seed=100)
    assert q(_trainer(1), {}) is None  # not an evaluation iteration
    row = q(_trainer(2), {})
    q(_trainer(4), {})
    direct = evaluate(NearestGoalPolicy(17), "paper-random-goals", 0.02, None, num_envs=4, seed=100)
    assert row["episodes"] == direct["episodes"] > 0
    assert row["success_rate"] == pytest.approx(direct["success_rate"], abs=1e-5)
    assert row["collision_pct"] == pytest.approx(direct["collision_pct"], abs=1e-5)
    with open(tmp_path / "quick_eval.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
    assert tuple(reader.fieldnames) == fields() and [int(r["iteration"]) for r in rows] == [2, 4]
    assert int(rows[0]["robot_steps"]) == 200 and float(rows[1]["wall_time_s"]) == 6.0
    resumed = QuickEval(tmp_path, every=2, scenario="paper-random-goals")
    with open(tmp_path / "quick_eval.csv", newline="") as fh:  # nothing is touched before begin()
        assert [int(r["iteration"]) for r in csv.DictReader(fh)] == [2, 4]
    resumed.begin(3)  # train() calls it once the folder is checked: resumed from iteration 3
    with open(tmp_path / "quick_eval.csv", newline="") as fh:
        assert [int(r["iteration"]) for r in csv.DictReader(fh)] == [2]


def test_quick_evaluations_refuse_test_settings(tmp_path):
    """Quick evaluations steer training (and model selection): never on a test-only scenario or a
    test seed (mrtanav/eval/splits.yaml)."""
    with pytest.raises(ValueError, match="'paper-test': it is a test-only scenario of the 'paper' family"):
        QuickEval(tmp_path, every=2, scenario="paper-test")
    with pytest.raises(ValueError, match=r"must use a validation seed .*not 1 \(a test seed\)"):
        QuickEval(tmp_path, every=2, scenario="dense-4", seed=1)
    QuickEval(tmp_path, every=2, scenario="dense-4", seed=101)  # a validation seed of a trained family
    assert not (tmp_path / "quick_eval.csv").exists()


def test_quick_evaluations_reach_tensorboard_against_robot_steps(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    q = QuickEval(tmp_path, every=2, scenario="paper-random-goals", sim_hours=0.01, num_envs=2, seed=100)
    q.begin(0, 0)
    rows = [q(_trainer(it), {}) for it in (2, 4)]
    q.close()
    acc = EventAccumulator(str(tmp_path / "tb" / "quick_eval"))
    acc.Reload()
    events = acc.Scalars("quick_eval/paper-random-goals/success_rate")
    assert [e.step for e in events] == [200, 400]  # robot-steps, not iterations
    assert [e.value for e in events] == pytest.approx([r["success_rate"] for r in rows])


def test_a_quick_eval_csv_without_a_newer_column_is_rewritten_not_misaligned(tmp_path):
    """quick_eval.csv written before solved_rate existed: appending rewrites it with the current
    columns (old rows keep their values, the new column empty) instead of shifting every value."""
    import csv as _csv

    from mrtanav.eval.periodic import QuickEval

    q = QuickEval(tmp_path, every=1, tensorboard=False)
    old = [f for f in q.fields if f != "solved_rate"]
    with open(q.path, "w", newline="") as fh:
        w = _csv.DictWriter(fh, old)
        w.writeheader()
        w.writerow({f: (0.5 if f == "success_rate" else 1) for f in old})
    q._write([{f: (0.25 if f == "solved_rate" else 2) for f in q.fields}], "a")
    with open(q.path, newline="") as fh:
        rows = list(_csv.DictReader(fh))
    assert list(rows[0]) == list(q.fields)
    assert rows[0]["success_rate"] == "0.5" and rows[0]["solved_rate"] == ""
    assert rows[1]["solved_rate"] == "0.25" and rows[1]["iteration"] == "2"
