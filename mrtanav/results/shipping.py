"""Ship a trained run as ``--policy pretrained`` and write its training record (``tools/ship_policy.py``).

1. copies the run's ``policy.safetensors`` and ``config.yaml`` into ``mrtanav/pretrained/``;
2. evaluates it (argmax) on every reported setting (:mod:`mrtanav.results.shipped_eval`);
3. writes ``docs/results/``: the run's ``progress.csv`` and ``quick_eval.csv``, Fig. 4, the
   time-to-quality figure and ``summary.json`` (its ``time_to_paper_level`` and ``time_to_targets``:
   the first quick evaluation at :data:`~mrtanav.results.targets.PAPER_LEVEL` and at
   :data:`~mrtanav.results.targets.ACCEPTANCE_TARGETS`).

:func:`retime` recomputes those two from the committed ``docs/results/time_to_quality.csv``
without training or evaluating anything (after a change of a definition).
"""

from __future__ import annotations

import csv
import json
import platform
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mrtanav.eval import plots
from mrtanav.pretrained import PRETRAINED_DIR
from mrtanav.results.paths import RESULTS, ROOT
from mrtanav.results.records import read_json
from mrtanav.results.shipped_eval import evaluate_shipped
from mrtanav.results.targets import ACCEPTANCE_TARGETS, PAPER_LEVEL, Targets, first_met
from mrtanav.utils.files import write_json, write_text


def csv_rows(path: Path) -> Iterator[dict[str, str]]:
    with open(path, newline="") as fh:
        yield from csv.DictReader(fh)


def first_time(rows: list[dict], targets: Targets) -> dict | None:
    """Iteration, robot-steps and wall time of the first row meeting every target."""
    r = first_met(rows, targets)
    return None if r is None else {"iteration": int(r["iteration"]), "robot_steps": int(r["robot_steps"]),
                                   "wall_time_s": float(r["wall_time_s"])}


def _level(targets: Targets, metric: str) -> float | None:
    return next((t.value for t in targets if t.metric == metric), None)


def time_to_quality_figure(rows: list[dict], path: Path) -> None:
    """TAI, collisions and success of the quick evaluations against training wall time, with the
    paper's level and our targets."""
    t = np.array([float(r["wall_time_s"]) for r in rows]) / 60
    fig, axes = plots.plt.subplots(1, 3, figsize=(13, 3.5))
    for ax, (key, label) in zip(axes, (("tai", "TAI"), ("collision_pct", "collisions % (quick eval)"),
                                       ("success_rate", "success rate"))):
        paper, target = _level(PAPER_LEVEL, key), _level(ACCEPTANCE_TARGETS, key)
        ax.plot(t, [float(r[key]) for r in rows], marker=".", lw=1)
        if paper is not None:
            ax.axhline(paper, color="tab:red", ls="--", lw=1, label="paper (Table 3)")
        ax.axhline(target, color="tab:green", ls=":", lw=1.5, label="our target")
        ax.set_xlabel("training wall time [min]")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    plots.save_figure(fig, path)


def _stage1(stage1: Path, iterations: int | None) -> tuple[dict[str, Any], list[dict]]:
    """Stage 1's final counters (the offsets of stage 2) and its quick evaluations; its files copied."""
    s1 = [r for r in csv_rows(stage1 / "progress.csv") if iterations is None or int(r["iteration"]) <= iterations]
    offset = {"robot_steps": int(s1[-1]["robot_steps"]), "wall_time_s": float(s1[-1]["wall_time_s"]),
              "iteration": int(s1[-1]["iteration"])}
    qe = [dict(r, stage="1") for r in csv_rows(stage1 / "quick_eval.csv") if int(r["iteration"]) <= offset["iteration"]]
    for name in ("progress.csv", "quick_eval.csv", "config.yaml"):
        shutil.copy(stage1 / name, RESULTS / f"stage1-{name}")
    return offset, qe


def _quick_evals(run: Path, stage1: Path | None, stage1_iterations: int | None) -> tuple[dict, list[dict]]:
    offset: dict[str, Any] = {"robot_steps": 0, "wall_time_s": 0.0, "iteration": 0}
    qe: list[dict] = []
    if stage1 is not None:
        offset, qe = _stage1(stage1, stage1_iterations)
        plots.fig4_training_curve([stage1 / "progress.csv", run / "progress.csv"], RESULTS / "fig4_training.png",
                                  labels=["stage 1 (r_o uncapped)", "stage 2 (fast.yaml)"])
    if (run / "quick_eval.csv").exists():
        for r in csv_rows(run / "quick_eval.csv"):
            qe.append(dict(r, stage="2" if stage1 else "1", iteration=int(r["iteration"]) + offset["iteration"],
                           robot_steps=int(r["robot_steps"]) + offset["robot_steps"],
                           wall_time_s=float(r["wall_time_s"]) + offset["wall_time_s"]))
    return offset, qe


def ship(run: Path, stage1: Path | None = None, stage1_iterations: int | None = None, hours: float = 2.0,
         seeds: tuple[int, ...] = (0, 1, 2), envs: int = 32) -> dict:
    """Steps 1-3 of the module doc; returns ``summary.json``'s content."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(run / "policy.safetensors", PRETRAINED_DIR / "policy.safetensors")
    shutil.copy(run / "config.yaml", PRETRAINED_DIR / "config.yaml")
    for name in ("progress.csv", "quick_eval.csv", "config.yaml"):
        if (run / name).exists():
            shutil.copy(run / name, RESULTS / name)
    plots.fig4_training_curve(run / "progress.csv", RESULTS / "fig4_training.png", labels=["fast"])
    offset, qe = _quick_evals(run, stage1, stage1_iterations)
    if qe:
        time_to_quality_figure(qe, RESULTS / "time_to_quality.png")
        with open(RESULTS / "time_to_quality.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, list(qe[0]))
            w.writeheader()
            w.writerows(qe)
    evals = evaluate_shipped(hours, tuple(seeds), envs)  # docs/results/eval-*, table.md
    last = list(csv_rows(run / "progress.csv"))[-1]
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=ROOT).stdout.strip()
    summary = {
        "run": str(run), "commit": commit,
        "machine": f"{platform.machine()} {platform.processor()}, {torch.get_num_threads()} threads, "
                   f"torch {torch.__version__}",
        "training": {"iterations": int(last["iteration"]) + offset["iteration"],
                     "robot_steps": int(last["robot_steps"]) + offset["robot_steps"],
                     "wall_time_s": float(last["wall_time_s"]) + offset["wall_time_s"],
                     "stage1": offset if stage1 else None},
        "time_to_paper_level": first_time(qe, PAPER_LEVEL), "time_to_targets": first_time(qe, ACCEPTANCE_TARGETS),
        **evals, "targets": {t.metric: f"{t.op} {t.value}" for t in ACCEPTANCE_TARGETS},
    }
    write_text(RESULTS / "summary.json", json.dumps(summary, indent=2, default=float))
    return summary


def retime(results: Path = RESULTS) -> dict:
    """``summary.json`` with ``time_to_paper_level`` and ``time_to_targets`` recomputed from
    ``time_to_quality.csv`` (the quick evaluations of the shipped run, stages end to end) and the
    current definitions; returns the new content (the caller writes it)."""
    summary = read_json(results / "summary.json")
    qe = list(csv_rows(results / "time_to_quality.csv"))
    return {**summary, "time_to_paper_level": first_time(qe, PAPER_LEVEL),
            "time_to_targets": first_time(qe, ACCEPTANCE_TARGETS),
            "targets": {t.metric: f"{t.op} {t.value}" for t in ACCEPTANCE_TARGETS}}


def write_summary(summary: dict, results: Path = RESULTS) -> None:
    write_json(results / "summary.json", summary)
