"""Compare two episodes.csv files column by column (the shared columns must be identical).

Usage: python tools/compare_episodes.py OLD.csv NEW.csv  -> prints one JSON line; exit 1 if any
shared column differs. Columns only one file has are listed, not compared
(``mrtanav.results.episodes_diff``).
"""

from __future__ import annotations

import json
import sys

from mrtanav.results.episodes_diff import compare, identical

if __name__ == "__main__":
    out = compare(sys.argv[1], sys.argv[2])
    print(json.dumps(out))
    sys.exit(0 if identical(out) else 1)
