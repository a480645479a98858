"""Actor-only forward of the fast any-N network for acting (argmax): pi_theta without V_phi.

The same arithmetic as :meth:`FastActorCritic.actor_logits` (up to float rounding: the same sums
in other kernels and orders), laid out for one decision at a time, where a CPU's time goes into
the number of tensor operations rather than into FLOPs (``benchmarks/fast_latency.py``: about 35
operations per decision here against about 60 in the training forward):

* **goal features in the observation's order** (d^1, h^1, ..., d^f, h^f, then cos(pi h), sin(pi h),
  log(d + 0.05)), built with one ``cat`` over every robot's frames and one transpose; the weights'
  rows are permuted once to that order; every Linear is a 2-D ``mm`` / ``addmm`` (cheaper per call
  than a batched product at this size);
* **biases folded** into the products (a constant-one feature under the goal features, a bias row in
  the weights); pair_own and the goal-feature part of token_fc in one product over the own robot's
  goals;
* **the "mine - nearest" feature folded** into the weight of d^f (the own distance is a feature of
  the own goal features), so who-holds-goal-k adds two columns (nearest, 1[nearest < r_occ]);
* the DeepSets layer as one product over [t_k, max_l t_l];
* theta's weights built once and rebuilt when a parameter changes in place (an optimizer step bumps
  its version counter: ``train.trainer.make_optimizer`` makes fused Adam do so) or is replaced,
  as :class:`~mrtanav.policies.inference.PaperActor` does for the paper's network;
* no local-view selection when k covers every goal and robot (the view is then the observation).
"""

from __future__ import annotations

import math

import torch

from mrtanav.policies.fast_network import OCCUPIED, FastActorCritic, share_prior, view_and_share


class FastActor:
    """pi_theta's logits (M, 2, K) from flat raw or prepared observations, reading ``net``'s current
    weights. ``logits`` is the undecorated call (the caller holds inference mode); ``__call__``
    enters ``torch.inference_mode`` itself."""

    def __init__(self, net: FastActorCritic):
        self.net = net
        self._params = list(net.parameters())
        self._key: list[int] | None = None
        self._w: dict[str, torch.Tensor] = {}

    def weights(self) -> dict[str, torch.Tensor]:
        """theta's weights laid out for :func:`lean_logits` (rebuilt when a parameter changed)."""
        key = [p._version for p in self._params] + [p.data_ptr() for p in self._params]
        if key != self._key:
            with torch.no_grad():
                self._w = self._build()
            self._key = key
        return self._w

    def _build(self) -> dict[str, torch.Tensor]:
        n = self.net
        f = n.frames

        def wb(name: str) -> tuple[torch.Tensor, torch.Tensor | None]:
            b = getattr(n, f"{name}_bias", None)
            return getattr(n, f"{name}_weight")[0].detach(), None if b is None else b[0, 0].detach()

        # goal-feature rows in the observation's order: d^1, h^1, ..., d^f, h^f, cos, sin, log
        perm = [kind * f + i for i in range(f) for kind in (0, 1)] + [2 * f, 2 * f + 1, 2 * f + 2]
        nf = len(perm)

        def feature_rows(w: torch.Tensor, b: torch.Tensor | None) -> torch.Tensor:
            """(in = F, out) weight of goal features -> (F + 1, out), rows permuted, the bias last."""
            bias = w.new_zeros(w.shape[1]) if b is None else b
            return torch.cat((w[perm], bias[None]), 0)

        po_w, po_b = wb("pair_own")
        tk_w, tk_b = wb("token_fc")  # rows: x (F), nearest, 1[held], mine - nearest, pooled (d)
        own_plain = torch.cat((feature_rows(po_w, po_b), feature_rows(tk_w[:nf], tk_b)), 1)  # (F + 1, 2d)
        folded = tk_w[:nf].clone()
        folded[f - 1] += tk_w[nf + 2]  # mine = d^f of the own goal features (original row f - 1)
        own_folded = torch.cat((feature_rows(po_w, po_b), feature_rows(folded, tk_b)), 1)
        nh = n.n_held  # (+ the share's row, last: assign)
        held = torch.cat((tk_w[nf + nh:], (tk_w[nf] - tk_w[nf + 2])[None], tk_w[nf + 1:nf + 2], tk_w[nf + 3:nf + nh]),
                         0)  # (d + nh - 1, d)
        sa_w, sa_b = wb("set_a")
        sb_w, _ = wb("set_b")
        lf_w, lf_b = wb("laser_fc")
        tr_w, tr_b = wb("trunk_fc")
        w = {"own_plain": own_plain, "own_folded": own_folded, "other": feature_rows(*wb("pair_other")),
             "held": held, "set": torch.cat((sa_w, sb_w), 0), "set_b": sa_b,
             "score": wb("score")[0], "laser": lf_w.contiguous(), "laser_b": lf_b,
             "trunk": tr_w.contiguous(), "trunk_b": tr_b,
             "head": n.policy_head_weight.detach(), "head_b": n.policy_head_bias.detach(),
             "one": po_w.new_ones(1, 1, 1, 1), "pi": po_w.new_tensor(math.pi),
             "occupied": po_w.new_tensor(OCCUPIED), "shift": po_w.new_tensor(0.05)}
        return {k: v.contiguous() for k, v in w.items()}

    @torch.inference_mode()
    def __call__(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Logits (M, 2, K); ``obs`` raw or prepared (flat, (M, ...))."""
        return self.logits(obs)

    def logits(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """:meth:`__call__` without entering inference mode."""
        n = self.net
        return lean_logits(self.weights(), obs, *view_sizes(n))


def view_sizes(n: FastActorCritic) -> tuple[int, int, int, int, int, bool, float, float, bool]:
    """:func:`lean_logits`'s sizes of network ``n``: frames, sectors, k_goals, k_robots, K,
    free_first, the assignment temperature (0: no share feature), the pooling prior's beta and
    whether the share is the local view's."""
    return (n.frames, n.cfg.sectors, n.cfg.k_goals, n.cfg.k_robots, n.K, n.cfg.goal_rank == "free_first",
            n.cfg.assign_tau if n.assign else 0.0, n.cfg.assign_attend if n.assign else 0.0,
            n.cfg.assign_view == "local")


def lean_logits(w: dict[str, torch.Tensor], obs: dict[str, torch.Tensor], f: int, sectors: int, k_goals: int,
                k_robots: int, K: int, free_first: bool = False, assign_tau: float = 0.0,
                attend: float = 0.0, assign_local: bool = False) -> torch.Tensor:
    """pi_theta's logits (M, 2, K) from :meth:`FastActor._build`'s weights ``w`` (a pure function of
    tensors: ``torch.export`` traces it whole, :mod:`mrtanav.deploy.compiled`)."""
    if "o_s" in obs:
        o_s, o_e, o_o, share = obs["o_s"].flatten(1), obs["o_e"], obs["o_o"], obs.get("o_a")
    else:
        o_l = obs["o_l"][:, -f:]
        m0 = o_l.shape[0]
        o_s = o_l.reshape(m0, -1, o_l.shape[-1] // sectors).amin(-1)
        o_e, o_o = obs["o_e"][:, -f:], obs["o_o"][:, :, -f:]
        o_e, o_o, share = view_and_share(o_e, o_o, k_goals, k_robots, free_first, assign_tau, assign_local)
    m, n1, g = o_e.shape[0], o_o.shape[1], o_e.shape[-1]
    stack = torch.cat((o_e.unsqueeze(1), o_o), 1) if n1 else o_e.unsqueeze(1)  # (M, N, f, 2, G)
    last = stack[:, :, -1]  # (M, N, 2, G): d^f, h^f
    ph = last[:, :, 1:] * w["pi"]
    feats = torch.cat((stack.reshape(m, n1 + 1, 2 * f, g), ph.cos(), ph.sin(), (last[:, :, :1] + w["shift"]).log_(),
                       w["one"].expand(m, n1 + 1, 1, g)), 2)  # (M, N, F + 1, G)
    x = feats.transpose(2, 3)  # (M, N, G, F + 1)
    if n1:
        own = torch.mm(x[:, 0].reshape(m * g, -1), w["own_folded"])  # (M G, 2d): pair_own, token_fc's x part
        d = own.shape[1] // 2
        u = torch.mm(x[:, 1:].reshape(m * n1 * g, -1), w["other"]).view(m, n1, g, d)
        pooled = u.add_(own[:, :d].view(m, 1, g, d)).relu_().amax(1).view(m * g, d)
        nearest = o_o[:, :, -1, 0].amin(1).view(m * g, 1)
        cols = (pooled, nearest, torch.lt(nearest, w["occupied"]).to(nearest.dtype))
        held = torch.cat(cols if share is None else cols + (share.reshape(m * g, 1),), 1)
        t = torch.addmm(own[:, d:], held, w["held"]).relu_().view(m, g, d)
    else:
        own = torch.mm(x[:, 0].reshape(m * g, -1), w["own_plain"])
        d = own.shape[1] // 2
        t = own[:, d:].relu().view(m, g, d)
    both = torch.cat((t, t.amax(1, keepdim=True).expand_as(t)), 2).view(m * g, 2 * d)  # [t_k, max_l t_l]
    t = torch.addmm(w["set_b"], both, w["set"]).relu_().view(m, g, d)
    score = torch.mm(t.view(m * g, d), w["score"]).view(m, g, 1)
    if attend and n1 and share is not None:
        score = score + share_prior(share, attend).unsqueeze(-1)
    att = torch.softmax(score, 1)
    c = (att * t).sum(1)
    laser = torch.addmm(w["laser_b"], o_s, w["laser"]).relu_()
    hid = torch.addmm(w["trunk_b"], torch.cat((laser, c, t.amax(1), obs["o_aux"]), 1), w["trunk"]).relu_()
    return torch.addmm(w["head_b"], hid, w["head"]).view(m, 2, K)
