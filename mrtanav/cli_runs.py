"""Deprecated alias of :mod:`mrtanav.cli.train` (``train_recipe``), :mod:`mrtanav.cli.sweep` and
:mod:`mrtanav.cli.sweep_report` (their ``run``), kept for one release."""

import warnings

from mrtanav.cli.sweep import run as sweep
from mrtanav.cli.sweep_report import run as sweep_report
from mrtanav.cli.train import train_recipe

__all__ = ["sweep", "sweep_report", "train_recipe"]

warnings.warn("mrtanav.cli_runs is deprecated; use mrtanav.cli.train, mrtanav.cli.sweep and mrtanav.cli.sweep_report",
              DeprecationWarning, stacklevel=2)
