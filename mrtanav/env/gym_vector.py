"""Deprecated alias of :mod:`mrtanav.integrations.gymnasium` (kept for one release)."""

import warnings

from mrtanav.integrations.gymnasium import (
    MRTAJointEnv,
    MRTAVectorEnv,
    flat_observation_space,
    obs_to_vector,
    vector_to_obs,
)

warnings.warn("mrtanav.env.gym_vector is deprecated; use mrtanav.integrations.gymnasium", DeprecationWarning,
              stacklevel=2)

__all__ = ["MRTAJointEnv", "MRTAVectorEnv", "flat_observation_space", "obs_to_vector", "vector_to_obs"]
