"""sweep-report on a hand-made sweep folder: per-seed rows, IQM, targets, time to quality, P(X > Y)."""

import json

import pytest
import yaml

from mrtanav.cli import main
from mrtanav.sweep.report import write_report
from mrtanav.sweep.runner import plan
from mrtanav.sweep.spec import load_sweep

SPEC = {"name": "hand", "config": "fast", "steps": 1000, "seeds": [0, 1, 2], "grid": {"ppo.lr": [1e-3, 5e-4]},
        "final": {"scenarios": ["paper-test", "paper-random-goals"], "seeds": [0, 1], "sim_hours": 2.0}}
SUCCESS = {0: [0.9, 0.95, 1.0], 1: [0.5, 0.6, 0.7]}  # per setting, per training seed


def _metrics(success: float) -> dict:
    perfect = success == 1.0
    return {"episodes": 400, "success_rate": success, "collision_pct": 0.0 if perfect else 5.0,
            "category_b_pct": 0.0, "timeout_pct": 0.0, "tai": 1.0, "episodes_per_2h": 400.0}


def _quick(path, rows):
    keys = ["iteration", "robot_steps", "wall_time_s", "success_rate", "collision_pct", "category_b_pct",
            "timeout_pct", "tai", "scenario"]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(",".join(keys) + "\n" + "".join(",".join(str(r.get(k, "paper-random-goals")) for k in keys)
                                                     + "\n" for r in rows))


def _row(it, steps, wall, coll, tout=0.0, succ=0.9):
    return {"iteration": it, "robot_steps": steps, "wall_time_s": wall, "success_rate": succ, "collision_pct": coll,
            "category_b_pct": 0.0, "timeout_pct": tout, "tai": 1.0}


@pytest.fixture()
def sweep_dir(tmp_path):
    record = plan(load_sweep(SPEC))
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    for t in record["trials"]:
        d = tmp_path / "trials" / t["id"]
        (d / "1-a").mkdir(parents=True)
        (d / "recipe.yaml").write_text(yaml.safe_dump({"stages": [{"folder": "1-a"}, {"folder": "2-b"}]}))
        (d / "stages.json").write_text(json.dumps({"stages": [
            {"folder": "1-a", "robot_steps": 1000, "wall_time_s": 60.0},
            {"folder": "2-b", "robot_steps": 1000, "wall_time_s": 60.0}], "robot_steps": 2000, "wall_time_s": 120}))
        # stage 1: collisions too high (then a waiting policy: no collisions, all time-outs); stage 2 reaches
        # the paper's level (collisions <= 8.955, time-outs <= 0.746) at its 500th robot-step, 30 s in
        _quick(d / "1-a" / "quick_eval.csv", [_row(1, 500, 30.0, 20.0), _row(2, 1000, 60.0, 0.0, tout=50.0)])
        _quick(d / "2-b" / "quick_eval.csv", [_row(1, 500, 30.0, 5.0), _row(2, 1000, 60.0, 1.0, succ=0.99)])
        if t["id"] == "s1-seed2":
            continue  # not finished
        succ = SUCCESS[t["setting"]][t["seed"]]
        final = {sc: {str(e): _metrics(succ) for e in (0, 1)} for sc in SPEC["final"]["scenarios"]}
        (d / "trial.json").write_text(json.dumps({**t, "final": final, "training": {"wall_time_s": 120.0,
                                                                                    "robot_steps": 2000}}))
    return tmp_path


def test_report_numbers_by_hand(sweep_dir):
    rep = write_report(sweep_dir)
    s0, s1 = rep["settings"]
    assert s0["seeds"] == [0, 1, 2] and s1["seeds"] == [0, 1] and s1["trials"] == 3
    # IQM of 0.9, 0.9, 0.95, 0.95, 1, 1 (3 seeds x 2 scenarios): the middle four, 0.95
    assert s0["across_seeds"]["success_rate"]["all"]["iqm"] == pytest.approx(0.95)
    lo, hi = s0["across_seeds"]["success_rate"]["all"]["ci95"]
    assert 0.9 <= lo <= 0.95 <= hi <= 1.0
    assert s0["meeting_targets"] == {"paper-test": 1, "paper-random-goals": 1}  # only the seed at 100%, 0 collisions
    t = s0["per_seed"][0]["time_to_paper_level"]
    assert t == {"robot_steps": 1500, "wall_time_s": 90.0}  # stage 2's first row, offset by stage 1
    assert s0["time_to_quality"]["time_to_paper_level"] == {"reached": 3, "of": 3, "median_wall_time_s": 90.0,
                                                            "median_robot_steps": 1500.0}
    # our targets (collisions <= 2%, success >= 97%, ...) only at stage 2's second row: 1% and 99%
    assert s0["per_seed"][0]["time_to_targets"] == {"robot_steps": 2000, "wall_time_s": 120.0}
    poi = {(p["x"], p["y"]): p["p"] for p in rep["probability_of_improvement"]}
    assert poi[("ppo.lr=0.001", "ppo.lr=0.0005")] == 1.0 and poi[("ppo.lr=0.0005", "ppo.lr=0.001")] == 0.0
    md = (sweep_dir / "report" / "report.md").read_text()
    assert "| **IQM** | 95.0%" in md and "2 of 3 seeds finished" in md
    for f in ("curves.png", "profiles.png", "report.json"):
        assert (sweep_dir / "report" / f).stat().st_size > 1000


def test_cli_report_and_refusals(sweep_dir, tmp_path, capsys):
    assert main(["sweep-report", str(sweep_dir), "--out", str(tmp_path / "r")]) == 0
    assert "3 of 3 seeds finished; paper-test: 1 meet the targets" in capsys.readouterr().out
    assert main(["sweep-report", str(tmp_path / "nothing")]) == 2
    assert "no sweep here" in capsys.readouterr().err
    assert main(["sweep-report", str(sweep_dir), "--metric", "nope"]) == 2
    capsys.readouterr()
    assert main(["sweep-report", str(sweep_dir), "--carry", str(tmp_path / "absent.json")]) == 2
    assert "--carry" in capsys.readouterr().err
    assert main(["sweep-report", str(sweep_dir), "--out", str(tmp_path / "c"), "--carry",
                 str(tmp_path / "r" / "report.json")]) == 0  # carrying the same seeds adds nothing
    assert json.loads((tmp_path / "c" / "report.json").read_text())["settings"][0]["seeds"] == [0, 1, 2]
    capsys.readouterr()
    # JSON that is not a sweep report: one line naming the file and what is off, never a KeyError
    for i, content in enumerate(["[1, 2]", '{"settings": 3}', '{"settings": [{"label": "s0"}]}', "not json"]):
        bad = tmp_path / f"bad{i}.json"
        bad.write_text(content)
        assert main(["sweep-report", str(sweep_dir), "--out", str(tmp_path / f"o{i}"), "--carry", str(bad)]) == 2
        err = capsys.readouterr().err
        assert f"--carry {bad}: not a" in err and "Traceback" not in err and "KeyError" not in err


def test_carry_keeps_an_earlier_reports_seeds(sweep_dir, tmp_path):
    """Seeds of an earlier report whose trial folders are gone come back with their rows and curves, and
    the across-seed figures are computed over all of them as if the folders were there."""
    whole = write_report(sweep_dir, tmp_path / "whole")
    import shutil

    for t in ("s0-seed0", "s0-seed1"):
        shutil.rmtree(sweep_dir / "trials" / t)
    alone = write_report(sweep_dir, tmp_path / "alone")
    assert alone["settings"][0]["seeds"] == [2]
    got = write_report(sweep_dir, tmp_path / "again", carry=tmp_path / "whole" / "report.json")
    g0, w0 = got["settings"][0], whole["settings"][0]
    assert g0["seeds"] == [0, 1, 2] and g0["trials"] == 3
    assert g0["across_seeds"] == w0["across_seeds"] and g0["time_to_quality"] == w0["time_to_quality"]
    assert g0["curves"] == w0["curves"] and g0["meeting_targets"] == w0["meeting_targets"]
    assert [bool(p.get("carried_from")) for p in g0["per_seed"]] == [True, True, False]
    assert g0["per_seed"][2]["final_by_eval_seed"]["paper-test"]["0"]["success_rate"] == 1.0
    assert g0["per_seed"][2]["threads"] == 1 and got["probability_of_improvement"] == whole[
        "probability_of_improvement"]
    md = (tmp_path / "again" / "report.md").read_text()
    assert "| 0 (c) |" in md and "carried from an earlier report" in md
    # carried twice: the rows keep where they first came from
    again = write_report(sweep_dir, tmp_path / "twice", carry=tmp_path / "again" / "report.json")
    assert again["settings"][0]["per_seed"][0]["carried_from"] == str(tmp_path / "whole" / "report.json")
    other = json.loads((tmp_path / "whole" / "report.json").read_text())
    other["final_sim_hours"] = 0.5
    (tmp_path / "other.json").write_text(json.dumps(other))
    with pytest.raises(ValueError, match=r"--carry .*other.json: its final_sim_hours is 0.5, this sweep's is 2.0"):
        write_report(sweep_dir, tmp_path / "x", carry=tmp_path / "other.json")
    (tmp_path / "junk.json").write_text("{")
    with pytest.raises(ValueError, match="not a readable report.json"):
        write_report(sweep_dir, tmp_path / "x", carry=tmp_path / "junk.json")


def test_shield_columns_are_reported_beside_the_plain_ones(tmp_path):
    """final.shield: the report has a table per column, ``<scenario>+shield`` after the plain ones, and
    its across-seed IQM is that column's alone (hand values: 0.5 plain, 1.0 behind the shield)."""
    final_spec = {**SPEC["final"], "scenarios": ["paper-test"], "shield": True}
    spec = {**SPEC, "grid": {}, "seeds": [0, 1], "final": final_spec}
    record = plan(load_sweep(spec))
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    for t in record["trials"]:
        d = tmp_path / "trials" / t["id"]
        d.mkdir(parents=True)
        final = {"paper-test": {"0": _metrics(0.5), "1": _metrics(0.5)},
                 "paper-test+shield": {"0": _metrics(1.0), "1": _metrics(1.0)}}
        (d / "trial.json").write_text(json.dumps({**t, "final": final, "training": {"wall_time_s": 1.0,
                                                                                    "robot_steps": 10}}))
    rep = write_report(tmp_path, tmp_path / "r")
    assert rep["final_scenarios"] == ["paper-test", "paper-test+shield"]
    across = rep["settings"][0]["across_seeds"]["success_rate"]
    assert across["paper-test"]["iqm"] == pytest.approx(0.5)
    assert across["paper-test+shield"]["iqm"] == pytest.approx(1.0)
    text = (tmp_path / "r" / "report.md").read_text()
    assert text.index("`paper-test`:") < text.index("`paper-test+shield`:")
