"""Which split an evaluation belongs to, and the rule that keeps test settings out of development.

The data is ``mrtanav/eval/splits.yaml`` (``docs/splits.md``): test seeds, validation seeds
and, per benchmark family, its training distributions, validation scenarios and test-only
scenarios. :func:`split_of` labels an evaluation (every ``results.json`` records it);
:func:`check_validation` refuses, for quick evaluations and model selection, a test-only scenario
or a seed that is not a validation seed.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path

from mrtanav.utils.config import ConfigError, from_dict, spec
from mrtanav.utils.yamlio import parse_yaml


@dataclass(frozen=True)
class Family:
    train: list[str] = spec(default_factory=list, doc="training distributions")
    validation: list[str] = spec(default_factory=list, doc="scenarios quick evaluations may use (validation seeds)")
    test_only: list[str] = spec(default_factory=list, doc="scenarios used for reported numbers only")


@dataclass(frozen=True)
class Development:
    """What a policy saw while it was developed."""

    trained: list[str] = spec(default_factory=list, doc="scenarios it trained on")
    chosen: list[str] = spec(default_factory=list, doc="scenarios whose evaluations chose anything for it")
    note: str = spec("", doc="how they were used")


NO_TRAINING = Development(note="no learned parameters")


@dataclass(frozen=True)
class Splits:
    test_seeds: list[int] = spec(default_factory=list)
    validation_seeds: list[int] = spec(default_factory=list)
    families: dict[str, Family] = field(default_factory=dict)
    shipped: dict[str, Development] = field(default_factory=dict)


@lru_cache(maxsize=1)
def splits() -> Splits:
    text = (resources.files("mrtanav.eval") / "splits.yaml").read_text(encoding="utf-8")
    data = parse_yaml(text, "mrtanav/eval/splits.yaml")
    fams = {k: from_dict(Family, v, f"families.{k}") for k, v in (data.pop("families", {}) or {}).items()}
    shipped = {k: from_dict(Development, v, f"shipped.{k}") for k, v in (data.pop("shipped", {}) or {}).items()}
    out = from_dict(Splits, {**data, "families": {}, "shipped": {}})
    if set(out.test_seeds) & set(out.validation_seeds):
        raise ConfigError("splits.yaml: a seed is both a test and a validation seed")
    return Splits(out.test_seeds, out.validation_seeds, fams, shipped)


def base_scenario(scenario: str) -> str:
    """``<world>-realistic`` is ``<world>`` with real-robot effects on: it inherits the world's
    family, and a test-only world's realistic variant is test-only too."""
    return scenario[: -len("-realistic")] if scenario.endswith("-realistic") else scenario


def family_of(scenario: str) -> str | None:
    for name, fam in splits().families.items():
        if scenario in (*fam.train, *fam.validation, *fam.test_only):
            return name
    if base_scenario(scenario) != scenario:
        return family_of(base_scenario(scenario))
    return None


def development_of(policy: str | None) -> Development | None:
    """What ``policy`` (a ``--policy`` name or a policy file) saw while it was developed: the shipped
    record for ``pretrained``, ``any-n`` and Long's policy (``long*``, ``fan*``), nothing for the
    controllers without learned parameters, a file's run folder (:func:`_development_of_run`);
    ``None`` (unknown) for anything else."""
    if policy is None:
        return None
    if policy.endswith(".safetensors"):
        return _development_of_run(Path(policy).parent)
    shipped = splits().shipped
    key = "long" if policy.startswith(("long", "fan")) else policy
    if key in shipped:
        return shipped[key]
    if policy in ("random", "nearest-goal") or policy.endswith("-orca"):
        return NO_TRAINING
    return None


def _development_of_run(folder: Path) -> Development | None:
    """A policy file's run folder: trained on its config's scenarios; ``quick_eval.csv`` rows name
    the scenario they ran on. Unknown (``None``) for older records without that column, and for a
    run started from other weights (``run.init_from``), which inherits whatever those saw."""
    if not (folder / "config.yaml").is_file():
        return None
    from mrtanav.train.config import load_train_config  # eval sits above train: a lazy, one-way import

    try:
        cfg = load_train_config(folder / "config.yaml")
    except (ConfigError, OSError):
        return None
    if cfg.run.init_from:
        return None
    trained = [cfg.env.scenario, *(g.scenario for g in cfg.env.mix)]
    qe = folder / "quick_eval.csv"
    chosen: set[str] = set()
    if qe.is_file():
        with open(qe, newline="") as fh:
            rows = list(csv.DictReader(fh))
        if any(not r.get("scenario") for r in rows):
            return None
        chosen = {r["scenario"] for r in rows}
    return Development(trained, sorted(chosen), "from the run folder")


def split_of(scenario: str, seed: int, policy: str | None = None) -> dict[str, str | bool | None]:
    """The record an evaluation carries: its family, its split (``test`` / ``validation`` /
    ``other``), whether the scenario is one of the family's training distributions, and for a
    built-in ``policy`` or policy file what it saw there (``policy_saw``: ``training``, ``development``
    (evaluations there chose anything for it) or ``nothing``; ``None`` when unknown)."""
    s, fam = splits(), family_of(scenario)
    split = "test" if seed in s.test_seeds else "validation" if seed in s.validation_seeds else "other"
    trained = fam is not None and scenario in s.families[fam].train
    dev = development_of(policy)
    saw = (None if dev is None else "training" if scenario in dev.trained
           else "development" if scenario in dev.chosen else "nothing")
    return {"family": fam, "split": split, "training_distribution": trained, "policy_saw": saw}


def split_label(record: dict | None) -> str:
    """Short label of a ``split_of`` record for tables, e.g. ``test seeds; held out``, ``test seeds;
    training distribution``, ``test seeds; scenario used in development (not held out)``."""
    if not record:
        return "unknown"
    saw, split = record.get("policy_saw"), record.get("split", "other")
    if saw == "development":
        return f"{split} seeds; scenario used in development (not held out)"
    if saw == "training":
        return f"{split} seeds; training distribution"
    if saw == "nothing":
        return f"{split} seeds; held out"
    return f"{split} seeds" + ("; a training distribution of the family" if record.get("training_distribution")
                               else "")


def check_validation(scenario: str, seed: int, what: str = "a quick evaluation") -> None:
    """Refuse a test-only scenario, or a seed other than a validation seed, for ``what``."""
    s, fam = splits(), family_of(scenario)
    if fam is not None and (scenario in s.families[fam].test_only or base_scenario(scenario) in
                            s.families[fam].test_only):
        raise ValueError(f"{what} may not use {scenario!r}: it is a test-only scenario of the {fam!r} family "
                         f"(reported numbers only); validation scenarios: {s.families[fam].validation or 'none'}")
    if seed not in s.validation_seeds:
        raise ValueError(f"{what} must use a validation seed {s.validation_seeds}, not {seed}"
                         + (" (a test seed)" if seed in s.test_seeds else ""))
