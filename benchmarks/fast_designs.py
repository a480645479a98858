"""The designs tried for the fast any-N network (issue 35), from their training runs (prints JSON).

    python benchmarks/fast_designs.py runs/fast/n2-s0 runs/fast/wide-s0 ... [--budget 245760] [--out FILE]

Each run folder is a ``mrtanav train`` run with quick evaluations (``quick_eval.csv``, validation
setting ``paper-random-goals``, seed 12345). For each: the network's MFLOP per sample (forward and
backward of both halves at N = 2), the run's own training robot-steps/s (robot-steps over training
wall time, quick evaluations excluded; one thread, on whatever load the machine had: the
interleaved figures are in ``results-train_fast.json``), the quick evaluation at the fixed budget
(the last one at or before ``--budget`` robot-steps), and the training minutes to the paper's
level and to all our targets (``mrtanav.sweep.spec``: the rules the seed sweeps use).
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import yaml

from mrtanav.policies.io import load_policy
from mrtanav.sweep.report import first_met
from mrtanav.sweep.spec import OUR_TARGETS, PAPER_LEVEL
from mrtanav.utils.files import write_json

QUALITY = ("success_rate", "collision_pct", "category_b_pct", "timeout_pct", "tai", "episodes")


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return [{k: (float(v) if k not in ("scenario",) else v) for k, v in r.items()} for r in csv.DictReader(fh)]


def design(run: Path, budget: int) -> dict:
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    net = load_policy(run / "policy.safetensors").net
    progress, quick = _rows(run / "progress.csv"), _rows(run / "quick_eval.csv")
    last = progress[-1]
    at = [r for r in quick if r["robot_steps"] <= budget]
    row = at[-1] if at else None
    paper, targets = first_met(quick, PAPER_LEVEL), first_met(quick, OUR_TARGETS)
    ppo, fn = cfg["ppo"], cfg.get("fast_network") or {}
    label = (f"{fn['sectors']} sectors x {fn['frames']} frames, widths {fn['laser_width']}/{fn['width']}/{fn['hidden']}"
             f"; {ppo['epochs']} epochs x {ppo['minibatch_size']}{', value norm' if ppo['value_norm'] else ''}")
    return {
        "run": run.name, "design": label, "seed": cfg["run"]["seed"], "network": cfg.get("fast_network"),
        "ppo": {k: ppo[k] for k in ("epochs", "minibatch_size", "value_norm", "rollout_steps")},
        "num_envs": cfg["env"]["num_envs"],
        "mflop_per_sample": round(net.flops_per_sample() / 1e6, 3),
        "train_robot_steps_per_s": round(last["robot_steps"] / last["wall_time_s"]),
        "budget_robot_steps": budget,
        "at_budget": None if row is None else {"robot_steps": int(row["robot_steps"]),
                                               **{k: row[k] for k in QUALITY}},
        "min_to_paper_level": None if paper is None else round(paper["wall_time_s"] / 60, 2),
        "min_to_targets": None if targets is None else round(targets["wall_time_s"] / 60, 2),
        "validation": f"{quick[0]['scenario']} seed {int(quick[0]['seed'])}, {quick[0]['sim_hours']} sim h",
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--budget", type=int, default=245_760, help="robot-steps of the fixed budget")
    p.add_argument("--out")
    args = p.parse_args()
    report = {"benchmark": "fast_designs", "paper_level": {k: list(v) for k, v in PAPER_LEVEL.items()},
              "targets": {k: list(v) for k, v in OUR_TARGETS.items()},
              "designs": [design(r, args.budget) for r in args.runs if (r / "policy.safetensors").exists()]}
    print(json.dumps(report, indent=2))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
