"""Evaluate the shipped policy on every setting its model card reports, into ``docs/results``.

    python tools/eval_shipped.py [--hours 2] [--seeds 0 1 2] [--envs 32]

Each setting is ``mrtanav eval --policy pretrained --scenario S --seed K`` (test seeds), written to
``docs/results/eval-S-seedK/``; ``summary.json`` gets the per-setting aggregates next to its training
record, and ``table.md`` the tables. What the settings are (``docs/splits.md``):

* ``paper-test``: the paper's protocol. It steered this policy's development (quick evaluations,
  the stopping point, the corner-goal fix), so these are development numbers, not held out.
* ``paper-random-goals``: stage 1's training distribution, on fresh seeds.
* ``scale-2`` (random starts and goals) and ``stage2`` (four static cylinders): held out, never
  trained on and never used to choose anything for this policy.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
from pathlib import Path

import numpy as np

from mrtanav.eval.run import evaluate, markdown_table
from mrtanav.eval.splits import split_label
from mrtanav.utils.files import write_json, write_text

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
SETTINGS = {"paper_test": "paper-test", "random_goals": "paper-random-goals", "scale_2": "scale-2",
            "stage2": "stage2"}
KEYS = ("success_rate", "solved_rate", "collision_pct", "category_a_pct", "category_b_pct", "category_c_pct",
        "timeout_pct", "episodes_per_2h", "tai", "extra_time_s", "extra_distance_m", "average_speed_ratio",
        "makespan_s")


def aggregate(runs: list[dict]) -> dict:
    """Means over seeds and the per-seed values of every key, the episode and time totals, and the
    split label (the same for every seed of a setting)."""
    out = {"scenario": runs[0]["scenario"], "split": runs[0]["split"], "split_label": split_label(runs[0]["split"]),
           "seeds": [r["seed"] for r in runs], "episodes": sum(r["episodes"] for r in runs),
           "sim_seconds": sum(r["sim_seconds"] for r in runs)}
    for k in KEYS:
        vals = [r[k] for r in runs if r.get(k) is not None]
        out[k] = float(np.mean(vals)) if vals else None
        out[f"{k}_per_seed"] = vals
    return out


def evaluate_shipped(hours: float = 2.0, seeds: tuple[int, ...] = (0, 1, 2), envs: int = 32,
                     policy: str = "pretrained") -> dict[str, dict]:
    """Every setting x seed into ``docs/results/eval-*``; the aggregates per setting."""
    out: dict[str, dict] = {}
    evals: dict[str, list[dict]] = {}
    for key, scen in SETTINGS.items():
        runs = []
        for s in seeds:
            folder = RESULTS / f"eval-{scen}-seed{s}"
            runs.append(evaluate(policy, scen, hours, folder, num_envs=envs, seed=s, overwrite=True))
            (folder / "trajectories.npz").unlink()  # keep the repository small: results, episode log, figures
            if s != seeds[0]:
                shutil.rmtree(folder / "figures")
                (folder / "report.html").unlink()
            print(scen, s, {k: runs[-1][k] for k in ("episodes", "success_rate", "collision_pct", "tai")}, flush=True)
        evals[scen], out[key] = runs, aggregate(runs)
    write_text(RESULTS / "table.md", tables_md(evals, out))
    return out


def tables_md(evals: dict[str, list[dict]], aggregates: dict[str, dict]) -> str:
    """``table.md``: per setting, one row per seed (``evals``: scenario -> results.json contents)."""
    return "\n\n".join(f"## {scen} ({aggregates[key]['split_label']})\n\n"
                       + markdown_table(evals[scen], with_paper=key == "paper_test")
                       for key, scen in SETTINGS.items()) + "\n"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hours", type=float, default=2.0)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--envs", type=int, default=32)
    args = p.parse_args()
    evals = evaluate_shipped(args.hours, tuple(args.seeds), args.envs)
    path = RESULTS / "summary.json"
    summary = json.loads(path.read_text()) if path.is_file() else {}
    summary.update(evals)
    summary["evaluation_commit"] = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                                  cwd=ROOT).stdout.strip()
    write_json(path, summary)


if __name__ == "__main__":
    main()
