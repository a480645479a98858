"""Two ``episodes.csv`` files compared column by column (``tools/compare_episodes.py``)."""

from __future__ import annotations

import csv


def compare(old: str, new: str) -> dict:
    """Row counts, the shared columns that differ, and the columns only one file has (not compared)."""
    with open(old, newline="") as fh:
        a = list(csv.DictReader(fh))
    with open(new, newline="") as fh:
        b = list(csv.DictReader(fh))
    ka, kb = list(a[0]) if a else [], list(b[0]) if b else []
    shared = [k for k in ka if k in kb]
    differing = [k for k in shared if len(a) != len(b) or any(x[k] != y[k] for x, y in zip(a, b))]
    return {"rows": [len(a), len(b)], "shared_columns": len(shared), "differing": differing,
            "only_old": [k for k in ka if k not in kb], "only_new": [k for k in kb if k not in ka]}


def identical(result: dict) -> bool:
    """No shared column differs and the row counts agree."""
    return not result["differing"] and result["rows"][0] == result["rows"][1]
