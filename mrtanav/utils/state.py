"""Snapshot and restore the tensor state of plain objects (environments, simulators, trackers).

Used for exact resume: every ``torch.Tensor`` attribute (and every tensor inside a dict
attribute) is captured by name; restoring checks that the same names and shapes come back, so a
snapshot from a different scenario or batch size is refused instead of silently misapplied.
"""

from __future__ import annotations

from typing import Any

import torch


def tensor_state(obj: Any, prefix: str) -> dict[str, torch.Tensor]:
    """Copies of the tensors held by ``obj`` under keys ``<prefix>.<attr>[.<dict key>]``."""
    out: dict[str, torch.Tensor] = {}
    for name, value in vars(obj).items():
        if isinstance(value, torch.Tensor):
            out[f"{prefix}.{name}"] = value.detach().clone()
        elif isinstance(value, dict) and value and all(isinstance(v, torch.Tensor) for v in value.values()):
            for k, v in value.items():
                out[f"{prefix}.{name}.{k}"] = v.detach().clone()
    return out


def load_tensor_state(obj: Any, prefix: str, state: dict[str, torch.Tensor]) -> None:
    """Inverse of :func:`tensor_state`; raises ``ValueError`` naming the first mismatch."""
    current = tensor_state(obj, prefix)
    wanted = {k: v for k, v in state.items() if k.startswith(prefix + ".")}
    if set(current) != set(wanted):
        missing, extra = sorted(set(current) - set(wanted)), sorted(set(wanted) - set(current))
        raise ValueError(f"state for {prefix!r} does not match: missing {missing[:5]}, unexpected {extra[:5]}")
    for key, value in wanted.items():
        if current[key].shape != value.shape or current[key].dtype != value.dtype:
            raise ValueError(f"state {key!r} has shape {tuple(value.shape)} {value.dtype}, expected "
                             f"{tuple(current[key].shape)} {current[key].dtype}")
    for key, value in wanted.items():
        parts = key[len(prefix) + 1:].split(".")
        device = current[key].device
        if len(parts) == 1:
            setattr(obj, parts[0], value.to(device).clone())
        else:
            getattr(obj, parts[0])[parts[1]] = value.to(device).clone()


def generator_state(gen: torch.Generator) -> torch.Tensor:
    """A generator's state as a CPU uint8 tensor (what ``get_state`` returns)."""
    return gen.get_state().clone()
