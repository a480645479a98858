"""Compare two episodes.csv files column by column (the shared columns must be identical).

Usage: python tools/compare_episodes.py OLD.csv NEW.csv  -> prints one JSON line; exit 1 if any
shared column differs. Columns only one file has are listed, not compared.
"""

from __future__ import annotations

import csv
import json
import sys


def compare(old: str, new: str) -> dict:
    with open(old, newline="") as fh:
        a = list(csv.DictReader(fh))
    with open(new, newline="") as fh:
        b = list(csv.DictReader(fh))
    ka, kb = list(a[0]) if a else [], list(b[0]) if b else []
    shared = [k for k in ka if k in kb]
    differing = [k for k in shared if len(a) != len(b) or any(x[k] != y[k] for x, y in zip(a, b))]
    return {"rows": [len(a), len(b)], "shared_columns": len(shared), "differing": differing,
            "only_old": [k for k in ka if k not in kb], "only_new": [k for k in kb if k not in ka]}


if __name__ == "__main__":
    out = compare(sys.argv[1], sys.argv[2])
    print(json.dumps(out))
    sys.exit(1 if out["differing"] or out["rows"][0] != out["rows"][1] else 0)
