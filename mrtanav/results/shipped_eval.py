"""The shipped policy on every setting its model card reports (``tools/eval_shipped.py``).

Each setting is ``mrtanav eval --policy pretrained --scenario S --seed K`` (test seeds), written to
``docs/results/eval-S-seedK/``; ``summary.json`` gets the per-setting aggregates next to its
training record, and ``table.md`` the tables. What the settings are: ``docs/splits.md``.
"""

from __future__ import annotations

import shutil

import numpy as np

from mrtanav.eval.run import evaluate, markdown_table
from mrtanav.eval.splits import split_label
from mrtanav.results.paths import RESULTS
from mrtanav.utils.files import write_text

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
