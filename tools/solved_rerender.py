"""Add ``solved_rate`` (docs/metrics.md) to every committed result, from the episodes kept, and re-render.

    python tools/solved_rerender.py            # rewrite docs/results (only the new keys / column change)
    python tools/solved_rerender.py --check    # exit 1 if a result lacks solved_rate

Nothing is evaluated again:

* ``docs/results/eval-*/results.json``: ``solved_rate`` and its CI are computed from the folder's
  ``episodes.csv`` with the evaluation's own settings (seed, 2,000 resamples, v_max, N_i, the goal
  radius of its ``world.json``). The count metrics computed from the same file must equal those stored (same log, same
  bootstrap draws), or the tool stops. ``docs/results/summary.json`` (means over seeds, as
  ``tools/eval_shipped.py`` writes them) and ``docs/results/table.md`` follow from them.
* the comparisons (``comparison``, ``scale``, ``worlds``): their ``summary.json`` keeps pooled rows
  only (the ``runs/`` folders with the episode logs are not committed), so ``solved_rate`` is null
  with ``solved_rate_na`` = "n/a: episodes not kept", and ``table.md`` / ``family.md`` are
  re-rendered from ``summary.json`` / ``family.json``. Rendered without the new column, each must
  equal the committed file, or the tool stops.

The work is ``mrtanav.results.solved``.
"""

from __future__ import annotations

import argparse

from mrtanav.results import solved
from mrtanav.results.paths import ROOT


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="exit 1 if a committed result lacks solved_rate")
    args = p.parse_args()
    todo = solved.plan()
    stale = solved.stale(todo)
    if args.check:
        for path in stale:
            print(f"{path.relative_to(ROOT)}: stale (run python tools/solved_rerender.py)")
        raise SystemExit(1 if stale else 0)
    solved.write(todo, stale)


if __name__ == "__main__":
    main()
