"""Refusals of the environments' Python API: reset options, seeds, action classes.

Every check raises ``ValueError`` with one line naming the argument and what is allowed, and
runs before anything changes, so a refused call leaves the environment as it was.
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

import numpy as np
import torch

from mrtanav.utils.args import check_seed


def check_reset_options(options: Any, allowed: Collection[str] = ()) -> dict[str, Any]:
    """``options`` of ``reset``: None or a dict whose keys are in ``allowed`` (none are by default:
    the environments take no reset options, so any non-empty dict is refused)."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"reset options must be None or a dict, got {type(options).__name__}")
    unknown = sorted(map(repr, set(options) - set(allowed)))
    if unknown:
        allowed_text = ", ".join(sorted(map(repr, allowed))) if allowed else "none (pass options=None)"
        raise ValueError(f"reset options has unknown key(s) {', '.join(unknown)}; allowed: {allowed_text}")
    return dict(options)


def check_single_seed(seed: Any, num_envs: int) -> int | None:
    """``seed`` of a vector env's ``reset``: None or one integer. The worlds share one generator,
    so Gymnasium's per-sub-env list of seeds cannot be honoured and is refused (never only its
    first entry used)."""
    if isinstance(seed, (list, tuple, np.ndarray)):
        raise ValueError(f"seed must be None or one integer (the {num_envs} sub-envs share one generator, "
                         f"so a list of per-sub-env seeds is not supported), got a {type(seed).__name__}")
    return check_seed(seed)


def _has_bool(value: Any) -> bool:
    """Whether a (nested) list or tuple holds a Python or numpy bool."""
    if isinstance(value, (bool, np.bool_)):
        return True
    return isinstance(value, (list, tuple)) and any(_has_bool(v) for v in value)


def integer_classes(actions: Any, what: str) -> np.ndarray:
    """``actions`` as an int64 array of class indices, refusing what is not integer-typed:
    floats (3.0 as well as 3.7; the action spaces are integer ``MultiDiscrete`` ones), bools and
    objects. The shape and the range are the caller's to check."""
    if isinstance(actions, torch.Tensor):
        actions = actions.detach().cpu().numpy()
    if _has_bool(actions):
        raise ValueError(f"{what} must be integer class indices, got bools")
    try:
        a = np.asarray(actions)
    except (TypeError, ValueError):  # ragged sequences and other objects numpy cannot hold
        raise ValueError(f"{what} must be an array of integer class indices, got {type(actions).__name__}") from None
    if not np.issubdtype(a.dtype, np.integer):
        kind = "bools" if a.dtype == np.bool_ else f"dtype {a.dtype}"
        raise ValueError(f"{what} must be integer class indices (an integer dtype), got {kind}")
    return a.astype(np.int64, copy=False)


def check_integer_tensor(actions: torch.Tensor, what: str) -> torch.Tensor:
    """A torch tensor of integer class indices (floats such as 3.7, and bools, refused) as long."""
    if actions.dtype == torch.bool or actions.is_floating_point() or actions.is_complex():
        raise ValueError(f"{what} must be integer class indices (an integer dtype), got {actions.dtype}")
    return actions.long()
