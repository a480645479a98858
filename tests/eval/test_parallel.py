"""compare --jobs: evaluations in worker processes give exactly a sequential run's numbers."""

import json

import pytest

from mrtanav.cli import main
from mrtanav.eval import parallel
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import EvalTask


def _rows(path):
    data = json.loads(path.read_text())
    return data["rows"] if "rows" in data else data["methods"]


@pytest.mark.slow
def test_family_with_two_jobs_equals_one_job(tmp_path):
    base = ["compare", "--methods", "nearest-goal", "hungarian-orca", "--scenario", "dense-3,clutter-2",
            "--sim-hours", "0.004", "--seeds", "0", "1", "--envs", "2", "--quiet", "--threads", "1"]
    assert main([*base, "--out", str(tmp_path / "one")]) == 0
    assert main([*base, "--out", str(tmp_path / "two"), "--jobs", "2"]) == 0
    one, two = _rows(tmp_path / "one" / "family.json"), _rows(tmp_path / "two" / "family.json")
    assert [(r["scenario"], r["method"]) for r in two] == [(r["scenario"], r["method"]) for r in one]
    assert one == two  # every pooled metric, CI and per-seed spread, bit for bit
    for scen in ("dense-3", "clutter-2"):
        assert sorted(p.name for p in (tmp_path / "two" / scen / "runs").glob("*.json")) == [
            "hungarian-orca-seed0.json", "hungarian-orca-seed1.json", "nearest-goal-seed0.json",
            "nearest-goal-seed1.json"]
    # scenario by scenario: dense-3's table is written before clutter-2's first evaluation
    first_of_next = min(p.stat().st_mtime_ns for p in (tmp_path / "two" / "clutter-2" / "runs").glob("*.json"))
    assert (tmp_path / "two" / "dense-3" / "summary.json").stat().st_mtime_ns <= first_of_next


@pytest.mark.slow
def test_single_scenario_and_resume_plan(tmp_path):
    args = ["compare", "--methods", "nearest-goal", "--scenario", "dense-3", "--sim-hours", "0.004", "--seeds",
            "0", "1", "--envs", "2", "--quiet", "--threads", "1", "--out", str(tmp_path), "--jobs", "2"]
    assert main(args) == 0
    first = _rows(tmp_path / "summary.json")
    # both evaluations are on disk: a resumed plan has nothing left to run
    settings = EvalSettings(sim_hours=0.004, seeds=(0, 1), num_envs=2, out=tmp_path, resume=True)
    tasks = [EvalTask("nearest-goal", "dense-3", seed) for seed in (0, 1)]
    assert parallel.ProcessExecutor(2).pending(tasks, settings) == []
    (tmp_path / "runs" / "nearest-goal-seed1.json").unlink()  # as if stopped before seed 1 finished
    left = parallel.ProcessExecutor(2).pending(tasks, settings)
    assert [(t.spec, t.seed) for t in left] == [("nearest-goal", 1)]
    assert main([*args, "--overwrite"]) == 0 and _rows(tmp_path / "summary.json") == first


def test_refusals(tmp_path, capsys):
    assert main(["compare", "--methods", "nearest-goal", "--jobs", "2", "--quiet"]) == 2
    assert "--jobs runs evaluations in processes that write into --out" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["compare", "--methods", "nearest-goal", "--jobs", "0", "--out", str(tmp_path)])
    assert "--jobs must be >= 1, got 0" in capsys.readouterr().err
    with pytest.raises(ValueError, match="--jobs must be at least 1"):
        parallel.ProcessExecutor(0)


@pytest.mark.slow
def test_overwrite_with_jobs_never_reuses_an_old_summary(tmp_path):
    """--overwrite refreshes every scenario: a finished scenario's summary.json from an earlier run
    (here altered by hand) is not read back just because the evaluations ran in processes."""
    args = ["compare", "--methods", "nearest-goal", "--scenario", "dense-3,dense-4", "--sim-hours", "0.004",
            "--seeds", "0", "--envs", "2", "--quiet", "--threads", "1", "--out", str(tmp_path), "--jobs", "2"]
    assert main(args) == 0
    first = _rows(tmp_path / "family.json")
    summary = tmp_path / "dense-3" / "summary.json"
    old = json.loads(summary.read_text())
    old["methods"][0]["success_rate"] = -1.0
    summary.write_text(json.dumps(old))
    assert main([*args, "--overwrite"]) == 0
    assert _rows(tmp_path / "family.json") == first
