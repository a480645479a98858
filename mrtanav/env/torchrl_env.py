"""Deprecated alias of :mod:`mrtanav.integrations.torchrl` (kept for one release)."""

import warnings

from mrtanav.integrations.torchrl import MRTATorchRLEnv

warnings.warn("mrtanav.env.torchrl_env is deprecated; use mrtanav.integrations.torchrl", DeprecationWarning,
              stacklevel=2)

__all__ = ["MRTATorchRLEnv"]
