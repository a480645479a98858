"""``compare --add``: new methods' rows added to a finished comparison, the other methods' rows kept.

A comparison's ``summary.json`` keeps every method's pooled row and per-seed rows. With
``settings.add`` a scenario's comparison evaluates only the methods given and writes its tables
with the rows it keeps of the others, read from the ``summary.json`` already in its folder: the
same scenario, seeds, simulated hours and worlds, or the comparison is refused (naming what
differs). A method both kept and given is evaluated again and its row replaced. The figures
that need episode logs (Fig. 6 per method, Fig. 7) are drawn for the methods evaluated now (the
kept methods' earlier Fig. 6 files stay); Fig. 5 and the time-out figure are drawn from every row.
A family's ``family.json`` keeps its notes on methods that could not run a scenario.

This is what adds a new policy to a published table (``docs/results/scale``) without evaluating
every baseline again.
"""

from __future__ import annotations

import json
from pathlib import Path

from mrtanav.eval.aggregate import ScenarioTable
from mrtanav.eval.settings import EvalSettings


def _summary(sub: Path) -> dict | None:
    try:
        s = json.loads((sub / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return s if isinstance(s, dict) and isinstance(s.get("methods"), list) else None


def kept_rows(sub: Path, scenario: str, settings: EvalSettings) -> tuple[list[dict], dict[str, list[dict]]]:
    """The pooled rows and per-seed rows of the comparison in ``sub``; ValueError (one line) when
    there is none or it was made with another protocol."""
    s = _summary(sub)
    if s is None:
        raise ValueError(f"--add: no comparison in {sub} to add to (no readable summary.json); run it first without "
                         "--add")
    want = {"scenario": scenario, "seeds": list(settings.seeds), "sim_hours_per_seed": settings.sim_hours,
            "num_envs": settings.num_envs}
    differ = [f"{k} {s.get(k)!r} (now {v!r})" for k, v in want.items() if s.get(k) != v]
    if differ:
        raise ValueError(f"--add: the comparison in {sub} was made with another protocol: {', '.join(differ)}")
    return [r for r in s["methods"] if isinstance(r, dict)], dict(s.get("per_seed") or {})


def finished(sub: Path, methods: list[str], scenario: str, settings: EvalSettings) -> list[dict] | None:
    """Every row of ``sub``'s comparison when it already holds each of ``methods`` with this
    protocol (a stopped ``--add`` run resumed), else None."""
    try:
        rows, _ = kept_rows(sub, scenario, settings)
    except ValueError:
        return None
    return rows if set(methods) <= {r.get("method") for r in rows} else None


def merge(kept: tuple[list[dict], dict[str, list[dict]]], table: ScenarioTable) -> ScenarioTable:
    """``table`` (the methods evaluated now) with the kept methods' rows before them."""
    rows, per_seed = kept
    new = {r["method"] for r in table.rows}
    return ScenarioTable(table.scenario, [r for r in rows if r.get("method") not in new] + table.rows, table.logs,
                         {**{k: v for k, v in per_seed.items() if k not in new}, **table.per_seed})


def kept_skipped(out: Path, rows: list[dict]) -> dict[str, dict[str, str | None]]:
    """The notes of ``out/family.json`` on methods that could not run a scenario, less those that
    now have a row there."""
    try:
        old = json.loads((out / "family.json").read_text(encoding="utf-8")).get("skipped") or {}
    except (OSError, ValueError, AttributeError):
        return {}
    have = {(r.get("scenario"), r.get("method")) for r in rows}
    return {s: {m: why for m, why in d.items() if (s, m) not in have} for s, d in old.items() if isinstance(d, dict)}
