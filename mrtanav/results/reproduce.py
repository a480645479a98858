"""Does a plain ``mrtanav eval`` reproduce a row of the scale benchmark? (``tools/reproduce_row.py``)

The eval's values of the any-n-v1 card's columns (success, collisions, TAI, makespan) are compared
with the row's pooled 95% CIs: the check. One seed's point estimate is expected inside the pooled
three-seed interval, not guaranteed: the spread between seeds is part of that interval. Extra time
and distance are compared too, reported but not checked (they are not in the card's row); every
metric is compared with the comparison's own run of that seed (``per_seed``): a plain eval should
give exactly the same numbers.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mrtanav.results.paths import RESULTS, ROOT
from mrtanav.results.records import ComparisonSummary, PooledRow

SCALE = RESULTS / "scale"
METRICS = ("success_rate", "collision_pct", "tai", "makespan_s")  # the card's columns: the check
EXTRA = ("extra_time_s", "extra_distance_m")  # compared and reported, not checked


def card_row(policy: str, scenario: str, scale: Path = SCALE) -> tuple[PooledRow, ComparisonSummary]:
    """P's pooled row on ``scenario`` and the summary; ValueError naming what is missing."""
    path = scale / scenario / "summary.json"
    shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
    if not path.is_file():
        raise ValueError(f"{shown} not found: run `make scale REFRESH=1` first")
    summary = ComparisonSummary.load(path)
    row = summary.method(policy)
    if row is None:
        names = ", ".join(r["method"] for r in summary["methods"])
        raise ValueError(f"no row for {policy!r} in {shown} (methods: {names})")
    return row, summary


def compare(result: dict, row: dict, keys: tuple[str, ...] = METRICS) -> dict[str, dict]:
    """Per metric: the eval's value, the row's pooled value and 95% CI, and whether it lies inside."""
    out = {}
    for k in keys:
        lo, hi = row[f"{k}_ci95"]
        v = result[k]
        out[k] = {"eval": v, "card": row[k], "card_ci95": [lo, hi], "inside": bool(lo <= v <= hi)}
    return out


def record(policy: str, scenario: str, seed: int, result: dict, row: PooledRow, summary: ComparisonSummary
           ) -> dict[str, Any]:
    """What the check keeps (``docs/results/scale/reproduce-<S>-seed<K>.json``)."""
    checks = compare(result, row)
    own = next((r for r in summary["per_seed"].get(policy, []) if r.get("seed") == seed), None)
    keys = METRICS + EXTRA + ("episodes",)
    return {"command": f"mrtanav eval --policy {policy} --scenario {scenario} "
                       f"--sim-hours {summary['sim_hours_per_seed']:g} --seed {seed}",
            "policy": policy, "scenario": scenario, "seed": seed,
            "episodes": result["episodes"], "card_seeds": summary["seeds"], "metrics": checks,
            "all_inside": all(c["inside"] for c in checks.values()),
            "not_checked": compare(result, row, EXTRA),
            "same_as_comparison_run": None if own is None else all(result[k] == own[k] for k in keys)}
