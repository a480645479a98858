"""Centralised goal pre-assignment for navigation-only controllers (baselines; privileged info).

Given the robot-to-goal costs (B, N, G) with G >= N (straight-line distances by default), return
for every robot the index of its goal (B, N), N distinct goals per environment:

* ``index``: robot i -> goal i;
* ``hungarian``: minimum total cost (linear assignment);
* ``minmax``: minimum largest cost (bottleneck assignment, the paper's Eq. 2 objective), ties
  broken by the total cost;
* ``greedy``: repeatedly the cheapest remaining robot-goal pair.

``hungarian`` and ``minmax`` are exact: they enumerate the G! / (G - N)! injective assignments as
one batched tensor operation, which is fast for the small teams of this task (at most
``MAX_EXACT`` = 40,320 candidates, e.g. N = G = 8).
"""

from __future__ import annotations

import itertools
import math

import torch

MODES = ("index", "hungarian", "minmax", "greedy")
MAX_EXACT = 40_320


def _permutations(g: int, n: int, device: torch.device) -> torch.Tensor:
    """(P, N): every ordered choice of N distinct goals out of G."""
    return torch.tensor(list(itertools.permutations(range(g), n)), dtype=torch.long, device=device)


def assign_goals(cost: torch.Tensor, mode: str = "hungarian") -> torch.Tensor:
    """Goal index per robot (B, N) for costs (B, N, G), G >= N; see the module doc for the modes."""
    if mode not in MODES:
        raise ValueError(f"assignment mode {mode!r} is not one of {list(MODES)}")
    if cost.dim() != 3 or cost.shape[1] > cost.shape[2]:
        raise ValueError(f"costs must have shape (B, N, G) with G >= N, got {tuple(cost.shape)}")
    b, n, g = cost.shape
    if mode == "index":
        return torch.arange(n, device=cost.device).expand(b, n).clone()
    if mode == "greedy":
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
    count = math.perm(g, n)
    if count > MAX_EXACT:
        raise ValueError(f"exact {mode} assignment enumerates G!/(G-N)! = {count} candidates for N = {n}, G = {g}; "
                         f"more than {MAX_EXACT}")
    perms = _permutations(g, n, cost.device)  # (P, N): robot i -> goal perms[p, i]
    picked = torch.gather(cost.unsqueeze(1).expand(b, perms.shape[0], n, g), 3,
                          perms.view(1, -1, n, 1).expand(b, -1, n, 1)).squeeze(-1)  # (B, P, N)
    total = picked.sum(-1)
    if mode == "hungarian":
        best = total.argmin(-1)
    else:
        best = _lexmin(picked.max(-1).values, total)
    return perms[best]


def _lexmin(primary: torch.Tensor, secondary: torch.Tensor) -> torch.Tensor:
    """Index (B,) of the smallest ``primary`` (B, P), ties (within 1e-9) broken by ``secondary``."""
    low = primary.min(-1, keepdim=True).values
    tied = primary <= low + 1e-9
    return torch.where(tied, secondary, torch.full_like(secondary, float("inf"))).argmin(-1)


def distance_costs(starts: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
    """Straight-line robot-to-goal distances (B, N, G) from positions (B, N, >=2) and (B, G, 2)."""
    return (starts[..., None, :2] - goals[:, None, :, :2]).norm(dim=-1)
