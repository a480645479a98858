"""Deprecated alias of :mod:`mrtanav.integrations.sb3` (kept for one release)."""

import warnings

from mrtanav.integrations.sb3 import ActiveRolloutBuffer, SB3VecEnv

warnings.warn("mrtanav.env.sb3_vec is deprecated; use mrtanav.integrations.sb3", DeprecationWarning, stacklevel=2)

__all__ = ["ActiveRolloutBuffer", "SB3VecEnv"]
