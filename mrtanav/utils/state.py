"""Explicit snapshots of tensor state for exact resume.

Every stateful object lists the tensors that make up its state (``STATE``) and writes/reads them
with these helpers: restoring checks that the same names, shapes and dtypes come back, so a
snapshot from another scenario or batch size is refused instead of silently misapplied.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import torch


def prefixed(prefix: str, state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """``state`` with keys ``<prefix>.<key>``."""
    return {f"{prefix}.{k}": v for k, v in state.items()}


def section(prefix: str, state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The entries ``<prefix>.<key>`` of ``state``, keyed by ``<key>``."""
    n = len(prefix) + 1
    return {k[n:]: v for k, v in state.items() if k.startswith(prefix + ".")}


def check_tensors(owner: str, current: dict[str, torch.Tensor], given: dict[str, torch.Tensor]) -> None:
    """Raise ``ValueError`` naming the first key whose presence, shape or dtype differs."""
    if set(current) != set(given):
        missing, extra = sorted(set(current) - set(given)), sorted(set(given) - set(current))
        raise ValueError(f"state for {owner!r} does not match: missing {missing[:5]}, unexpected {extra[:5]}")
    for key, value in given.items():
        if tuple(current[key].shape) != tuple(value.shape) or current[key].dtype != value.dtype:
            raise ValueError(f"state {owner}.{key} has shape {tuple(value.shape)} {value.dtype}, expected "
                             f"{tuple(current[key].shape)} {current[key].dtype}")


def check_finite(owner: str, state: dict[str, Any]) -> None:
    """Raise ``ValueError`` naming the first entry that is not a tensor, or a float tensor with a
    NaN or an infinity (a snapshot never holds one: poses, returns and stacks are finite)."""
    if not isinstance(state, dict):
        raise ValueError(f"state {owner} must be a dict of tensors (a state_dict()), got {type(state).__name__}")
    for key, value in state.items():
        if not isinstance(value, torch.Tensor):
            raise ValueError(f"state {owner}: entry {key!r} must be a tensor, got {type(value).__name__}")
        if (value.is_floating_point() or value.is_complex()) and not bool(torch.isfinite(value).all()):
            bad = int((~torch.isfinite(value)).sum())
            raise ValueError(f"state {owner}: entry {key!r} holds {bad} non-finite value(s) (NaN or inf); "
                             f"every float entry must be finite")


def load_tensors(obj: Any, owner: str, names: Iterable[str], state: dict[str, torch.Tensor]) -> None:
    """Set the tensor attributes ``names`` of ``obj`` from ``state`` (checked first, then copied)."""
    names = tuple(names)
    current = {k: getattr(obj, k) for k in names}
    check_tensors(owner, current, state)
    for k in names:
        setattr(obj, k, state[k].to(current[k].device).clone())


def generator_state(gen: torch.Generator) -> torch.Tensor:
    """A generator's state as a CPU uint8 tensor (what ``get_state`` returns)."""
    return gen.get_state().clone()
