"""Actor-only forward of the fast any-N network for acting (argmax): pi_theta without V_phi.

The same arithmetic as :meth:`FastActorCritic.actor_logits` (up to float rounding: the same sums
in other kernels), laid out for one decision at a time, where a CPU's time goes into the number
of tensor operations rather than into FLOPs (``benchmarks/fast_latency.py``):

* theta's weights (index 0 of every stacked weight) cached as plain 2-D matrices and rebuilt when
  a parameter changes in place (an optimizer step bumps its version counter), as
  :class:`~mrtanav.policies.inference.PaperActor` does for the paper's network;
* 2-D ``addmm`` products instead of batched ones, in-place rectifiers, one ``cat`` for the goal
  features, the attention pooling as one batched product;
* no local-view selection when k covers every goal and robot (the view is then the observation).
"""

from __future__ import annotations

import math

import torch

from mrtanav.policies.fast_network import OCCUPIED, FastActorCritic, local_view


class FastActor:
    """pi_theta's logits (M, 2, K) from flat raw observations, reading ``net``'s current weights."""

    def __init__(self, net: FastActorCritic):
        self.net = net
        self._params = list(net.parameters())
        self._key: tuple | None = None
        self._w: dict[str, torch.Tensor] = {}

    def _weights(self) -> dict[str, torch.Tensor]:
        key = tuple([p._version for p in self._params] + [p.data_ptr() for p in self._params])
        if key != self._key:
            n = self.net
            w = {name: getattr(n, f"{name}_weight")[0].detach().contiguous() for name in n.shapes}
            w.update({f"{name}_b": getattr(n, f"{name}_bias")[0, 0].detach().contiguous()
                      for name in n.shapes if hasattr(n, f"{name}_bias")})
            w["head"], w["head_b"] = n.policy_head_weight.detach(), n.policy_head_bias.detach()
            w["score"] = w["score"].view(1, -1, 1)
            self._w, self._key = w, key
        return self._w

    @torch.inference_mode()
    def __call__(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Logits (M, 2, K); ``obs`` raw or prepared (flat, (M, ...))."""
        w, n = self._weights(), self.net
        f = n.frames
        if "o_s" in obs:
            o_s, o_e, o_o = obs["o_s"].flatten(1), obs["o_e"], obs["o_o"]
        else:
            o_l = obs["o_l"][:, -f:]
            o_s = o_l.reshape(o_l.shape[0], -1, o_l.shape[-1] // n.cfg.sectors).amin(-1)
            o_e, o_o = local_view(obs["o_e"][:, -f:], obs["o_o"][:, :, -f:], n.cfg.k_goals, n.cfg.k_robots)
        m, n1, g = o_e.shape[0], o_o.shape[1], o_e.shape[-1]
        stack = torch.cat((o_e.unsqueeze(1), o_o), 1) if n1 else o_e.unsqueeze(1)  # (M, N, f, 2, G)
        d, h = stack[:, :, :, 0], stack[:, :, :, 1]  # (M, N, f, G)
        ph = h[:, :, -1:] * math.pi
        feats = torch.cat((d, h, ph.cos(), ph.sin(), (d[:, :, -1:] + 0.05).log()), 2).transpose(-1, -2)
        x = feats[:, 0].reshape(m * g, -1)  # (M G, F)
        if n1:
            own = torch.addmm(w["pair_own_b"], x, w["pair_own"]).view(m, 1, g, -1)
            u = torch.matmul(feats[:, 1:], w["pair_other"]).add_(own).relu_()  # (M, N-1, G, d)
            pooled = u.amax(1).view(m * g, -1)
            nearest = o_o[:, :, -1, 0, :].amin(1).view(m * g, 1)
            mine = o_e[:, -1, 0, :].reshape(m * g, 1)
            parts = (x, nearest, (nearest < OCCUPIED).to(x.dtype), mine - nearest, pooled)
        else:
            parts = (x, x.new_zeros(m * g, 3 + n.cfg.width))
        t = torch.addmm(w["token_fc_b"], torch.cat(parts, 1), w["token_fc"]).relu_().view(m, g, -1)
        ctx = torch.matmul(t.amax(1, keepdim=True), w["set_b"])  # (M, 1, d)
        t = torch.matmul(t, w["set_a"]).add_(w["set_a_b"]).add_(ctx).relu_()
        att = torch.softmax(torch.matmul(t, w["score"][0]), 1)  # (M, G, 1)
        c = torch.matmul(att.transpose(1, 2), t).squeeze(1)
        laser = torch.addmm(w["laser_fc_b"], o_s, w["laser_fc"]).relu_()
        hid = torch.addmm(w["trunk_fc_b"], torch.cat((laser, c, t.amax(1), obs["o_aux"]), 1), w["trunk_fc"]).relu_()
        return torch.addmm(w["head_b"], hid, w["head"]).view(-1, 2, n.K)
