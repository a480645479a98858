"""Checks of Python API arguments: a ``ValueError`` that names the argument and what is allowed."""

from __future__ import annotations

from typing import Any

import torch


def check_seed(seed: Any, name: str = "seed") -> int | None:
    """None or a non-negative integer (not a bool, a float or a string)."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, int):
        try:
            import numpy as np

            if isinstance(seed, np.integer):
                seed = int(seed)
            else:
                raise TypeError
        except TypeError:
            raise ValueError(f"{name} must be None or a non-negative integer, got {seed!r}") from None
    if not 0 <= seed < 2**63:
        raise ValueError(f"{name} must be a non-negative integer below 2**63, got {seed!r}")
    return seed


def check_bool(value: Any, name: str) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return value


def check_device(device: Any, name: str = "device") -> torch.device:
    """A torch device that exists here ('cpu', 'cuda', 'cuda:1', a torch.device)."""
    try:
        dev = torch.device(device)
    except (RuntimeError, TypeError, ValueError):
        raise ValueError(f"{name} {device!r} is not a torch device (e.g. 'cpu', 'cuda', 'cuda:0')") from None
    if dev.type == "cuda":
        if not torch.cuda.is_available():
            raise ValueError(f"{name} {device!r}: CUDA is not available on this machine; use 'cpu'")
        if dev.index is not None and dev.index >= torch.cuda.device_count():
            raise ValueError(f"{name} {device!r}: this machine has {torch.cuda.device_count()} CUDA device(s)")
    elif dev.type not in ("cpu", "mps", "xpu"):
        raise ValueError(f"{name} {device!r}: unsupported device type {dev.type!r}")
    return dev
