"""Centralised goal pre-assignment for navigation-only controllers (baselines; privileged info).

Given the robot-to-goal costs (B, N, G) with G >= N (straight-line distances by default), return
for every robot the index of its goal (B, N), N distinct goals per environment:

* ``index``: robot i -> goal i;
* ``hungarian``: minimum total cost (the linear assignment problem, solved exactly in O(N^2 G)
  by ``scipy.optimize.linear_sum_assignment``, the field's standard);
* ``minmax``: minimum largest cost (the bottleneck assignment, the paper's Eq. 2 objective),
  exact, ties broken by the total cost: a binary search over the sorted costs for the smallest
  threshold c* under which a complete assignment exists (each test is one linear assignment on
  0/1 costs), then the minimum-total assignment among the pairs of cost <= c* (+1e-9);
* ``greedy``: repeatedly the cheapest remaining robot-goal pair (batched over environments).

Assignments are computed once per episode (at reset), only for the environments that start one;
the exact modes run one small scipy problem per environment. The exhaustive enumeration of the
G! / (G - N)! injective assignments is kept as the oracle of the tests (N <= 7).
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.optimize import linear_sum_assignment

MODES = ("index", "hungarian", "minmax", "greedy")
_TIE = 1e-9


def _hungarian(c: np.ndarray) -> np.ndarray:
    """Goal per robot (N,) of minimum total cost for one cost matrix (N, G)."""
    rows, cols = linear_sum_assignment(c)
    out = np.empty(c.shape[0], dtype=np.int64)
    out[rows] = cols
    return out


def _bottleneck(c: np.ndarray) -> np.ndarray:
    """Goal per robot (N,) minimising the largest cost, then the total, for one matrix (N, G)."""
    n = c.shape[0]
    values = np.unique(c)
    lo, hi = 0, values.size - 1  # the answer is values[k] for the smallest feasible k
    while lo < hi:
        mid = (lo + hi) // 2
        allowed = (c <= values[mid]).astype(np.float64)
        rows, cols = linear_sum_assignment(-allowed)
        if allowed[rows, cols].sum() == n:  # a complete assignment inside the threshold
            hi = mid
        else:
            lo = mid + 1
    big = 1.0 + 2.0 * float(np.abs(c).sum())  # above any total of allowed pairs
    return _hungarian(np.where(c <= values[lo] + _TIE, c, big))


def _greedy(cost: torch.Tensor) -> torch.Tensor:
    b, n, g = cost.shape
    out = torch.full((b, n), -1, dtype=torch.long, device=cost.device)
    c = cost.clone()
    rows = torch.arange(b, device=cost.device)
    for _ in range(n):  # N rounds, batched over environments
        flat = c.reshape(b, -1).argmin(-1)
        r, k = flat // g, flat % g
        out[rows, r] = k
        c[rows, r, :] = float("inf")
        c[rows, :, k] = float("inf")
    return out


def assign_goals(cost: torch.Tensor, mode: str = "hungarian") -> torch.Tensor:
    """Goal index per robot (B, N) for costs (B, N, G), G >= N; see the module doc for the modes."""
    if mode not in MODES:
        raise ValueError(f"assignment mode {mode!r} is not one of {list(MODES)}")
    if cost.dim() != 3 or cost.shape[1] > cost.shape[2]:
        raise ValueError(f"costs must have shape (B, N, G) with G >= N, got {tuple(cost.shape)}")
    b, n, _ = cost.shape
    if mode == "index":
        return torch.arange(n, device=cost.device).expand(b, n).clone()
    if mode == "greedy":
        return _greedy(cost)
    if not bool(torch.isfinite(cost).all()):
        raise ValueError("assignment costs must be finite")
    solve = _hungarian if mode == "hungarian" else _bottleneck
    c = cost.detach().to("cpu", torch.float64).numpy()
    out = np.stack([solve(c[e]) for e in range(b)]) if b else np.zeros((0, n), dtype=np.int64)
    return torch.from_numpy(out).to(cost.device)


def distance_costs(starts: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
    """Straight-line robot-to-goal distances (B, N, G) from positions (B, N, >=2) and (B, G, 2)."""
    return (starts[..., None, :2] - goals[:, None, :, :2]).norm(dim=-1)
