"""A staged training run's quick evaluations, stages end to end (``quick_eval.csv`` of each stage)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import yaml


def quick_curve(trial_dir: Path) -> list[dict[str, float]]:
    """Every quick evaluation of a trial, stages end to end (robot-steps and wall time offset by
    the earlier stages' final counters, from the trial's ``stages.json`` or checkpoints; ``stage``:
    the stage's index from 0)."""
    rec = yaml.safe_load((trial_dir / "recipe.yaml").read_text(encoding="utf-8"))
    rows, steps0, wall0 = [], 0.0, 0.0
    done = {}
    if (trial_dir / "stages.json").is_file():
        done = {s["folder"]: s for s in json.loads((trial_dir / "stages.json").read_text())["stages"]}
    for k, st in enumerate(rec["stages"]):
        path = trial_dir / st["folder"] / "quick_eval.csv"
        if path.is_file():
            with open(path, newline="") as fh:
                for r in csv.DictReader(fh):
                    row = {k: float(v) for k, v in r.items() if k not in ("scenario",) and v not in ("", None)}
                    row["robot_steps"] += steps0
                    row["wall_time_s"] += wall0
                    row["stage"] = float(k)
                    rows.append(row)
        if st["folder"] not in done:
            break
        steps0 += done[st["folder"]]["robot_steps"]
        wall0 += done[st["folder"]]["wall_time_s"]
    return rows
