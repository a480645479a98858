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
import json
import shutil
import sys
from pathlib import Path

import yaml

from mrtanav.utils.files import atomic_path, write_json

ROOT = Path(__file__).resolve().parent.parent
STAGE_FILES = ("progress.csv", "quick_eval.csv")


def _copy(src: Path, dst: Path) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(dst) as tmp:
        shutil.copyfile(src, tmp)


def plan(run: Path, name: str, root: Path = ROOT, stage: str | None = None) -> tuple[list[tuple[Path, Path]], str]:
    """(source, destination) of every file to copy, and the folder of the stage whose weights ship;
    ValueError names what is missing."""
    if not name or "/" in name or name.startswith("."):
        raise ValueError(f"--name {name!r}: a plain folder name, e.g. any-n-worlds")
    for f in ("recipe.yaml", "stages.json", "policy.safetensors"):
        if not (run / f).is_file():
            raise ValueError(f"{run}: no {f}; ship a finished recipe run (`mrtanav train --recipe R --out {run}`)")
    stages = yaml.safe_load((run / "recipe.yaml").read_text(encoding="utf-8"))["stages"]
    done = [s["folder"] for s in json.loads((run / "stages.json").read_text(encoding="utf-8"))["stages"]]
    folders = [s["folder"] for s in stages]
    if done != folders:
        raise ValueError(f"{run}: stages.json lists {done}, the recipe {folders}: the run is not finished")
    if stage is not None and stage not in folders:
        raise ValueError(f"--stage {stage!r}: not a stage of {run}; one of {folders}")
    ship, record = root / "mrtanav" / "pretrained" / name, root / "docs" / "results" / name / "run"
    weights = run / "policy.safetensors" if stage is None else run / stage / "policy.safetensors"
    chosen = stage or folders[-1]
    pairs = [(weights, ship / "policy.safetensors"), (run / chosen / "config.yaml", ship / "config.yaml"),
             (run / "recipe.yaml", record / "recipe.yaml"), (run / "stages.json", record / "stages.json")]
    pairs += [(run / f / n, record / f / n) for f in folders for n in STAGE_FILES]
    missing = [str(s) for s, _ in pairs if not s.is_file()]
    if missing:
        raise ValueError(f"{run}: missing {', '.join(missing)}")
    return pairs, chosen


def ship(run: Path, name: str, force: bool = False, root: Path = ROOT, stage: str | None = None) -> list[Path]:
    """Copy the run's files (see the module doc); returns the destinations."""
    pairs, chosen = plan(run, name, root, stage)
    policy = pairs[0][1]
    if policy.exists() and not force:
        raise ValueError(f"{policy} exists: pass --force to replace the shipped policy")
    for src, dst in pairs:
        _copy(src, dst)
    note = root / "docs" / "results" / name / "run" / "shipped.json"  # which stage's weights ship
    write_json(note, {"stage": chosen})
    return [dst for _, dst in pairs] + [note]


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
