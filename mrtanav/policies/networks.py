"""The paper's policy network pi_theta and value network V_phi (Sec. 4.3, Fig. 1-2).

Both networks have the same trunk with separate weights:

* o_l (q, beams), the q lidar frames as channels -> Conv1d(q -> 32, k 5, s 2) -> Conv1d(32 -> 32,
  k 3, s 2) -> flatten -> Linear(laser_width) (128 in the paper, 256 in the authors' code);
* o_o (N-1, q, 2, G) -> per other robot a Linear(q*2*G -> 32) with shared weights -> flatten;
* o_e (q, 2, G) -> flatten; o_aux (3,) passed through;
* concat -> Linear(256); ReLU after every hidden layer;
* pi_theta: two K-way heads (linear, angular) giving logits of the softmax; V_phi: Linear(1).

The two trunks are evaluated together: every trunk weight carries a leading dimension of 2
(index 0 = policy network theta, index 1 = value network phi) and is applied with batched matrix
products (one kernel per layer for both networks, which matters most on a GPU). The
convolutions are written as matrix products over strided windows (conv 1 by im2col, conv 2 by
splitting its stride-2, width-3 kernel into the "pair" of inputs 2j, 2j+1 and the next input
2j+2): the same arithmetic as ``nn.Conv1d`` (tested against ``torch.nn.functional.conv1d``). On a
2-core CPU this measures about as fast as a straightforward ``nn.Conv1d`` version
(``benchmarks/train_throughput.py``). The laser features are flattened position-major rather
than channel-major; that is a fixed permutation of the Linear layer's input and changes nothing.

Initialisation (authors' code): orthogonal with gain sqrt(2) for hidden layers, 0.01 for the
policy heads, 1 for the value head; zero biases (the heads: :mod:`mrtanav.policies.heads`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)
from torch import nn

from mrtanav.policies.heads import add_output_heads, orthogonal, output_heads
from mrtanav.utils.config import spec

CONV1_K, CONV1_S, CONV2_K, CONV2_S, CONV_CH = 5, 2, 3, 2, 32
OTHER_WIDTH, TRUNK_WIDTH = 32, 256


@dataclass(frozen=True)
class NetworkConfig:
    """Network widths that the paper leaves open or that differ from the authors' code."""

    laser_width: int = spec(128, range=(1, 4096), doc="Linear after the convolutions: 128 paper, 256 code")


def conv_out_len(length: int, k: int, s: int) -> int:
    return (length - k) // s + 1


def paired_conv_laser(net: nn.Module, o_l: torch.Tensor, nets: slice = slice(0, 2)) -> torch.Tensor:
    """o_l (M, q, beams) -> laser features (S, M, laser_width) of networks ``nets`` of ``net``
    (default both: S = 2).

    ``net`` holds ``conv1_*``, ``conv2_*`` and ``laser_fc_*`` weights with a leading dimension 2
    (theta, phi) and the conv output lengths ``L1``, ``L2`` (see the module doc for the layout).
    """
    m, L1, L2 = o_l.shape[0], net.L1, net.L2
    w1, w2, w3 = net.conv1_weight[nets], net.conv2_weight[nets], net.laser_fc_weight[nets]
    s = w1.shape[0]
    x = o_l.transpose(1, 2)  # (M, beams, q): position-major windows
    span = CONV1_S * (L1 - 1) + 1
    win = torch.cat([x[:, k:k + span:CONV1_S] for k in range(CONV1_K)], -1).reshape(1, m * L1, -1)
    h1 = F.relu(torch.baddbmm(net.conv1_bias[nets], win.expand(s, -1, -1), w1))  # (S, M*L1, 32)
    # conv 2 (k 3, s 2): out_j = [h_2j, h_2j+1] @ W[0:2] + h_2j+2 @ W[2]
    if L1 % 2:  # pad one position so that inputs pair up (the padded pair is never read)
        h1 = F.pad(h1.view(s, m, L1, CONV_CH), (0, 0, 0, 1)).view(s, -1, CONV_CH)
    pairs = h1.reshape(s, -1, 2 * CONV_CH)  # (S, M*P, 64), P = ceil(L1 / 2)
    za = torch.bmm(pairs, w2[:, :2 * CONV_CH]).view(s, m, -1, CONV_CH)
    zb = torch.bmm(pairs[..., :CONV_CH], w2[:, 2 * CONV_CH:]).view(s, m, -1, CONV_CH)
    h2 = F.relu(za[:, :, :L2] + zb[:, :, 1:L2 + 1] + net.conv2_bias[nets].unsqueeze(1))
    return F.relu(torch.baddbmm(net.laser_fc_bias[nets], h2.reshape(s, m, -1), w3))


class PaperActorCritic(nn.Module):
    """pi_theta and V_phi of Fig. 1-2 for ``n_robots`` robots, ``q`` frames, ``beams`` lidar beams
    and ``n_goals`` goals (default ``n_robots``, as the paper).

    ``forward(obs)`` takes flat observations (M, ...) and returns logits (M, 2, K) and values (M,).
    """

    def __init__(self, n_robots: int, q: int, beams: int, K: int, cfg: NetworkConfig | None = None,
                 seed: int = 0, n_goals: int | None = None):
        super().__init__()
        cfg = cfg or NetworkConfig()
        self.n_robots, self.q, self.beams, self.K, self.cfg = n_robots, q, beams, K, cfg
        self.n_goals = n_robots if n_goals is None else int(n_goals)  # G (the paper: G = N)
        self.L1 = conv_out_len(beams, CONV1_K, CONV1_S)
        self.L2 = conv_out_len(self.L1, CONV2_K, CONV2_S)
        if self.L2 < 1:
            raise ValueError(f"{beams} lidar beams are too few for the two convolutions")
        goal_in = q * 2 * self.n_goals  # one robot's goal frames: q x (distance, heading) x G goals
        trunk_in = cfg.laser_width + OTHER_WIDTH * (n_robots - 1) + goal_in + 3
        shapes = {  # (in, out) of every trunk layer; stored as (2, in, out)
            "conv1": (q * CONV1_K, CONV_CH), "conv2": (CONV_CH * CONV2_K, CONV_CH),
            "laser_fc": (CONV_CH * self.L2, cfg.laser_width), "other_fc": (goal_in, OTHER_WIDTH),
            "trunk_fc": (trunk_in, TRUNK_WIDTH),
        }
        gen = torch.Generator().manual_seed(seed)
        for name, (n_in, n_out) in shapes.items():
            w = torch.stack([orthogonal((n_out, n_in), math.sqrt(2), gen).T for _ in range(2)])
            self.register_parameter(f"{name}_weight", nn.Parameter(w))
            self.register_parameter(f"{name}_bias", nn.Parameter(torch.zeros(2, 1, n_out)))
        add_output_heads(self, TRUNK_WIDTH, K, gen)

    # ------------------------------------------------------------------ trunk
    def trunk(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Hidden features (2, M, 256): index 0 feeds pi_theta's heads, index 1 V_phi's."""
        m = obs["o_l"].shape[0]
        laser = paired_conv_laser(self, obs["o_l"])
        parts = [laser]
        if self.n_robots > 1:
            others = obs["o_o"].reshape(1, m * (self.n_robots - 1), -1).expand(2, -1, -1)
            o = F.relu(torch.baddbmm(self.other_fc_bias, others, self.other_fc_weight))
            parts.append(o.reshape(2, m, -1))
        parts.append(obs["o_e"].reshape(1, m, -1).expand(2, -1, -1))
        parts.append(obs["o_aux"].reshape(1, m, -1).expand(2, -1, -1))
        return F.relu(torch.baddbmm(self.trunk_fc_bias, torch.cat(parts, -1), self.trunk_fc_weight))

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits (M, 2, K) of the two softmax heads and values (M,)."""
        return output_heads(self, self.trunk(obs))

    def flops_per_sample(self, backward: bool = True) -> int:
        """Multiply-add FLOPs (2 per MAC) of one sample's forward (+ backward: 2x, except the
        first layer, whose input needs no gradient)."""
        macs = {name: getattr(self, f"{name}_weight").shape[1] * getattr(self, f"{name}_weight").shape[2] * 2
                for name in ("conv1", "conv2", "laser_fc", "other_fc", "trunk_fc")}
        macs["conv1"] *= self.L1
        macs["conv2"] *= self.L2
        macs["other_fc"] *= self.n_robots - 1
        heads = TRUNK_WIDTH * (2 * self.K + 1)
        fwd = sum(macs.values()) + heads
        if not backward:
            return 2 * fwd
        return 2 * (3 * fwd - macs["conv1"])
