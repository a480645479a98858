"""The output heads shared by the policy networks, and the orthogonal initialisation they use.

pi_theta ends in two K-way softmax heads (linear and angular velocity class, Eq. 3-4) read from
the theta half of the trunk's features, V_phi in one value read from the phi half. The heads are
parameters of the network itself, named ``policy_head_weight`` (width, 2K: linear | angular),
``policy_head_bias`` (2K), ``value_head_weight`` (width, 1) and ``value_head_bias`` (1), so
that a checkpoint's state_dict keys are the network's own. Initialisation (authors' code):
orthogonal with gain 0.01 for the policy heads and 1 for the value head; zero biases.
"""

from __future__ import annotations

import torch
from torch import nn


def orthogonal(shape_out_in: tuple[int, int], gain: float, gen: torch.Generator) -> torch.Tensor:
    """Orthogonal (out, in) matrix with ``gain`` (``nn.init.orthogonal_``, seeded by ``gen``)."""
    return nn.init.orthogonal_(torch.empty(shape_out_in), gain=gain, generator=gen)


def add_output_heads(net: nn.Module, width: int, K: int, gen: torch.Generator) -> None:
    """Register the policy heads (two K-way) and the value head on ``net``, reading ``width``
    trunk features; the weights are drawn from ``gen`` (policy heads first, then the value head)."""
    net.register_parameter("policy_head_weight", nn.Parameter(torch.cat(
        [orthogonal((K, width), 0.01, gen).T for _ in range(2)], 1)))  # (width, 2K): linear | angular
    net.register_parameter("policy_head_bias", nn.Parameter(torch.zeros(2 * K)))
    net.register_parameter("value_head_weight", nn.Parameter(orthogonal((1, width), 1.0, gen).T))  # (width, 1)
    net.register_parameter("value_head_bias", nn.Parameter(torch.zeros(1)))


def policy_logits(net: nn.Module, h: torch.Tensor) -> torch.Tensor:
    """Logits (M, 2, K) of the two softmax heads of ``net`` from pi_theta's features ``h`` (M, width)."""
    return torch.addmm(net.policy_head_bias, h, net.policy_head_weight).view(-1, 2, net.K)


def state_value(net: nn.Module, h: torch.Tensor) -> torch.Tensor:
    """Values (M,) of ``net``'s value head from V_phi's features ``h`` (M, width)."""
    return torch.addmm(net.value_head_bias, h, net.value_head_weight).squeeze(-1)


def output_heads(net: nn.Module, h: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Logits (M, 2, K) and values (M,) from both networks' features ``h`` (2, M, width): 0 = theta, 1 = phi."""
    return policy_logits(net, h[0]), state_value(net, h[1])
