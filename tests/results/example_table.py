"""An example results table in one file: the shipped policy's test-seed evaluations on paper-test,
one row per seed, as a block of a document. It reads typed records, judges a target and renders
through the one formatter and splicer; nothing else is edited for it."""

from __future__ import annotations

from pathlib import Path

from mrtanav.results.markdown import pct, rate, splice, table
from mrtanav.results.paths import RESULTS
from mrtanav.results.records import EvalResult
from mrtanav.results.targets import Target, verdict

TOOL, BLOCK = "tests/results/example_table.py", "example-seeds"
COLLISIONS = Target("collision_pct", "<=", 8.955)  # no more collisions than the paper's own policy


def seed_rows(results: Path = RESULTS) -> list[EvalResult]:
    """Every committed ``eval-paper-test-seed*/results.json``, in seed order."""
    return [EvalResult.load(p) for p in sorted(results.glob("eval-paper-test-seed*/results.json"))]


def render(rows: list[EvalResult]) -> str:
    body = [[r["seed"], r["episodes"], pct(r["success_rate"]), rate(r["collision_pct"]),
             verdict(COLLISIONS.meets(r["collision_pct"]))] for r in rows]
    return "\n".join(table(["seed", "episodes", "success", "collisions", "vs the paper"], "rrrrl", body))


def spliced(text: str, rows: list[EvalResult], where: str = "document") -> str:
    return splice(text, BLOCK, render(rows), TOOL, where)
