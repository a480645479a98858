"""``mrtanav compare --methods ...`` on one scenario: the old entry point, now
:func:`mrtanav.eval.pipeline.compare` (deprecated here; the files it writes are described there).

:func:`run_comparison` keeps its signature and its output; :func:`evaluate_one` keeps its old
signature (the new one, taking :class:`~mrtanav.eval.settings.EvalSettings`, is
:func:`mrtanav.eval.single.evaluate_one`); ``table_page`` and ``done_line`` are re-exported.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.eval import single
from mrtanav.eval.log import EpisodeLog
from mrtanav.eval.outputs import table_page
from mrtanav.eval.pipeline import compare_scenario, executor_for
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import done_line
from mrtanav.policies.registry import BaselineConfig

__all__ = ["done_line", "evaluate_one", "run_comparison", "table_page"]


def run_comparison(methods: list[str], scenario: str = "paper-test", sim_hours: float = 2.0,
                   seeds: tuple[int, ...] = (0, 1, 2), out: str | Path | None = None, num_envs: int = 32,
                   device: str | torch.device = "cpu", with_paper: bool = True,
                   log: Callable[[str], None] = print, baselines: BaselineConfig | None = None,
                   rows_out: list[dict] | None = None, resume: bool = False, jobs: int = 1) -> str:
    """Deprecated: use :func:`mrtanav.eval.pipeline.compare` with an :class:`EvalSettings`.

    Evaluate ``methods`` (``--policy`` names or files) over ``seeds`` on ``scenario``; returns the
    markdown table (and appends the pooled row of every method to ``rows_out`` when given)."""
    warnings.warn("mrtanav.eval.comparison.run_comparison is deprecated; use mrtanav.eval.pipeline.compare",
                  DeprecationWarning, stacklevel=2)
    settings = EvalSettings(sim_hours=sim_hours, seeds=tuple(seeds), num_envs=num_envs, device=device,
                            baselines=baselines, out=Path(out) if out is not None else None, resume=resume,
                            with_paper=with_paper)
    text, table = compare_scenario(list(methods), scenario, settings, executor_for(jobs), log)
    if rows_out is not None:
        rows_out.extend(table.rows)
    return text


def evaluate_one(spec: str, scen: ScenarioConfig, seed: int, sim_hours: float, num_envs: int,
                 device: str | torch.device, baselines: BaselineConfig | None, out_dir: Path | None,
                 progress: bool = False) -> tuple[dict, EpisodeLog]:
    """Deprecated: :func:`mrtanav.eval.single.evaluate_one` with an :class:`EvalSettings`."""
    settings = EvalSettings(sim_hours=sim_hours, seeds=(seed,), num_envs=num_envs, device=device,
                            baselines=baselines, out=out_dir)
    return single.evaluate_one(spec, scen, seed, settings, progress=progress)
