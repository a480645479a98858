"""Batched goal assignment for the expert: Bertsekas' auction algorithm over B worlds at once.

The expert re-solves the robot-to-goal assignment during the episode, on every world of the
batch, so ``scipy.optimize.linear_sum_assignment`` (one call per world) is not used in its hot
path. The auction algorithm (D. P. Bertsekas, "The auction algorithm: a distributed relaxation
method for the assignment problem", Annals of Operations Research 14, 1988) runs as tensors:
every unassigned robot of every world bids at once for its best goal (value = -cost - price),
raising that goal's price by the gap between its best and second-best values plus ``eps``; each
goal goes to its highest bidder, whose previous holder (if any) bids again in the next round.
The result is within N x ``eps`` of the minimum total cost (Bertsekas 1988, Prop. 1); robots
still unassigned after ``max_rounds`` (a price war between near-equal costs) take the cheapest
free goal greedily, so the output is always a complete, one-to-one assignment.
"""

from __future__ import annotations

import torch

_NEG = -1e9


def auction(cost: torch.Tensor, valid: torch.Tensor, eps: float = 0.01, max_rounds: int = 200,
            price: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Goal per robot (B, N) (-1: no valid goal) minimising the total ``cost`` (B, N, G) over the
    pairs ``valid`` (B, N, G); every robot with a valid goal gets one, no goal twice. Also returns
    the final goal prices (B, G): passed back as ``price`` for a similar problem (the next period's),
    they warm-start the auction (any initial prices keep the N x eps bound; Bertsekas 1988)."""
    b, n, g = cost.shape
    dev = cost.device
    benefit = torch.where(valid, -cost, torch.full_like(cost, _NEG))
    active = valid.any(-1)
    price = torch.zeros(b, g, device=dev) if price is None else price.clone()
    owner = torch.full((b, g), -1, dtype=torch.long, device=dev)
    assign = torch.full((b, n), -1, dtype=torch.long, device=dev)
    robot = torch.arange(n, device=dev).expand(b, n)
    rows = torch.arange(b, device=dev).unsqueeze(1).expand(b, n)
    for _ in range(max_rounds):  # rounds of bids, each batched over every world and robot
        bidders = active & (assign < 0)
        if not bool(bidders.any()):
            break
        val = torch.where(valid, benefit - price.unsqueeze(1), torch.full_like(cost, _NEG))
        if g > 1:
            top = val.topk(2, -1)
            j1, w1, w2 = top.indices[..., 0], top.values[..., 0], top.values[..., 1]
        else:
            j1, w1 = val.argmax(-1), val.amax(-1)
            w2 = w1 - 1.0
        w2 = torch.where(w2 <= _NEG / 2, w1 - 1.0, w2)  # a single valid goal: a finite raise
        bid = price.gather(1, j1) + (w1 - w2) + eps
        bid = torch.where(bidders, bid, torch.full_like(bid, _NEG))
        best = torch.full((b, g), _NEG, device=dev).scatter_reduce(1, j1, bid, "amax")
        wins = bidders & (bid >= best.gather(1, j1))
        first = torch.full((b, g), n, dtype=torch.long, device=dev).scatter_reduce(
            1, j1, torch.where(wins, robot, torch.full_like(robot, n)), "amin")
        wins = wins & (first.gather(1, j1) == robot)  # one winner per goal: the lowest index on a tie
        won_goal = torch.zeros(b, g, dtype=torch.bool, device=dev)
        won_goal[rows[wins], j1[wins]] = True
        prev = torch.where(won_goal, owner, torch.full_like(owner, -1))  # outbid holders lose their goal
        lost = torch.zeros(b, n + 1, dtype=torch.bool, device=dev)
        lost.scatter_(1, torch.where(prev >= 0, prev, torch.full_like(prev, n)), True)
        assign = torch.where(lost[:, :n], torch.full_like(assign, -1), assign)
        assign = torch.where(wins, j1, assign)
        owner = torch.where(won_goal, first.clamp_max(n - 1), owner)
        price = torch.where(won_goal, best, price)
    return _greedy_fill(cost, valid, assign), price


def _greedy_fill(cost: torch.Tensor, valid: torch.Tensor, assign: torch.Tensor) -> torch.Tensor:
    """Give every robot left without a goal (but with a valid one) the cheapest free goal."""
    b, n, g = cost.shape
    taken = torch.zeros(b, g + 1, dtype=torch.bool, device=cost.device)
    taken.scatter_(1, torch.where(assign >= 0, assign, torch.full_like(assign, g)), True)
    todo = (assign < 0) & valid.any(-1)
    rows = torch.arange(b, device=cost.device)
    for _ in range(n):  # at most N rounds, batched over worlds
        if not bool(todo.any()):
            break
        c = torch.where(valid & ~taken[:, :g].unsqueeze(1) & todo.unsqueeze(-1), cost,
                        torch.full_like(cost, float("inf")))
        flat = c.reshape(b, -1).argmin(-1)
        r, k = flat // g, flat % g
        ok = torch.isfinite(c.reshape(b, -1).gather(1, flat.unsqueeze(1)).squeeze(1))
        assign[rows[ok], r[ok]] = k[ok]
        taken[rows[ok], k[ok]] = True
        todo[rows[ok], r[ok]] = False
        todo &= valid.any(-1) & (valid & ~taken[:, :g].unsqueeze(1)).any(-1)
    return assign
