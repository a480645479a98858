"""A permutation-invariant pi_theta / V_phi for any number of robots N and goals G >= N.

The paper's network (Fig. 1) flattens the goal frames of every robot into one vector, so its
input size fixes N and G. This network reads the same observation O = [o_e, o_o, o_l, o_aux]
(Sec. 4.1.1) as *sets*: one token per goal, built from what robot i and every other robot j
observe of that goal, so one set of weights runs for every N and G (model card:
``mrtanav/pretrained/any-n-v1/MODEL_CARD.md``). With d = ``width``:

* goal features (robot i's own frames of goal k, q frames): x_k = [d_k^{1..q}, h_k^{1..q},
  cos(pi h_k^q), sin(pi h_k^q), log(d_k^q + 0.05)], 2q + 3 values (h is heading / pi);
* the other robots' view of goal k: u_jk = ReLU(W_u [x_jk, x_k] + b_u) for every other robot j
  (x_jk: robot j's frames of goal k, from o_o), pooled over j by max and mean (zeros for N = 1);
* who holds or is closer to goal k (current frame, distances normalised): o_k = [min_j d_jk,
  1[min_j d_jk < r_occ], d_k - min_j d_jk] (r_occ = 0.25 / 3.5355: a robot parked on the goal;
  zeros for N = 1);
* goal token t_k = ReLU(W_t [x_k, o_k, max_j u_jk, mean_j u_jk] + b_t);
* one self-attention block over the goal tokens (single head, residual):
  t'_k = t_k + W_o sum_l softmax_l(<W_q t_k, W_k t_l> / sqrt(d)) W_v t_l,
  t''_k = t'_k + W_2 ReLU(W_1 t'_k + b_1) + b_2;
* the lidar encoder of the paper's network (Conv1d 32 k5 s2, Conv1d 32 k3 s2, Linear to
  ``laser_width``) gives z_l; the robot's query e = W_e [z_l, o_aux] pools the goals:
  c = sum_k softmax_k(<e, W_c t''_k> / sqrt(d)) t''_k, and m = max_k t''_k;
* trunk h = ReLU(W_h [z_l, c, m, o_aux] + b_h) (256) -> pi_theta: two K-way heads (Eq. 3-4);
  V_phi: one value.

Every pooling is a max, a mean or an attention softmax over the goals or the other robots, so
shuffling the goals or the other robots changes nothing in robot i's action distribution
(tested), and robot i's outputs depend on robot i's observation only (decentralized).

As in :mod:`mrtanav.policies.networks`, every weight has a leading dimension 2 (0 = theta,
1 = phi): both networks run in the same batched matrix products, with separate weights.
Acting greedily computes the theta half only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)
from torch import nn

from mrtanav.policies.heads import add_output_heads, orthogonal, output_heads, policy_logits
from mrtanav.policies.networks import (
    CONV1_K,
    CONV1_S,
    CONV2_K,
    CONV2_S,
    CONV_CH,
    TRUNK_WIDTH,
    conv_out_len,
    paired_conv_laser,
)
from mrtanav.utils.config import spec

OCCUPIED = 0.25 / 3.5355  # normalised distance under which another robot holds a goal (radius 0.2 m + margin)


@dataclass(frozen=True)
class SetNetworkConfig:
    """Widths of the any-N network."""

    laser_width: int = spec(128, range=(1, 4096), doc="Linear after the convolutions (paper: 128)")
    width: int = spec(64, range=(4, 1024), doc="d: goal-token width")


def goal_features(frames: torch.Tensor) -> torch.Tensor:
    """Goal frames (..., q, 2, G) -> per-goal features (..., G, 2q + 3) (see the module doc)."""
    d, h = frames[..., 0, :], frames[..., 1, :]  # (..., q, G)
    d_now, h_now = d[..., -1, :], h[..., -1, :]
    extra = torch.stack((torch.cos(math.pi * h_now), torch.sin(math.pi * h_now), torch.log(d_now + 0.05)), -2)
    return torch.cat((d, h, extra), -2).transpose(-1, -2)


class SetActorCritic(nn.Module):
    """pi_theta and V_phi over goal tokens (module doc) for ``q`` frames, ``beams`` beams and ``K``
    classes per head; N and G are read from each observation.

    ``forward(obs)`` takes flat observations (M, ...) of one team size and returns logits
    (M, 2, K) and values (M,); ``actor_logits(obs)`` computes the logits alone.
    """

    kind = "set"

    def __init__(self, q: int, beams: int, K: int, cfg: SetNetworkConfig | None = None, seed: int = 0):
        super().__init__()
        cfg = cfg or SetNetworkConfig()
        self.q, self.beams, self.K, self.cfg = q, beams, K, cfg
        self.L1 = conv_out_len(beams, CONV1_K, CONV1_S)
        self.L2 = conv_out_len(self.L1, CONV2_K, CONV2_S)
        if self.L2 < 1:
            raise ValueError(f"{beams} lidar beams are too few for the two convolutions")
        d, f, lw = cfg.width, 2 * q + 3, cfg.laser_width
        relu_gain, lin_gain = math.sqrt(2), 1.0
        shapes = {  # name: (in, out, gain, bias); stored as (2, in, out) and (2, 1, out)
            "conv1": (q * CONV1_K, CONV_CH, relu_gain, True), "conv2": (CONV_CH * CONV2_K, CONV_CH, relu_gain, True),
            "laser_fc": (CONV_CH * self.L2, lw, relu_gain, True),
            "pair_fc": (2 * f, d, relu_gain, True), "token_fc": (f + 3 + 2 * d, d, relu_gain, True),
            "att_q": (d, d, lin_gain, False), "att_k": (d, d, lin_gain, False), "att_v": (d, d, lin_gain, False),
            "att_o": (d, d, lin_gain, False), "ff1": (d, 2 * d, relu_gain, True), "ff2": (2 * d, d, lin_gain, True),
            "query_fc": (lw + 3, d, lin_gain, False), "pool_k": (d, d, lin_gain, False),
            "trunk_fc": (lw + 2 * d + 3, TRUNK_WIDTH, relu_gain, True),
        }
        gen = torch.Generator().manual_seed(seed)
        for name, (n_in, n_out, gain, bias) in shapes.items():
            w = torch.stack([orthogonal((n_out, n_in), gain, gen).T for _ in range(2)])
            self.register_parameter(f"{name}_weight", nn.Parameter(w))
            if bias:
                self.register_parameter(f"{name}_bias", nn.Parameter(torch.zeros(2, 1, n_out)))
        add_output_heads(self, TRUNK_WIDTH, K, gen)

    # ------------------------------------------------------------------ layers
    def _lin(self, name: str, x: torch.Tensor, nets: slice) -> torch.Tensor:
        """x (S, ..., in) -> (S, ..., out) with the weights of networks ``nets`` (S of them)."""
        w = getattr(self, f"{name}_weight")[nets]
        shape = x.shape
        y = torch.bmm(x.reshape(shape[0], -1, shape[-1]), w)
        b = getattr(self, f"{name}_bias", None)
        if b is not None:
            y = y + b[nets]
        return y.view(*shape[:-1], w.shape[-1])

    def _attend(self, query: torch.Tensor, keys: torch.Tensor, values: torch.Tensor) -> torch.Tensor:
        """Scaled dot-product attention: query (S, M, A, d), keys / values (S, M, G, d)."""
        score = torch.matmul(query, keys.transpose(-1, -2)) / math.sqrt(keys.shape[-1])
        return torch.matmul(torch.softmax(score, -1), values)

    PAIR_CHUNK = 1 << 19  # elements of u per block in inference (2 MB in float32: stays in the CPU's caches)

    def _pair_pool(self, x: torch.Tensor, y: torch.Tensor, nets: slice) -> torch.Tensor:
        """[max_j u_jk, mean_j u_jk] (S, M, G, 2d) from x (M, G, f) and y (M, N-1, G, f).

        W_u [x_jk, x_k] is split as W_y x_jk + (W_x x_k + b_u), so robot i's own term is computed
        once per goal instead of once per (other robot, goal); same maths, float rounding apart.
        u holds M (N-1) G d numbers (65 M at 32 envs x N = 32), so with no autograd (acting,
        rollouts) it is built, rectified and pooled in blocks of robots of about ``PAIR_CHUNK``
        numbers that stay in the caches, in place (measured 3.4x faster than one pass over the
        whole tensor at N = 32, one thread); with autograd or while tracing for export, in one pass.
        """
        w = self.pair_fc_weight[nets]  # (S, 2f, d)
        f, m, n1, g = x.shape[-1], *y.shape[:3]
        s, d = w.shape[0], w.shape[-1]
        own = torch.baddbmm(self.pair_fc_bias[nets], x.reshape(1, m * g, f).expand(s, -1, -1), w[:, f:])
        own = own.view(s, m, 1, g, d)
        w_y = w[:, :f]
        if torch.is_grad_enabled() or torch.jit.is_tracing() or torch.onnx.is_in_onnx_export():
            u = F.relu(torch.bmm(y.reshape(1, -1, f).expand(s, -1, -1), w_y).view(s, m, n1, g, d) + own)
            return torch.cat((u.amax(2), u.mean(2)), -1)
        out = x.new_empty(s, m, g, 2 * d)
        rows = max(1, self.PAIR_CHUNK // max(1, n1 * g * d))
        for a in range(0, m, rows):  # blocks of robots (cache blocking), not one iteration per robot
            yb = y[a:a + rows]
            u = torch.bmm(yb.reshape(1, -1, f).expand(s, -1, -1), w_y).view(s, yb.shape[0], n1, g, d)
            u = u.add_(own[:, a:a + rows]).relu_()
            out[:, a:a + rows, :, :d] = u.amax(2)
            out[:, a:a + rows, :, d:] = u.sum(2).div_(n1)
        return out

    def trunk(self, obs: dict[str, torch.Tensor], nets: slice = slice(0, 2)) -> torch.Tensor:
        """Hidden features (S, M, 256) of networks ``nets`` (default both: 0 = theta, 1 = phi)."""
        s = len(range(2)[nets])
        o_e, o_l, aux = obs["o_e"], obs["o_l"], obs["o_aux"]
        m = o_l.shape[0]
        x = goal_features(o_e)  # (M, G, f)
        g = x.shape[1]
        if "o_o" in obs and obs["o_o"].shape[1] > 0:
            pooled = self._pair_pool(x, goal_features(obs["o_o"]), nets)  # (S, M, G, 2d)
            nearest = obs["o_o"][:, :, -1, 0, :].amin(1)  # (M, G): the closest other robot's distance
            mine = o_e[:, -1, 0, :]
            held = torch.stack((nearest, (nearest < OCCUPIED).to(x.dtype), mine - nearest), -1)  # (M, G, 3)
        else:
            pooled = x.new_zeros(s, m, g, 2 * self.cfg.width)
            held = x.new_zeros(m, g, 3)
        xs = torch.cat((x, held), -1).unsqueeze(0).expand(s, m, g, x.shape[-1] + 3)
        t = F.relu(self._lin("token_fc", torch.cat((xs, pooled), -1), nets))  # (S, M, G, d)
        t = t + self._lin("att_o", self._attend(self._lin("att_q", t, nets), self._lin("att_k", t, nets),
                                                 self._lin("att_v", t, nets)), nets)
        t = t + self._lin("ff2", F.relu(self._lin("ff1", t, nets)), nets)
        laser = paired_conv_laser(self, o_l, nets)  # (S, M, lw)
        auxs = aux.unsqueeze(0).expand(s, *aux.shape)
        ego = torch.cat((laser, auxs), -1)
        e = self._lin("query_fc", ego, nets).unsqueeze(2)  # (S, M, 1, d)
        c = self._attend(e, self._lin("pool_k", t, nets), t).squeeze(2)  # (S, M, d)
        h = torch.cat((laser, c, t.amax(2), auxs), -1)
        return F.relu(self._lin("trunk_fc", h, nets))

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits (M, 2, K) of the two softmax heads and values (M,)."""
        return output_heads(self, self.trunk(obs))

    def actor_logits(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """pi_theta's logits (M, 2, K) alone (the value network phi is not run)."""
        return policy_logits(self, self.trunk(obs, slice(0, 1))[0])

    def describe(self) -> dict:
        return {"kind": self.kind, "q": self.q, "beams": self.beams, "K": self.K,
                "network": {"laser_width": self.cfg.laser_width, "width": self.cfg.width}}
