"""``mrtanav train CONFIG --out DIR [--steps N] [--seed S] [--device ...] [--resume] [--quiet]``."""

import csv

import pytest
import yaml

from mrtanav.cli import main

TINY = {"env": {"scenario": "paper", "num_envs": 2},
        "ppo": {"rollout_steps": 8, "epochs": 1, "minibatch_size": 16},
        "run": {"total_steps": 64, "checkpoint_every": 1}}


def test_train_and_resume_from_the_cli(tmp_path, capsys):
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    out = tmp_path / "run"
    assert main(["train", str(cfg), "--out", str(out), "--quiet", "--seed", "4"]) == 0
    for name in ("checkpoint.safetensors", "policy.safetensors", "progress.csv", "config.yaml"):
        assert (out / name).is_file(), name
    assert any((out / "tb").glob("events.out.tfevents.*"))
    assert yaml.safe_load((out / "config.yaml").read_text())["run"]["seed"] == 4
    assert main(["train", str(cfg), "--out", str(out), "--quiet", "--seed", "4", "--steps", "128", "--resume"]) == 0
    rows = list(csv.DictReader(open(out / "progress.csv")))
    assert [int(r["iteration"]) for r in rows] == [1, 2, 3, 4]
    assert int(rows[-1]["robot_steps"]) == 128
    assert "trained 4 iterations" in capsys.readouterr().out


def test_cli_errors_are_clear(tmp_path, capsys):
    assert main(["train", "nonexistent-config", "--out", str(tmp_path / "x"), "--quiet"]) == 2
    assert "neither a file nor a bundled name" in capsys.readouterr().err
    assert main(["train", "fast", "--out", str(tmp_path / "y"), "--resume", "--quiet"]) == 2
    assert "no checkpoint at" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # argparse refuses it before anything runs
        main(["train", "fast", "--out", str(tmp_path / "z"), "--steps", "0"])
    assert exc.value.code == 2
    assert "--steps must be >= 1" in capsys.readouterr().err
    assert not (tmp_path / "z").exists()
