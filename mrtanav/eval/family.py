"""``mrtanav compare --methods ... --scenario FAMILY``: the old entry point, now
:func:`mrtanav.eval.pipeline.compare` with a family target (deprecated here).

A family is the bundled scenarios named ``<family>-<N>`` (``scale``: scale-2 ... scale-32;
``dense``: dense-3 ... dense-8), or a comma-separated list of scenarios
(:mod:`mrtanav.eval.families`). :func:`run_family` keeps its signature and output; the family
names, ``COLUMNS`` and :func:`family_table` are here too (``family_table`` renders with this
module's ``COLUMNS``, so a caller may set it).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import torch

from mrtanav.eval.families import COLUMNS, family_scenarios, is_family, render_family_table
from mrtanav.eval.pipeline import compare_family, executor_for
from mrtanav.eval.settings import REFERENCE, EvalSettings
from mrtanav.policies.registry import BaselineConfig

__all__ = ["COLUMNS", "REFERENCE", "family_scenarios", "family_table", "is_family", "run_family"]


def family_table(rows: list[dict], scenarios: list[str], sim_hours: float, seeds: tuple[int, ...], reference: str,
                 skipped: dict[str, dict[str, str | None]]) -> str:
    """``family.md`` (:func:`mrtanav.eval.families.render_family_table` with this module's ``COLUMNS``)."""
    return render_family_table(rows, scenarios, sim_hours, seeds, reference, skipped, columns=COLUMNS)


def run_family(methods: list[str], family: str, sim_hours: float = 2.0, seeds: tuple[int, ...] = (0, 1, 2),
               out: str | Path | None = None, num_envs: int = 32, device: str | torch.device = "cpu",
               log: Callable[[str], None] = print, baselines: BaselineConfig | None = None,
               reference: str = REFERENCE, resume: bool = False, jobs: int = 1) -> str:
    """Deprecated: use :func:`mrtanav.eval.pipeline.compare` with an :class:`EvalSettings`.

    Compare ``methods`` on every scenario of ``family``; returns the markdown of ``family.md``."""
    warnings.warn("mrtanav.eval.family.run_family is deprecated; use mrtanav.eval.pipeline.compare",
                  DeprecationWarning, stacklevel=2)
    settings = EvalSettings(sim_hours=sim_hours, seeds=tuple(seeds), num_envs=num_envs, device=device,
                            baselines=baselines, out=Path(out) if out is not None else None, resume=resume,
                            reference=reference)
    executor = executor_for(jobs)
    if executor.needs_out and settings.out is None:
        raise ValueError("--jobs needs --out: each process writes its evaluations there")
    return compare_family(list(methods), family, settings, executor, log).text
