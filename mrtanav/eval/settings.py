"""The settings of an evaluation or a comparison, checked once: :class:`EvalSettings`.

Every layer of the evaluation pipeline (:mod:`mrtanav.eval.pipeline`, the executors, the per-run
cache in :mod:`mrtanav.eval.single`) reads the same frozen object instead of a dozen parameters.
A bad value is refused when the object is made, with a one-line ``ValueError`` naming the field.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch

from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.policies.registry import BaselineConfig
from mrtanav.utils.progress import is_quiet

REFERENCE = "hungarian-orca"  # a family table's makespan reference


@dataclass(frozen=True)
class EvalSettings:
    """What every (method, scenario, seed) evaluation of a comparison shares.

    ``sim_hours`` is the start budget per seed; ``episodes`` (N), when set, replaces it: the first N
    episodes of each seed's timeline are counted (``eval --episodes``; a comparison's tables and
    ``summary.json`` still name the budget in hours, so ``compare`` does not offer it); ``seeds`` the
    seeds (each fixes the goals and the noise, the same for every method); ``num_envs`` the parallel
    worlds; ``threads`` the torch threads of each worker process (None: the parent's); ``baselines`` the
    fan / ORCA settings; ``out`` the folder (``out/runs`` holds every finished evaluation); ``resume``
    reads back what a stopped run there finished; ``add`` keeps the other methods' rows of the
    comparison already in ``out`` and evaluates only the methods given (:mod:`mrtanav.eval.adding`);
    ``overwrite`` says the caller accepted a non-empty ``out``; ``quiet`` silences bars and status
    lines (as does ``--quiet``); ``with_paper`` puts the paper's rows beside a table (a family: beside
    ``paper-test`` only); ``reference`` is a family's makespan reference method;
    ``scenario_overrides`` are ``(key, value)`` pairs applied to every
    scenario loaded."""

    sim_hours: float = 2.0
    episodes: int | None = None
    seeds: tuple[int, ...] = (0, 1, 2)
    num_envs: int = 32
    device: str | torch.device = "cpu"
    threads: int | None = None
    baselines: BaselineConfig | None = None
    out: Path | None = None
    resume: bool = False
    add: bool = False
    overwrite: bool = False
    quiet: bool = False
    with_paper: bool = True
    reference: str = REFERENCE
    scenario_overrides: tuple[tuple[str, Any], ...] = field(default=())

    def __post_init__(self) -> None:
        if isinstance(self.seeds, (list, range)):
            object.__setattr__(self, "seeds", tuple(self.seeds))
        if isinstance(self.out, str):
            object.__setattr__(self, "out", Path(self.out))
        if isinstance(self.scenario_overrides, dict):
            object.__setattr__(self, "scenario_overrides", tuple(self.scenario_overrides.items()))
        _check_numbers(self)
        _check_kinds(self)

    @property
    def budget_hours(self) -> float | None:
        """The ``sim_hours`` that :func:`~mrtanav.eval.protocol.run_protocol` gets: None with an episode budget."""
        return None if self.episodes is not None else self.sim_hours

    @property
    def progress(self) -> bool:
        """Whether progress bars and status lines show (neither ``quiet`` nor ``--quiet``)."""
        return not (self.quiet or is_quiet())

    @property
    def bar_quiet(self) -> bool | None:
        """The ``quiet`` argument of :func:`mrtanav.utils.progress.phase`: True, or None (``--quiet`` decides)."""
        return True if self.quiet else None

    def load(self, scenario: str | Path | ScenarioConfig) -> ScenarioConfig:
        """``scenario`` (a bundled name, a YAML path or a config) with ``scenario_overrides`` applied."""
        if isinstance(scenario, ScenarioConfig) and not self.scenario_overrides:
            return scenario
        return load_scenario(scenario, **dict(self.scenario_overrides))


def _is_int(value: Any) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _check_numbers(s: EvalSettings) -> None:
    hours = s.sim_hours
    if isinstance(hours, bool) or not isinstance(hours, numbers.Real) or not (hours > 0 and math.isfinite(hours)):
        raise ValueError(f"sim_hours must be a positive number, got {hours!r}")
    if s.episodes is not None and (not _is_int(s.episodes) or s.episodes < 1):
        raise ValueError(f"episodes must be a positive integer or None, got {s.episodes!r}")
    if not isinstance(s.seeds, tuple):
        raise ValueError(f"seeds must be a sequence of integers, got {s.seeds!r}")
    if not s.seeds:
        raise ValueError("seeds: give at least one seed")
    bad = [x for x in s.seeds if not _is_int(x)]
    if bad:
        raise ValueError(f"seeds must be integers, got {bad[0]!r}")
    twice = sorted({x for x in s.seeds if s.seeds.count(x) > 1})
    if twice:
        raise ValueError(f"seeds names {', '.join(map(str, twice))} more than once")
    if not _is_int(s.num_envs) or s.num_envs < 1:
        raise ValueError(f"num_envs must be a positive integer, got {s.num_envs!r}")
    if s.threads is not None and (not _is_int(s.threads) or s.threads < 1):
        raise ValueError(f"threads must be a positive integer or None, got {s.threads!r}")


def _check_kinds(s: EvalSettings) -> None:
    if isinstance(s.device, str):
        try:
            torch.device(s.device)
        except (RuntimeError, ValueError):
            raise ValueError(f"device must be a torch device name (cpu, cuda, cuda:1), got {s.device!r}") from None
    elif not isinstance(s.device, torch.device):
        raise ValueError(f"device must be a torch device or its name, got {s.device!r}")
    if s.baselines is not None and not isinstance(s.baselines, BaselineConfig):
        raise ValueError(f"baselines must be a BaselineConfig or None, got {type(s.baselines).__name__}")
    if s.out is not None and not isinstance(s.out, Path):
        raise ValueError(f"out must be a folder path or None, got {s.out!r}")
    for name in ("resume", "add", "overwrite", "quiet", "with_paper"):
        if not isinstance(getattr(s, name), bool):
            raise ValueError(f"{name} must be True or False, got {getattr(s, name)!r}")
    if s.add and s.out is None:
        raise ValueError("add keeps the rows of the comparison in out: give out")
    if not isinstance(s.reference, str) or not s.reference:
        raise ValueError(f"reference must be a method name, got {s.reference!r}")
    pairs = s.scenario_overrides
    if not isinstance(pairs, tuple) or not all(isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str)
                                               for p in pairs):
        raise ValueError(f"scenario_overrides must be (key, value) pairs, got {pairs!r}")
