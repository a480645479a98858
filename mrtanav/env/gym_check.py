"""Deprecated alias of :mod:`mrtanav.integrations.gymnasium` (kept for one release)."""

import warnings

from mrtanav.integrations.gymnasium import check_vector_env

warnings.warn("mrtanav.env.gym_check is deprecated; use mrtanav.integrations.gymnasium", DeprecationWarning,
              stacklevel=2)

__all__ = ["check_vector_env"]
