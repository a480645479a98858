"""Deprecated alias of :mod:`mrtanav.integrations.sb3` (kept for one release)."""

import warnings

from mrtanav.integrations.sb3 import ACTIVATIONS, SB3Policy, load_sb3_zip

warnings.warn("mrtanav.policies.sb3 is deprecated; use mrtanav.integrations.sb3", DeprecationWarning, stacklevel=2)

__all__ = ["ACTIVATIONS", "SB3Policy", "load_sb3_zip"]
