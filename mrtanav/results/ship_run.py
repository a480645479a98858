"""Ship a finished recipe run (``mrtanav train --recipe R --out RUN``) as a built-in policy (``tools/ship_run.py``).

Copies, each file written atomically: the run's final weights (or the chosen ``stage``'s) and that
stage's resolved ``config.yaml`` into ``mrtanav/pretrained/NAME/``, and the run's record into
``docs/results/NAME/run/``: ``recipe.yaml``, ``stages.json``, each stage's ``progress.csv`` and,
where it ran quick evaluations, ``quick_eval.csv`` (read by :mod:`mrtanav.results.worlds`), and
``shipped.json``: the stage whose weights ship.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import yaml

from mrtanav.results.paths import ROOT
from mrtanav.utils.files import atomic_path, write_json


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
    pairs += [(run / f / "progress.csv", record / f / "progress.csv") for f in folders]
    # a stage that ran no quick evaluation (a DAgger stage, a recipe with eval.every 0) has no quick_eval.csv
    pairs += [(run / f / "quick_eval.csv", record / f / "quick_eval.csv") for f in folders
              if (run / f / "quick_eval.csv").is_file()]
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
