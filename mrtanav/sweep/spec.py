"""A sweep's spec (``mrtanav sweep SPEC.yaml``): what to train, over which settings and seeds.

    name: lr-seeds
    recipe: pretrained            # a staged recipe (mrtanav/configs/recipes), or
    # config: fast                # one training config, trained for `steps` robot-steps
    # steps: 2000000
    seeds: [0, 1, 2, 3, 4]        # training seeds (run.seed): every setting runs every seed
    grid: {ppo.lr: [1.0e-3, 5.0e-4]}              # any config key: the cross product of the lists
    search: {ppo.c2: {loguniform: [1.0e-3, 1.0e-2]}}  # drawn `samples` times (seeded), crossed with grid
    samples: 1
    resources: {cpu: 1, gpu: 0}   # per trial (Ray's placement)
    threads: 1                    # torch threads per trial
    max_concurrent: 2             # trials at once (default: as many as the resources allow)
    score: {scenario: paper-random-goals, sim_hours: 0.25, every: 10, metric: success_rate, mode: max}
    asha: {grace_period: 5, reduction_factor: 2}   # optional: ASHA early stopping on `score`
    final: {scenarios: [paper-test, paper-random-goals], sim_hours: 2.0, seeds: [0, 1, 2]}
    quality:                      # time-to-quality thresholds on the quick evaluations
      paper: {tai: [">=", 0.926], collision_pct: ["<=", 8.955], timeout_pct: ["<=", 0.746]}
      targets: {collision_pct: ["<=", 2.0], tai: [">=", 0.99], success_rate: [">=", 0.97]}
    # ops: >=, <=, and the strict > and < (mrtanav.results.targets.Target.meets)

A *setting* is one point of grid x search; a *trial* is a setting with one seed. Settings are
drawn once, when the spec is loaded (``search`` with the spec's own ``seed``), and recorded in
the sweep folder, so that a resumed sweep runs exactly the same trials. Every key a setting
changes is checked against every stage's training config at load time: an unknown key or a
value out of range is refused here, naming it, not in a worker an hour later.

``score`` is a quick evaluation on a validation setting (``docs/splits.md``): it is what ASHA
compares. ``final`` is each trial's evaluation once trained (the across-seed statistics of
``mrtanav sweep-report``); with test scenarios there, nothing in the sweep may choose by it
(``asha`` uses ``score`` only).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mrtanav.eval.metrics import METRICS
from mrtanav.eval.splits import check_validation
from mrtanav.results import targets
from mrtanav.results.targets import OPS, rules_of
from mrtanav.train.recipe import RecipeConfig, RecipeEvalConfig, StageConfig, load_recipe
from mrtanav.utils.config import ConfigError, from_dict, spec
from mrtanav.utils.yamlio import read_yaml_file

DISTRIBUTIONS = ("uniform", "loguniform", "choice")
# the defaults of ``quality`` (dict form, as specs and reports store them): the paper's level and the
# sweep's targets, both defined once in mrtanav.results.targets (why the paper's level has time-outs)
PAPER_LEVEL = rules_of(targets.PAPER_LEVEL)
OUR_TARGETS = rules_of(targets.SWEEP_TARGETS)


@dataclass(frozen=True)
class ScoreConfig:
    """The quick evaluation that scores a trial while it trains (validation seed 12345)."""

    scenario: str = spec("paper-random-goals", doc="a validation scenario (docs/splits.md)")
    sim_hours: float = spec(0.25, range=(1e-3, 1e3))
    every: int = spec(10, range=(1, 10**9), doc="training iterations between quick evaluations")
    metric: str = spec("success_rate", doc="a metric of quick_eval.csv (mrtanav.eval.metrics)")
    mode: str = spec("max", choices=("max", "min"))
    num_envs: int = spec(32, range=(1, 100_000), doc="parallel worlds of the quick evaluation")

    def __post_init__(self) -> None:
        quick = [m.name for m in METRICS.values() if m.quick]
        if self.metric not in quick:
            raise ConfigError(f"metric: {self.metric!r} is not a quick-evaluation metric; choose one of {quick}")
        check_validation(self.scenario, 12345, "sweep score")


@dataclass(frozen=True)
class AshaConfig:
    """ASHA (Li et al. 2020) on the score, in units of quick evaluations."""

    grace_period: int = spec(3, range=(1, 10**6), doc="quick evaluations before a trial can be stopped")
    reduction_factor: float = spec(2.0, range=(1.01, 100.0))
    max_t: int = spec(10**6, range=(1, 10**9), doc="quick evaluations at most")


@dataclass(frozen=True)
class FinalConfig:
    """Each trial's evaluation once trained: every scenario x seed, ``sim_hours`` each; with
    ``shield`` each scenario also behind the action shield (``<policy>+shield``, docs/shield.md),
    reported as its own column ``<scenario>+shield`` (:meth:`columns`)."""

    scenarios: list[str] = spec(default_factory=lambda: ["paper-test", "paper-random-goals"])
    sim_hours: float = spec(2.0, range=(1e-3, 1e3))
    seeds: list[int] = spec(default_factory=lambda: [0, 1, 2])
    num_envs: int = spec(32, range=(1, 100_000))
    shield: bool = spec(False, doc="also evaluate each scenario behind the action shield (a column <scenario>+shield)")

    def columns(self) -> list[tuple[str, str, str]]:
        """(column name, scenario, policy suffix) of every final evaluation, in report order: each
        scenario plain, then (``shield``) each behind the shield."""
        plain = [(s, s, "") for s in self.scenarios]
        return plain + ([(f"{s}+shield", s, "+shield") for s in self.scenarios] if self.shield else [])


@dataclass(frozen=True)
class ResourcesConfig:
    cpu: float = spec(1.0, range=(0.0, 1024.0))
    gpu: float = spec(0.0, range=(0.0, 64.0))


def _rules(data: dict[str, Any], where: str) -> dict[str, tuple[str, float]]:
    names = [m.name for m in METRICS.values() if m.quick]
    out = {}
    for k, v in data.items():
        if k not in names:
            raise ConfigError(f"{where}.{k}: not a quick-evaluation metric; choose from {names}")
        if not (isinstance(v, (list, tuple)) and len(v) == 2 and v[0] in OPS and
                isinstance(v[1], (int, float)) and not isinstance(v[1], bool)):
            raise ConfigError(f"{where}.{k}: expected [op, number] with op one of {list(OPS)} (> and < strict), "
                              f"got {v!r}")
        out[k] = (str(v[0]), float(v[1]))
    return out


@dataclass(frozen=True)
class SweepConfig:
    name: str = spec("sweep")
    description: str = spec("")
    recipe: str | None = spec(None, doc="a recipe name or YAML path (or give config + steps)")
    config: str | None = spec(None, doc="one training config (name or path), trained for `steps`")
    steps: int | None = spec(None, range=(1, 10**13), doc="with config: robot-steps per trial")
    seeds: list[int] = spec(default_factory=lambda: [0], doc="training seeds")
    set: dict[str, Any] = spec(default_factory=dict, doc="config keys changed in every trial (before its setting)")
    grid: dict[str, Any] = spec(default_factory=dict, doc="config key: list of values (cross product)")
    search: dict[str, Any] = spec(default_factory=dict,
                                  doc="config key: {uniform|loguniform: [lo, hi]} or {choice: [...]}")
    samples: int = spec(1, range=(1, 10**6), doc="draws of `search`")
    seed: int = spec(0, range=(0, 2**32 - 1), doc="seed of the search draws")
    resources: ResourcesConfig = field(default_factory=ResourcesConfig)
    threads: int = spec(1, range=(1, 1024), doc="torch threads per trial")
    max_concurrent: int | None = spec(None, range=(1, 10**6))
    score: ScoreConfig = field(default_factory=ScoreConfig)
    asha: AshaConfig | None = spec(None, doc="ASHA early stopping on the score (null: off)")
    final: FinalConfig = field(default_factory=FinalConfig)
    quality: dict[str, Any] = spec(default_factory=dict, doc="paper / targets: {metric: [op, value]}")
    base_dir: str = spec("", doc="where relative paths of the spec are read from (set when loading)")

    def __post_init__(self) -> None:
        if (self.recipe is None) == (self.config is None):
            raise ConfigError("recipe / config: give exactly one (a staged recipe, or one config with steps)")
        if self.config is not None and self.steps is None:
            raise ConfigError("steps: required with config (robot-steps per trial)")
        if self.recipe is not None and self.steps is not None:
            raise ConfigError("steps: the recipe's stages have their own budgets; drop steps")
        if not self.seeds or len(set(self.seeds)) != len(self.seeds) or min(self.seeds) < 0:
            raise ConfigError(f"seeds: expected distinct seeds >= 0, got {self.seeds}")
        for k, v in self.grid.items():
            if not isinstance(v, list) or not v:
                raise ConfigError(f"grid.{k}: expected a non-empty list of values, got {v!r}")
        for k, v in self.search.items():
            if not (isinstance(v, dict) and len(v) == 1 and next(iter(v)) in DISTRIBUTIONS):
                raise ConfigError(f"search.{k}: expected one of {{uniform|loguniform: [lo, hi]}}, {{choice: [...]}}")
            kind, arg = next(iter(v.items()))
            ok = isinstance(arg, list) and arg and (kind == "choice" or (
                len(arg) == 2 and all(isinstance(a, (int, float)) for a in arg) and arg[0] < arg[1]
                and (kind == "uniform" or arg[0] > 0)))
            if not ok:
                raise ConfigError(f"search.{k}.{kind}: expected [lo, hi] with lo < hi (lo > 0 for loguniform) or "
                                  f"a non-empty list (choice), got {arg!r}")
        if set(self.grid) & set(self.search):
            raise ConfigError(f"grid / search: a key in both: {sorted(set(self.grid) & set(self.search))}")
        unknown = set(self.quality) - {"paper", "targets"}
        if unknown:
            raise ConfigError(f"quality.{sorted(unknown)[0]}: allowed keys are paper, targets")
        for k in self.quality:
            _rules(self.quality[k], f"quality.{k}")

    # ------------------------------------------------------------------ what it runs
    def recipe_config(self) -> RecipeConfig:
        if self.recipe is not None:
            path = Path(self.recipe)
            if path.suffix and not path.is_absolute() and self.base_dir:
                path = Path(self.base_dir) / path
            return load_recipe(str(path) if path.suffix else self.recipe)
        cfg = Path(self.config)
        if cfg.suffix and not cfg.is_absolute() and self.base_dir:
            cfg = Path(self.base_dir) / cfg
        return RecipeConfig(name=self.name, stages=[StageConfig(name="train", config=str(cfg) if cfg.suffix
                                                                else self.config, steps=int(self.steps))],
                            eval=RecipeEvalConfig(every=0))

    def settings(self) -> list[dict[str, Any]]:
        """Every setting (config key -> value), grid x search draws, in a fixed order."""
        keys = list(self.grid)
        grid = [dict(zip(keys, combo)) for combo in itertools.product(*(self.grid[k] for k in keys))] or [{}]
        if not self.search:
            return grid
        rng = np.random.default_rng(self.seed)
        draws = []
        for _ in range(self.samples):
            d = {}
            for k, v in self.search.items():
                kind, arg = next(iter(v.items()))
                if kind == "choice":
                    d[k] = arg[int(rng.integers(len(arg)))]
                elif kind == "uniform":
                    d[k] = float(rng.uniform(arg[0], arg[1]))
                else:
                    d[k] = float(np.exp(rng.uniform(np.log(arg[0]), np.log(arg[1]))))
            draws.append(d)
        return [{**g, **d} for g in grid for d in draws]

    def quality_rules(self) -> dict[str, dict[str, tuple[str, float]]]:
        return {"paper": _rules(self.quality["paper"], "quality.paper") if "paper" in self.quality else PAPER_LEVEL,
                "targets": _rules(self.quality["targets"], "quality.targets") if "targets" in self.quality
                else OUR_TARGETS}


def setting_label(changes: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in changes.items()) or "base"


def load_sweep(spec_: str | Path | dict) -> SweepConfig:
    """A sweep spec from a YAML path or a mapping, validated, with every setting checked against
    every stage of what it trains (and the final scenarios loaded)."""
    from mrtanav.env.config import load_scenario

    if isinstance(spec_, dict):
        data, base = dict(spec_), ""
    else:
        path = Path(spec_)
        if not path.is_file():
            raise ConfigError(f"sweep spec {str(spec_)!r}: no such file")
        data, base = read_yaml_file(path, "sweep spec"), str(path.resolve().parent)
        data.setdefault("name", path.stem)
    sw = from_dict(SweepConfig, {**data, "base_dir": data.get("base_dir") or base})
    rec = sw.recipe_config()
    for setting in sw.settings():
        changes = {**sw.set, **setting}
        for k in range(len(rec.stages)):
            try:
                rec.stage_config(k, seed=sw.seeds[0], changes=changes)
            except ConfigError as err:
                raise ConfigError(f"setting {setting_label(setting)} in stage {rec.stages[k].name}: {err}") from None
    twice = sorted({s for s in sw.final.scenarios if sw.final.scenarios.count(s) > 1})
    if twice:
        raise ConfigError(f"final.scenarios names {', '.join(twice)} more than once (each would be evaluated twice)")
    for s in sw.final.scenarios:
        load_scenario(s)
    return sw
