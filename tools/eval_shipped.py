"""Evaluate the shipped policy on every setting its model card reports, into ``docs/results``.

    python tools/eval_shipped.py [--hours 2] [--seeds 0 1 2] [--envs 32]

Each setting is ``mrtanav eval --policy pretrained --scenario S --seed K`` (test seeds), written to
``docs/results/eval-S-seedK/``; ``summary.json`` gets the per-setting aggregates next to its training
record, and ``table.md`` the tables. What the settings are (``docs/splits.md``):

* ``paper-test``: the paper's protocol. It steered this policy's development (quick evaluations,
  the stopping point, the corner-goal fix), so these are development numbers, not held out.
* ``paper-random-goals``: stage 1's training distribution, on fresh seeds.
* ``scale-2`` (random starts and goals) and ``stage2`` (four static cylinders): held out, never
  trained on and never used to choose anything for this policy.

The work is ``mrtanav.results.shipped_eval``.
"""

from __future__ import annotations

import argparse
import json
import subprocess

from mrtanav.results.paths import RESULTS, ROOT
from mrtanav.results.shipped_eval import evaluate_shipped
from mrtanav.utils.files import write_json


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hours", type=float, default=2.0)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--envs", type=int, default=32)
    args = p.parse_args()
    evals = evaluate_shipped(args.hours, tuple(args.seeds), args.envs)
    path = RESULTS / "summary.json"
    summary = json.loads(path.read_text()) if path.is_file() else {}
    summary.update(evals)
    summary["evaluation_commit"] = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                                  cwd=ROOT).stdout.strip()
    write_json(path, summary)


if __name__ == "__main__":
    main()
