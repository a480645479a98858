"""Ship a trained run as ``--policy pretrained`` and write its training record.

    python tools/ship_policy.py runs/mrta-2 [--stage1 runs/mrta-1 --stage1-iterations 470]
                                [--hours 2] [--seeds 0 1 2] [--envs 32]

1. copies the run's ``policy.safetensors`` and ``config.yaml`` into ``mrtanav/pretrained/``;
2. evaluates it (argmax) on every reported setting (``tools/eval_shipped.py``: ``paper-test``,
   ``paper-random-goals``, the held-out ``scale-2`` and ``stage2``) for ``--hours`` simulated hours
   per seed, into ``docs/results/eval-*``;
3. writes ``docs/results/``: the run's ``progress.csv`` and ``quick_eval.csv``, Fig. 4, the
   time-to-quality figure and ``summary.json``; then ``tools/results_tables.py --write`` renders the
   model card's and README's tables from them.
"""

from __future__ import annotations

import argparse
import csv
import json
import platform
import shutil
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
from eval_shipped import evaluate_shipped  # noqa: E402  (tools/, next to this script)

from mrtanav.eval import plots  # noqa: E402
from mrtanav.eval.run import PAPER_TABLE3  # noqa: E402
from mrtanav.pretrained import PRETRAINED_DIR  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
PAPER_LEVEL = {"tai": (">=", 0.926), "collision_pct": ("<=", 8.955)}
TARGETS = {"collision_pct": ("<=", 2.0), "category_b_pct": ("<=", 1.0), "timeout_pct": ("<=", 0.5),
           "tai": (">=", 0.99), "success_rate": (">=", 0.97), "episodes_per_2h": (">", 425.0)}


def meets(row: dict, rules: dict) -> bool:
    ok = True
    for k, (op, v) in rules.items():
        x = float(row[k])
        ok &= {"<=": x <= v, ">=": x >= v, ">": x > v}[op]
    return bool(ok)


def first_time(rows: list[dict], rules: dict) -> dict | None:
    for r in rows:
        if meets(r, rules):
            return {"iteration": int(r["iteration"]), "robot_steps": int(r["robot_steps"]),
                    "wall_time_s": float(r["wall_time_s"])}
    return None


def time_to_quality_figure(rows: list[dict], path: Path) -> None:
    t = np.array([float(r["wall_time_s"]) for r in rows]) / 60
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.5))
    for ax, (key, label, paper, target) in zip(axes, (
            ("tai", "TAI", 0.926, 0.99), ("collision_pct", "collisions % (quick eval)", 8.955, 2.0),
            ("success_rate", "success rate", None, 0.97))):
        ax.plot(t, [float(r[key]) for r in rows], marker=".", lw=1)
        if paper is not None:
            ax.axhline(paper, color="tab:red", ls="--", lw=1, label="paper (Table 3)")
        ax.axhline(target, color="tab:green", ls=":", lw=1.5, label="our target")
        ax.set_xlabel("training wall time [min]")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("--stage1", type=Path, default=None, help="the run that --init-from started from")
    p.add_argument("--stage1-iterations", type=int, default=None, help="its iterations used")
    p.add_argument("--hours", type=float, default=2.0)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--envs", type=int, default=32)
    args = p.parse_args()
    run = args.run
    RESULTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(run / "policy.safetensors", PRETRAINED_DIR / "policy.safetensors")
    shutil.copy(run / "config.yaml", PRETRAINED_DIR / "config.yaml")
    for name in ("progress.csv", "quick_eval.csv", "config.yaml"):
        if (run / name).exists():
            shutil.copy(run / name, RESULTS / name)
    plots.fig4_training_curve(run / "progress.csv", RESULTS / "fig4_training.png", labels=["fast"])
    qe: list[dict] = []
    offset = {"robot_steps": 0, "wall_time_s": 0.0, "iteration": 0}
    if args.stage1 is not None:
        s1 = [r for r in csv_rows(args.stage1 / "progress.csv")
              if args.stage1_iterations is None or int(r["iteration"]) <= args.stage1_iterations]
        offset = {"robot_steps": int(s1[-1]["robot_steps"]), "wall_time_s": float(s1[-1]["wall_time_s"]),
                  "iteration": int(s1[-1]["iteration"])}
        qe += [dict(r, stage="1") for r in csv_rows(args.stage1 / "quick_eval.csv")
               if int(r["iteration"]) <= offset["iteration"]]
        shutil.copy(args.stage1 / "progress.csv", RESULTS / "stage1-progress.csv")
        shutil.copy(args.stage1 / "quick_eval.csv", RESULTS / "stage1-quick_eval.csv")
        shutil.copy(args.stage1 / "config.yaml", RESULTS / "stage1-config.yaml")
        plots.fig4_training_curve([args.stage1 / "progress.csv", run / "progress.csv"], RESULTS / "fig4_training.png",
                                  labels=["stage 1 (r_o uncapped)", "stage 2 (fast.yaml)"])
    if (run / "quick_eval.csv").exists():
        for r in csv_rows(run / "quick_eval.csv"):
            qe.append(dict(r, stage="2" if args.stage1 else "1",
                           iteration=int(r["iteration"]) + offset["iteration"],
                           robot_steps=int(r["robot_steps"]) + offset["robot_steps"],
                           wall_time_s=float(r["wall_time_s"]) + offset["wall_time_s"]))
    if qe:
        time_to_quality_figure(qe, RESULTS / "time_to_quality.png")
        with open(RESULTS / "time_to_quality.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, list(qe[0]))
            w.writeheader()
            w.writerows(qe)
    evals = evaluate_shipped(args.hours, tuple(args.seeds), args.envs)  # docs/results/eval-*, table.md
    last = list(csv_rows(run / "progress.csv"))[-1]
    summary = {
        "run": str(run), "commit": subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                                  cwd=ROOT).stdout.strip(),
        "machine": f"{platform.machine()} {platform.processor()}, {torch.get_num_threads()} threads, "
                   f"torch {torch.__version__}",
        "training": {"iterations": int(last["iteration"]) + offset["iteration"],
                     "robot_steps": int(last["robot_steps"]) + offset["robot_steps"],
                     "wall_time_s": float(last["wall_time_s"]) + offset["wall_time_s"],
                     "stage1": offset if args.stage1 else None},
        "time_to_paper_level": first_time(qe, PAPER_LEVEL), "time_to_targets": first_time(qe, TARGETS),
        **evals, "targets": {k: f"{op} {v}" for k, (op, v) in TARGETS.items()},
    }
    (RESULTS / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    print(json.dumps(summary, indent=2, default=float))
    print("PAPER_TABLE3 rows:", list(PAPER_TABLE3))


def csv_rows(path: Path):
    with open(path, newline="") as fh:
        yield from csv.DictReader(fh)


if __name__ == "__main__":
    main()
