"""Deprecated alias of :mod:`mrtanav.integrations.benchmarl` (kept for one release).

The old names ``MRTATask`` (now ``MRTABenchMARLTask``, apart from the core task
``mrtanav.env.tasks.mrta.MRTATask``) and ``MRTATaskClass`` (now ``MRTABenchMARLTaskClass``) are
kept here only.
"""

import warnings

from mrtanav.integrations.benchmarl import MRTABenchMARLTask, MRTABenchMARLTaskClass

MRTATask = MRTABenchMARLTask
MRTATaskClass = MRTABenchMARLTaskClass

warnings.warn("mrtanav.env.benchmarl_task is deprecated; use mrtanav.integrations.benchmarl", DeprecationWarning,
              stacklevel=2)

__all__ = ["MRTABenchMARLTask", "MRTABenchMARLTaskClass", "MRTATask", "MRTATaskClass"]
