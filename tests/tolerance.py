"""Tolerances for comparing two compute paths of the same arithmetic (batch sizes, chunking, the
actor-only layout, ONNX Runtime against PyTorch).

No fixed absolute bound tuned on one CPU: a comparison is bounded by ``ULPS`` float32 epsilons
times the magnitude of the values compared (``bound``), or, where a float64 evaluation of the same
network exists, each path's error against it is bounded that way (``path_errors``). Argmax
identity is asserted only for decisions whose top-two margin exceeds the bound; the near-ties are
counted and reported, never asserted away (``argmax_agreement``). docs/testing.md explains the
choice of ``ULPS`` and lists the margins measured.
"""

from __future__ import annotations

import os

import numpy as np
import torch

EPS32 = float(torch.finfo(torch.float32).eps)  # 2**-23, about 1.19e-7
# A float32 result of a depth-d accumulation is within ~d * eps of the exact value relative to the
# sum of the magnitudes of its terms (Higham, Accuracy and Stability of Numerical Algorithms, 3.1);
# reordering the same sum (another batch size, another kernel) moves it by a few eps relative to
# the result's magnitude in practice. 64 eps leaves a margin of ~3-10x over what was measured on
# three CPUs (docs/testing.md) while still failing on a real layout slip (errors of 1e-3 and up).
ULPS = 64


def _array(x: torch.Tensor | np.ndarray) -> np.ndarray:
    return x.detach().cpu().double().numpy() if isinstance(x, torch.Tensor) else np.asarray(x, dtype=np.float64)


def magnitude(*values: torch.Tensor | np.ndarray) -> float:
    """The largest absolute value among the values compared (at least the smallest normal float32,
    so that an all-zero comparison is held to exact equality up to denormals)."""
    return max([float(np.abs(_array(v)).max(initial=0.0)) for v in values] + [float(np.finfo(np.float32).tiny)])


def bound(*values: torch.Tensor | np.ndarray, ulps: int = ULPS) -> float:
    """``ulps`` float32 epsilons times the magnitude of ``values``."""
    return ulps * EPS32 * magnitude(*values)


def assert_paths_close(a: torch.Tensor | np.ndarray, b: torch.Tensor | np.ndarray, ulps: int = ULPS,
                       what: str = "") -> float:
    """Assert max |a - b| <= ulps * eps32 * max(|a|, |b|); returns the measured difference in units
    of eps32 * magnitude (the margin is ``ulps`` over that)."""
    x, y = _array(a), _array(b)
    assert x.shape == y.shape, f"{what}: shapes {x.shape} and {y.shape}"
    diff, scale = float(np.abs(x - y).max(initial=0.0)), magnitude(x, y)
    assert diff <= ulps * EPS32 * scale, f"{what}: max |a - b| = {diff:.3g} > {ulps} eps * {scale:.3g}"
    _report(what, diff / (EPS32 * scale))
    return diff / (EPS32 * scale)


def _report(what: str, units: float) -> None:
    """With MRTANAV_TOLERANCE_REPORT=FILE set, append each measured margin (docs/testing.md's table)."""
    path = os.environ.get("MRTANAV_TOLERANCE_REPORT")
    if path:
        test = os.environ.get("PYTEST_CURRENT_TEST", "?").split(" ")[0]
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(f"{test}\t{what}\t{units:.3f}\n")


def path_errors(reference64: torch.Tensor | np.ndarray, ulps: int = ULPS,
                **paths: torch.Tensor | np.ndarray) -> dict[str, float]:
    """Each float32 path's error against a float64 evaluation of the same network, asserted within
    ``ulps`` eps times the reference's magnitude; returns each error in units of eps * magnitude."""
    ref = _array(reference64)
    scale = magnitude(ref)
    out = {}
    for name, p in paths.items():
        err = float(np.abs(_array(p) - ref).max(initial=0.0))
        assert err <= ulps * EPS32 * scale, f"{name}: error {err:.3g} against float64 > {ulps} eps * {scale:.3g}"
        out[name] = err / (EPS32 * scale)
        _report(name, out[name])
    return out


def top2_margin(logits: torch.Tensor | np.ndarray) -> np.ndarray:
    """The gap between the largest and second-largest logit along the last axis."""
    x = np.sort(_array(logits), axis=-1)
    return x[..., -1] - x[..., -2]


def argmax_agreement(a: torch.Tensor | np.ndarray, b: torch.Tensor | np.ndarray, ulps: int = ULPS,
                     what: str = "") -> dict[str, int]:
    """Assert argmax(a) == argmax(b) (last axis) for every decision whose top-two margin exceeds
    the comparison's bound; near-ties (margin within it) are counted, not asserted. Returns
    ``{"decisions", "near_ties", "flipped_near_ties"}``."""
    x, y = _array(a), _array(b)
    tol = bound(x, y, ulps=ulps)
    clear = np.minimum(top2_margin(x), top2_margin(y)) > 2 * tol  # a flip needs both logits to move
    same = x.argmax(-1) == y.argmax(-1)
    bad = int((clear & ~same).sum())
    assert bad == 0, f"{what}: {bad} decisions with a clear top-two margin (> {2 * tol:.3g}) changed argmax"
    return {"decisions": int(same.size), "near_ties": int((~clear).sum()), "flipped_near_ties": int((~same).sum())}
