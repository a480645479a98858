"""mrtanav.results.ship_run (tools/ship_run.py): a finished recipe run becomes a shipped policy and a run
record; the worlds card reads that record (stages end to end, numbers by hand)."""

import json

import pytest
import yaml

from mrtanav.results import ship_run, worlds

QUICK = "iteration,robot_steps,wall_time_s,episodes,success_rate,collision_pct,tai,scenario,seed,sim_hours\n"


def _stage_cfg(scenario, lr, lr_final, mix=()):
    return {"env": {"scenario": scenario, "num_envs": 8, "mix": [{"scenario": m, "num_envs": 4} for m in mix]},
            "ppo": {"lr": lr, "lr_schedule": "linear", "lr_final": lr_final}}


def _run(tmp_path, finished=True):
    run = tmp_path / "run"
    stages = [{"name": "a", "folder": "1-a", "steps": 200, "config": _stage_cfg("clutter-2", 2.5e-4, 2.5e-5)},
              {"name": "b", "folder": "2-b", "steps": 300,
               "config": _stage_cfg("clutter-2", 1e-4, 1e-5, mix=("movers-4",))}]
    rec = {"recipe": "toy", "seed": 3, "eval": {"every": 20, "scenario": "clutter-4", "sim_hours": 0.1},
           "stages": stages}
    run.mkdir(parents=True)
    (run / "recipe.yaml").write_text(yaml.safe_dump(rec))
    done = [{"stage": "a", "folder": "1-a", "iterations": 40, "robot_steps": 1000, "wall_time_s": 120.0},
            {"stage": "b", "folder": "2-b", "iterations": 20, "robot_steps": 600, "wall_time_s": 60.0}]
    (run / "stages.json").write_text(json.dumps({"stages": done if finished else done[:1]}))
    (run / "policy.safetensors").write_bytes(b"weights")
    quick = {"1-a": ["20,500,60,10,0.5,40,0.9,clutter-4,12345,0.1", "40,1000,120,12,0.6,30,0.95,clutter-4,12345,0.1"],
             "2-b": ["20,600,60,20,0.75,20,1.0,clutter-4,12345,0.1"]}
    for f, lines in quick.items():
        (run / f).mkdir()
        (run / f / "quick_eval.csv").write_text(QUICK + "\n".join(lines) + "\n")
        (run / f / "progress.csv").write_text("iteration,robot_steps\n1,25\n")
        (run / f / "config.yaml").write_text(f"name: toy/{f}\n")
    return run


def test_ship_copies_policy_config_and_record(tmp_path):
    tool = ship_run
    root = tmp_path / "repo"
    out = tool.ship(_run(tmp_path), "toy-policy", root=root)
    ship = root / "mrtanav" / "pretrained" / "toy-policy"
    assert (ship / "policy.safetensors").read_bytes() == b"weights"
    assert (ship / "config.yaml").read_text() == "name: toy/2-b\n"  # the last stage's config
    record = root / "docs" / "results" / "toy-policy" / "run"
    assert sorted(p.relative_to(record).as_posix() for p in record.rglob("*") if p.is_file()) == [
        "1-a/progress.csv", "1-a/quick_eval.csv", "2-b/progress.csv", "2-b/quick_eval.csv", "recipe.yaml",
        "shipped.json", "stages.json"]
    assert len(out) == 9 and json.loads((record / "shipped.json").read_text()) == {"stage": "2-b"}
    with pytest.raises(ValueError, match="--force"):
        tool.ship(_run(tmp_path / "again"), "toy-policy", root=root)
    tool.ship(tmp_path / "run", "toy-policy", force=True, root=root)
    (tmp_path / "run" / "1-a" / "policy.safetensors").write_bytes(b"stage one")
    tool.ship(tmp_path / "run", "toy-policy", force=True, root=root, stage="1-a")
    assert (ship / "policy.safetensors").read_bytes() == b"stage one"
    assert (ship / "config.yaml").read_text() == "name: toy/1-a\n"
    assert json.loads((record / "shipped.json").read_text()) == {"stage": "1-a"}
    with pytest.raises(ValueError, match="not a stage"):
        tool.plan(tmp_path / "run", "toy-policy", root=root, stage="3-c")
    assert tool.plan(tmp_path / "run", "toy-policy", root=root)[1] == "2-b"


def test_a_stage_without_quick_evaluations_ships_its_progress_only(tmp_path):
    """A DAgger stage (or a recipe with eval.every 0) writes no quick_eval.csv: nothing to copy, no refusal."""
    run = _run(tmp_path)
    (run / "1-a" / "quick_eval.csv").unlink()
    pairs, chosen = ship_run.plan(run, "toy-policy", root=tmp_path / "repo")
    copied = sorted(dst.relative_to(tmp_path / "repo" / "docs" / "results" / "toy-policy" / "run").as_posix()
                    for _, dst in pairs[2:])
    assert chosen == "2-b" and copied == ["1-a/progress.csv", "2-b/progress.csv", "2-b/quick_eval.csv", "recipe.yaml",
                                          "stages.json"]
    (run / "1-a" / "progress.csv").unlink()
    with pytest.raises(ValueError, match="progress.csv"):
        ship_run.plan(run, "toy-policy", root=tmp_path / "repo")


def test_ship_refuses_an_unfinished_run_and_a_bad_name(tmp_path):
    tool = ship_run
    run = _run(tmp_path, finished=False)
    with pytest.raises(ValueError, match="not finished"):
        tool.plan(run, "x", root=tmp_path / "repo")
    with pytest.raises(ValueError, match="plain folder name"):
        tool.plan(run, "../x", root=tmp_path / "repo")
    (run / "policy.safetensors").unlink()
    with pytest.raises(ValueError, match="no policy.safetensors"):
        tool.plan(run, "x", root=tmp_path / "repo")
    assert not (tmp_path / "repo").exists()


def test_worlds_card_reads_the_record_end_to_end(tmp_path):
    card = worlds
    run = _run(tmp_path)
    (run / "shipped.json").write_text('{"stage": "2-b"}')
    rec = card.recipe_block(run)
    assert "| 1 `a` | `clutter-2` (8) | 0.00025 -> 2.5e-05 | 40 | 1,000 | 2.0 min |" in rec
    assert "| 2 `b` | `clutter-2` (8), `movers-4` (4) | 0.0001 -> 1e-05 | 20 | 600 | 1.0 min |" in rec
    lines = card.training_block(run, every=40).splitlines()
    assert "The shipped weights are stage 2 `b`'s final ones" in lines[0] and "seed 12345," in lines[0]
    rows = [ln for ln in lines if ln.startswith("| 1 ") or ln.startswith("| 2 ")]
    # stage 1 at 40 (every 40; its last), stage 2's only row: robot-steps and wall time offset by stage 1's;
    # these quick_eval.csv files predate the solved column, so its cell says so
    na = "n/a: episodes not kept"
    assert rows == [f"| 1 `a` | 40 | 1,000 | 2.0 min | 12 | 60.0% | {na} | 30.0% | 0.950 |",
                    f"| 2 `b` | 20 | 1,600 | 3.0 min | 20 | 75.0% | {na} | 20.0% | 1.000 |"]
