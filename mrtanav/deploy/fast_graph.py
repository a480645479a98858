"""The fast any-N network's actor laid out for an ONNX graph with few nodes (issue 35).

ONNX Runtime spends about half a microsecond per graph node at batch 1 whatever the node computes,
so one decision's latency is set by the node count (``benchmarks/fast_latency.py``). This module
computes the logits of :func:`~mrtanav.policies.fast_actor.lean_logits` (up to float rounding: the
same sums in other orders; ``mrtanav export`` checks it against a float64 run of the training
forward) in fewer graph nodes (both counts: ``graph_nodes`` of the benchmark's results), trading a few
wasted multiply-adds for nodes:

* **every stacked frame is read**, with zero weight rows for the frames the network does not read
  (no Slice of o_l, o_e or o_o; the sector minima are taken in all q frames);
* **goal features of every frame column**: cos(a x), sin(a x) and log(x + c) on all 2q columns
  [d^1, h^1, ..., d^q, h^q]; the weights keep only cos(pi h^q), sin(pi h^q) and log(d^q + 0.05).
  c is 0.05 under the distances and 2 under the headings (in [-1, 1]), so that no unused column is
  NaN (0 x NaN would poison a product);
* **biases as weights of a constant column**: a = pi except a = 0 under d^1, whose cos column is
  then cos(0) = 1 for every robot and goal; each product's bias is the weight row of that column,
  and a constant-one goal-token column carries the DeepSets layer's bias the same way;
* **one layout for every robot**: (M, N, G, 8q) features with robot 0 the own robot; products are
  broadcast ``matmul``s and reductions run over the robot and goal axes without reshapes.

The graph has one team size: N and G (after the local view) are read from the traced example and
fixed, as for every export of the fast network; the batch axis stays dynamic.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from mrtanav.policies.fast_actor import FastActor
from mrtanav.policies.fast_network import share_prior, view_and_share


def _frame_rows(w: torch.Tensor, q: int, f: int) -> torch.Tensor:
    """:meth:`FastActor._build`'s (2f + 4, out) goal-feature weight (observation order, bias last) as
    (8q, out) rows over [x, cos(a x), sin(a x), log(x + c)] of every frame column (module doc)."""
    out = w.new_zeros(8 * q, w.shape[1])
    out[2 * (q - f):2 * q] = w[:2 * f]  # d^i, h^i of the last f frames
    out[2 * q + 2 * q - 1] = w[2 * f]  # cos(pi h^q)
    out[4 * q + 2 * q - 1] = w[2 * f + 1]  # sin(pi h^q)
    out[6 * q + 2 * q - 2] = w[2 * f + 2]  # log(d^q + 0.05)
    out[2 * q] = w[2 * f + 3]  # the bias, under cos(0 d^1) = 1
    return out


class FastGraphActor(nn.Module):
    """``forward(o_e, o_o, o_l, o_aux) -> (actions, logits)`` of a fast policy's network with its
    weights frozen at construction (module doc): the logits (M, 2, K) of the two K-way heads and
    their argmax classes (Eq. 3-4)."""

    def __init__(self, actor: FastActor):
        super().__init__()
        net, w = actor.net, actor.weights()
        q, f, cfg = net.q, net.frames, net.cfg
        self.q, self.sectors, self.beams, self.K = q, cfg.sectors, net.beams, net.K
        self.k_goals, self.k_robots, self.free_first = cfg.k_goals, cfg.k_robots, cfg.goal_rank == "free_first"
        self.assign_tau = cfg.assign_tau if net.assign else 0.0
        self.attend = cfg.assign_attend if net.assign else 0.0
        self.assign_local = cfg.assign_view == "local"
        d = self.d = w["set_b"].shape[0]
        one = w["own_plain"].new_zeros(8 * q, 1)
        one[2 * q] = 1.0  # a token column that is ReLU(1) = 1: the DeepSets layer's bias row
        held = torch.cat((w["held"], w["held"].new_zeros(w["held"].shape[0], 1)), 1)
        laser = w["laser"].new_zeros(q * cfg.sectors, w["laser"].shape[1])
        laser[(q - f) * cfg.sectors:] = w["laser"]
        scale = torch.full((2 * q,), math.pi)
        scale[0] = 0.0
        shift = torch.full((2 * q,), 2.0)
        shift[0::2] = float(w["shift"])
        bufs = {"own": torch.cat((_frame_rows(w["own_folded"], q, f), one), 1),  # pair_own | token | one
                "plain": torch.cat((_frame_rows(w["own_plain"], q, f)[:, d:], one), 1),
                "other": _frame_rows(w["other"], q, f), "held": held,
                "set_a": torch.cat((w["set"][:d], w["set_b"][None]), 0),
                "set_b": torch.cat((w["set"][d:], w["set_b"].new_zeros(1, d)), 0),
                "score": w["score"], "laser": laser, "laser_b": w["laser_b"], "trunk": w["trunk"],
                "trunk_b": w["trunk_b"], "head": w["head"], "head_b": w["head_b"], "occupied": w["occupied"],
                "scale": scale, "shift": shift}
        for k, v in bufs.items():
            self.register_buffer(k, v.detach().clone().contiguous())

    def forward(self, o_e: torch.Tensor, o_o: torch.Tensor, o_l: torch.Tensor, o_aux: torch.Tensor):  # noqa: ANN201
        o_e, o_o, share = view_and_share(o_e, o_o, self.k_goals, self.k_robots, self.free_first, self.assign_tau,
                                         self.assign_local)
        q, d = self.q, self.d
        n1, g = int(o_o.shape[1]), int(o_e.shape[-1])  # fixed in a traced graph (module doc)
        s = o_l.reshape(-1, q * self.sectors, self.beams // self.sectors).amin(-1)
        laser = torch.addmm(self.laser_b, s, self.laser).relu()
        stack = torch.cat((o_e.unsqueeze(1), o_o), 1)  # (M, N, q, 2, G)
        x = stack.permute(0, 1, 4, 2, 3).reshape(-1, n1 + 1, g, 2 * q)  # (M, N, G, 2q)
        p = x * self.scale
        feats = torch.cat((x, p.cos(), p.sin(), (x + self.shift).log()), -1)  # (M, N, G, 8q)
        if n1:
            f0, fo = feats.split([1, n1], 1)
            po, tk = torch.matmul(f0, self.own).split([d, d + 1], -1)  # (M, 1, G, d), (M, 1, G, d + 1)
            pooled = (torch.matmul(fo, self.other) + po).relu().amax(1, keepdim=True)
            nearest = fo[..., 2 * q - 2:2 * q - 1].amin(1, keepdim=True)  # (M, 1, G, 1): min_j d^q_jk
            cols = (pooled, nearest, torch.lt(nearest, self.occupied).to(x.dtype))
            held = torch.cat(cols if share is None else cols + (share.view(-1, 1, g, 1),), -1)
            t = (torch.matmul(held, self.held) + tk).relu()  # (M, 1, G, d + 1)
        else:
            t = torch.matmul(feats, self.plain).relu()
        # (M, 1, G, d + 1) from here: the goal axis is 2, and a reduction over axes (1, 2) drops both
        t = (torch.matmul(t, self.set_a) + torch.matmul(t.amax(2, keepdim=True), self.set_b)).relu()  # (M, 1, G, d)
        score = torch.matmul(t, self.score)  # (M, 1, G, 1)
        if self.attend and n1 and share is not None:
            score = score + share_prior(share, self.attend).view(-1, 1, g, 1)
        att = torch.softmax(score, 2)
        c = (att * t).sum((1, 2))
        hid = torch.addmm(self.trunk_b, torch.cat((laser, c, t.amax((1, 2)), o_aux), 1), self.trunk).relu()
        logits = torch.addmm(self.head_b, hid, self.head).view(-1, 2, self.K)
        return logits.argmax(-1), logits
