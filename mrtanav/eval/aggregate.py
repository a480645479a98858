"""Pooling evaluations: over seeds (one method on one scenario), over methods (one scenario's
table) and over scenarios (a family's rows, with the team size and the makespan ratio).

The pooled row of a method holds the metrics of every seed's episodes together (95% bootstrap
CIs over goal sequences) and the spread of each metric over the seeds (``<metric>_seed_std``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mrtanav.env.config import ScenarioConfig
from mrtanav.eval.log import EpisodeLog, concat_logs
from mrtanav.eval.metrics import METRICS, compute_metrics
from mrtanav.eval.settings import EvalSettings


@dataclass
class ScenarioTable:
    """One scenario's comparison: the pooled row, pooled episode log and per-seed rows of each method."""

    scenario: ScenarioConfig
    rows: list[dict]
    logs: dict[str, EpisodeLog]
    per_seed: dict[str, list[dict]]


def pool_seeds(spec: str, scen: ScenarioConfig, runs: Sequence[dict], logs: Sequence[EpisodeLog],
               settings: EvalSettings) -> tuple[dict, EpisodeLog]:
    """The pooled row of ``spec`` on ``scen`` from its per-seed rows and logs, and the pooled log."""
    pool = concat_logs(list(logs))
    metrics = compute_metrics(pool, scen.robot.v_max, runs[0]["n_goals_input"], seed=0,
                              goal_radius=scen.task.goal_radius)
    spread = {f"{k}_seed_std": float(np.std([r[k] for r in runs])) for k in METRICS if k != "tai"}
    row = {"method": spec, "description": runs[0]["description"], "scenario": scen.name,
           "seeds": list(settings.seeds), "sim_hours_per_seed": settings.sim_hours, "episodes": pool.n_episodes,
           "n_goals_input": runs[0]["n_goals_input"], "split": runs[0]["split"], **metrics, **spread}
    return row, pool


def pool_scenario(methods: Sequence[str], scen: ScenarioConfig, evaluated: Sequence[tuple[dict, EpisodeLog]],
                  settings: EvalSettings) -> ScenarioTable:
    """Every method's pooled row; ``evaluated`` holds (row, log) for each method and each seed, in
    that order (methods outer, seeds inner)."""
    n = len(settings.seeds)
    table = ScenarioTable(scen, [], {}, {})
    for i, spec in enumerate(methods):
        mine = evaluated[i * n:(i + 1) * n]
        runs = [r for r, _ in mine]
        row, pool = pool_seeds(spec, scen, runs, [lg for _, lg in mine], settings)
        table.rows.append(row)
        table.logs[spec] = pool
        table.per_seed[spec] = runs
    return table


def add_family_columns(rows: list[dict], reference: str, n_robots: dict[str, int]) -> list[dict]:
    """``rows`` (of several scenarios) with, in place, ``N`` (the team size, ``n_robots`` by scenario
    name) and ``makespan_vs_<reference>``: the makespan over the reference method's on that scenario."""
    for r in rows:
        r["N"] = n_robots[r["scenario"]]
        ref = next((x for x in rows if x["scenario"] == r["scenario"] and x["method"] == reference), None)
        r[f"makespan_vs_{reference}"] = (r["makespan_s"] / ref["makespan_s"]) if ref and ref["makespan_s"] > 0 \
            else float("nan")
    return rows
