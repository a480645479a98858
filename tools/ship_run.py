"""Ship a finished recipe run (``mrtanav train --recipe R --out RUN``) as a built-in policy.

    python tools/ship_run.py RUN --name any-n-worlds            # refuses to replace a shipped policy
    python tools/ship_run.py RUN --name any-n-worlds --force    # replaces it
    python tools/ship_run.py RUN --name any-n-worlds --stage 2-small-teams   # an earlier stage's final weights

Copies, each file written atomically:

* ``RUN/policy.safetensors`` (the last stage's final weights) and the last stage's resolved
  ``config.yaml`` into ``mrtanav/pretrained/NAME/``; with ``--stage FOLDER``, that stage's final
  weights and config instead (a choice made on validation settings, recorded by whoever ships);
* the run's record into ``docs/results/NAME/run/``: ``recipe.yaml`` (every stage's resolved config),
  ``stages.json`` (iterations, robot-steps and wall time per stage) and each stage's
  ``progress.csv`` and ``quick_eval.csv``, which the model card's generated blocks read
  (``tools/worlds_card.py``), and ``shipped.json``: the stage whose weights ship. Checkpoints and
  TensorBoard files stay in RUN.

The model card (``mrtanav/pretrained/NAME/MODEL_CARD.md``) is written by hand around the generated
blocks; the registry entry (``mrtanav/policies/registry.py``) is code. Neither is touched here.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mrtanav.results.paths import ROOT
from mrtanav.results.ship_run import ship


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", type=Path, help="a finished recipe run folder")
    p.add_argument("--name", required=True, help="the built-in policy's name (a folder of mrtanav/pretrained)")
    p.add_argument("--force", action="store_true", help="replace an existing shipped policy")
    p.add_argument("--stage", help="ship this stage folder's final weights instead of the last stage's")
    a = p.parse_args(argv)
    try:
        out = ship(a.run, a.name, a.force, stage=a.stage)
    except ValueError as e:
        sys.exit(f"ship_run: {e}")
    for f in out:
        print(f.relative_to(ROOT).as_posix())


if __name__ == "__main__":
    main()
