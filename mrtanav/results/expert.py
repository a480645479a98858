"""The generated block of the privileged planner's results (``tools/expert_card.py``): issue 33's
targets met or missed per row, and the failure modes of the rows that miss.

Sources: the comparisons ``make expert-tables`` writes, ``docs/results/expert/scale/`` (the any-N
rows) and ``docs/results/expert/worlds/`` (the complex worlds, plain and ``-realistic``): ``expert``
beside ``hungarian-orca`` (the makespan reference) and ``fan-hungarian``, 2 simulated h x test seeds
0-2, pooled. While a comparison runs its finished rows are read (``summary.json`` of each).
"""

from __future__ import annotations

import math
from pathlib import Path

from mrtanav.results.markdown import pct, rate, splice, table
from mrtanav.results.paths import RESULTS
from mrtanav.results.records import FamilyTable
from mrtanav.results.targets import EXPERT_TARGETS, SCALE_ROWS, WORLD_ROWS, verdict

TOOL = "tools/expert_card.py"
HERE = RESULTS / "expert"
README = HERE / "README.md"
METHOD, REFERENCE = "expert", "hungarian-orca"
Rows = dict[tuple[str, str], dict]


def load_rows(here: Path = HERE) -> tuple[Rows, list[str]]:
    """(scenario, method) -> pooled row of both comparisons (with ``makespan_vs_hungarian-orca`` and
    ``category_ab_pct``), and the rows finished."""
    rows: Rows = {}
    done: list[str] = []
    for sub, scenarios in (("scale", SCALE_ROWS), ("worlds", WORLD_ROWS)):
        fam = FamilyTable.load_partial(here / sub / "family.json", scenarios, reference=REFERENCE)
        if fam is None:
            continue
        for r in fam["rows"]:
            d = dict(r.data)
            d["category_ab_pct"] = float(d["category_a_pct"]) + float(d["category_b_pct"])
            rows[(d["scenario"], d["method"])] = d
        done += [s for s in scenarios if s in fam["done"]]
    return rows, done


def checks(rows: Rows, method: str = METHOD) -> list[dict]:
    """Every target of the issue as ``{row, target, value, bound, ok}`` (ok None: not run yet)."""
    out = []
    for scen, targets in EXPERT_TARGETS.items():
        r = rows.get((scen, method))
        for t in targets:
            v = None if r is None else r.get(t.metric)
            v = None if v is None or not math.isfinite(float(v)) else float(v)
            out.append({"row": scen, "target": t.metric, "value": v, "bound": t.bound(),
                        "ok": None if r is None else t.meets(v)})
    return out


def _failure(r: dict) -> str:
    """What the unsolved episodes of a row ended in."""
    parts = [f"time-outs {rate(r['timeout_pct'])}"]
    for k, name in (("category_a_pct", "A"), ("category_b_pct", "B"), ("category_c_pct", "C")):
        if float(r[k]) > 0:
            parts.append(f"collisions {name} {rate(r[k])}")
    return ", ".join(parts)


def targets_block(here: Path = HERE) -> str:
    rows, done = load_rows(here)
    if not done:
        return "Pending: `make expert-tables` has not finished a row yet, so no target is judged here."
    cs = checks(rows)
    by_row: dict[str, list[dict]] = {}
    for c in cs:
        by_row.setdefault(c["row"], []).append(c)
    cells = []
    for scen, cc in by_row.items():
        r, ref = rows.get((scen, METHOD)), rows.get((scen, REFERENCE))
        if r is None:  # listed as not run yet above the table
            continue
        solved, crash, span = cc
        crash_v = "-" if crash["value"] is None else rate(crash["value"])
        span_v = "-" if span["value"] is None else f"{span['value']:.2f}x"
        missed = [c for c in cc if c["ok"] is False]
        cells.append([f"`{scen}`", f"{pct(r['solved_rate'], r.get('solved_rate_ci95'))} ({solved['bound']})",
                      "-" if ref is None else pct(ref["solved_rate"]), f"{crash_v} ({crash['bound']})",
                      f"{span_v} ({span['bound']})", verdict(not missed),
                      _failure(r) if float(r["solved_rate"]) < 1 else "-"])
    n_ok, n_run = sum(c["ok"] is True for c in cs), sum(c["ok"] is not None for c in cs)
    todo = [s for s in EXPERT_TARGETS if s not in done]
    head = (f"`{METHOD}` against issue 33's targets, 2 simulated h x test seeds 0-2 pooled per row: {n_ok} of "
            f"{n_run} checks met on the {len(done)} rows finished")
    head += f" (not run yet: {', '.join(todo)})." if todo else "."
    return "\n".join([head, "", *table(
        ["row", "solved [95% CI] (target)", f"`{REFERENCE}` solved", "collisions (target)",
         f"makespan vs `{REFERENCE}` (target)", "targets", "unsolved episodes ended in"], "lrrrrll", cells), "",
        "Collisions: categories A and B (static geometry, parked robots) in the empty arenas and static "
        "worlds; every collision in the rows with movers (`movers-*`, `dynamic`). Makespan: the mean latest "
        "arrival over each method's own successful episodes (docs/metrics.md), so where the reference solves "
        "few episodes its makespan is that of the easier ones."])


def documents() -> dict[Path, str]:
    return {README: splice(README.read_text(encoding="utf-8"), "expert", targets_block(), TOOL, README)}
