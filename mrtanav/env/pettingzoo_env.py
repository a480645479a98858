"""Deprecated alias of :mod:`mrtanav.integrations.pettingzoo` (kept for one release)."""

import warnings

from mrtanav.integrations.pettingzoo import MRTAParallelEnv

warnings.warn("mrtanav.env.pettingzoo_env is deprecated; use mrtanav.integrations.pettingzoo", DeprecationWarning,
              stacklevel=2)

__all__ = ["MRTAParallelEnv"]
