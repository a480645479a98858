"""Ship a trained run as ``--policy pretrained`` and write its training record.

    python tools/ship_policy.py runs/mrta-2 [--stage1 runs/mrta-1 --stage1-iterations 470]
                                [--hours 2] [--seeds 0 1 2] [--envs 32]
    python tools/ship_policy.py --retime     # only recompute the time to quality (nothing is run)

1. copies the run's ``policy.safetensors`` and ``config.yaml`` into ``mrtanav/pretrained/``;
2. evaluates it (argmax) on every reported setting (``tools/eval_shipped.py``: ``paper-test``,
   ``paper-random-goals``, the held-out ``scale-2`` and ``stage2``) for ``--hours`` simulated hours
   per seed, into ``docs/results/eval-*``;
3. writes ``docs/results/``: the run's ``progress.csv`` and ``quick_eval.csv``, Fig. 4, the
   time-to-quality figure and ``summary.json``; then ``tools/results_tables.py --write`` renders the
   model card's and README's tables from them.

``--retime`` recomputes ``summary.json``'s time to the paper's level and to our targets from the
committed ``docs/results/time_to_quality.csv`` (``mrtanav.results.targets``), training and
evaluating nothing. The work is ``mrtanav.results.shipping``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mrtanav.eval.paper_table import PAPER_TABLE3
from mrtanav.results import shipping


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, nargs="?")
    p.add_argument("--stage1", type=Path, default=None, help="the run that --init-from started from")
    p.add_argument("--stage1-iterations", type=int, default=None, help="its iterations used")
    p.add_argument("--hours", type=float, default=2.0)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--retime", action="store_true",
                   help="only recompute the time to quality in docs/results/summary.json from time_to_quality.csv")
    args = p.parse_args()
    if args.retime:
        summary = shipping.retime()
        shipping.write_summary(summary)
        print(json.dumps({k: summary[k] for k in ("time_to_paper_level", "time_to_targets")}, indent=2))
        return
    if args.run is None:
        p.error("the run folder is required (or --retime)")
    summary = shipping.ship(args.run, args.stage1, args.stage1_iterations, args.hours, tuple(args.seeds), args.envs)
    print(json.dumps(summary, indent=2, default=float))
    print("PAPER_TABLE3 rows:", list(PAPER_TABLE3))


if __name__ == "__main__":
    main()
