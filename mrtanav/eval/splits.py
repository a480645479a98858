"""Which split an evaluation belongs to, and the rule that keeps test settings out of development.

The data is ``mrtanav/eval/splits.yaml`` (``docs/splits.md``): test seeds, validation seeds
and, per benchmark family, its training distributions, validation scenarios and test-only
scenarios. :func:`split_of` labels an evaluation (every ``results.json`` records it);
:func:`check_validation` refuses, for quick evaluations and model selection, a test-only scenario
or a seed that is not a validation seed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources

from mrtanav.utils.config import ConfigError, from_dict, spec
from mrtanav.utils.yamlio import parse_yaml


@dataclass(frozen=True)
class Family:
    train: list[str] = spec(default_factory=list, doc="training distributions")
    validation: list[str] = spec(default_factory=list, doc="scenarios quick evaluations may use (validation seeds)")
    test_only: list[str] = spec(default_factory=list, doc="scenarios used for reported numbers only")


@dataclass(frozen=True)
class Splits:
    test_seeds: list[int] = spec(default_factory=list)
    validation_seeds: list[int] = spec(default_factory=list)
    families: dict[str, Family] = field(default_factory=dict)


@lru_cache(maxsize=1)
def splits() -> Splits:
    text = (resources.files("mrtanav.eval") / "splits.yaml").read_text(encoding="utf-8")
    data = parse_yaml(text, "mrtanav/eval/splits.yaml")
    fams = {k: from_dict(Family, v, f"families.{k}") for k, v in (data.pop("families", {}) or {}).items()}
    out = from_dict(Splits, {**data, "families": {}})
    if set(out.test_seeds) & set(out.validation_seeds):
        raise ConfigError("splits.yaml: a seed is both a test and a validation seed")
    return Splits(out.test_seeds, out.validation_seeds, fams)


def family_of(scenario: str) -> str | None:
    for name, fam in splits().families.items():
        if scenario in (*fam.train, *fam.validation, *fam.test_only):
            return name
    return None


def split_of(scenario: str, seed: int) -> dict[str, str | bool | None]:
    """The record an evaluation carries: its family, its split (``test`` / ``validation`` /
    ``other``) and whether the scenario is one of the family's training distributions."""
    s, fam = splits(), family_of(scenario)
    split = "test" if seed in s.test_seeds else "validation" if seed in s.validation_seeds else "other"
    trained = fam is not None and scenario in s.families[fam].train
    return {"family": fam, "split": split, "training_distribution": trained}


def check_validation(scenario: str, seed: int, what: str = "a quick evaluation") -> None:
    """Refuse a test-only scenario, or a seed other than a validation seed, for ``what``."""
    s, fam = splits(), family_of(scenario)
    if fam is not None and scenario in s.families[fam].test_only:
        raise ValueError(f"{what} may not use {scenario!r}: it is a test-only scenario of the {fam!r} family "
                         f"(reported numbers only); validation scenarios: {s.families[fam].validation or 'none'}")
    if seed not in s.validation_seeds:
        raise ValueError(f"{what} must use a validation seed {s.validation_seeds}, not {seed}"
                         + (" (a test seed)" if seed in s.test_seeds else ""))
