"""The output heads shared by the paper's and the any-N network: names, initialisation, arithmetic."""

from pathlib import Path

import pytest
import torch
from safetensors.torch import load_file
from torch import nn

from mrtanav.policies.heads import add_output_heads, output_heads, policy_logits, state_value
from mrtanav.policies.networks import PaperActorCritic
from mrtanav.policies.set_network import SetActorCritic

PRETRAINED = Path(__file__).resolve().parents[2] / "mrtanav" / "pretrained"
HEADS = ["policy_head_weight", "policy_head_bias", "value_head_weight", "value_head_bias"]


def _obs(m, n=3, g=4, q=2, beams=41, seed=0):
    gen = torch.Generator().manual_seed(seed)
    return {"o_l": torch.rand(m, q, beams, generator=gen), "o_o": torch.rand(m, n - 1, q, 2, g, generator=gen),
            "o_e": torch.rand(m, q, 2, g, generator=gen), "o_aux": torch.rand(m, 3, generator=gen)}


def test_heads_are_the_networks_own_parameters_in_order():
    net = nn.Module()
    net.K = 5
    add_output_heads(net, 8, 5, torch.Generator().manual_seed(0))
    assert [n for n, _ in net.named_parameters()] == HEADS  # the checkpoint keys, unprefixed
    assert [tuple(p.shape) for p in net.parameters()] == [(8, 10), (10,), (8, 1), (1,)]
    w = net.policy_head_weight.double()
    for k in range(2):  # each head: orthonormal rows scaled by 0.01
        rows = w[:, 5 * k:5 * (k + 1)].T
        torch.testing.assert_close(rows @ rows.T, 1e-4 * torch.eye(5, dtype=torch.float64), atol=1e-9, rtol=0)
    assert abs(net.value_head_weight.norm().item() - 1.0) < 1e-6
    assert torch.count_nonzero(net.policy_head_bias) == 0 and torch.count_nonzero(net.value_head_bias) == 0
    h = torch.rand(2, 3, 8, generator=torch.Generator().manual_seed(1))
    logits, value = output_heads(net, h)
    assert torch.equal(logits, (h[0] @ net.policy_head_weight).view(3, 2, 5))
    assert torch.equal(value, (h[1] @ net.value_head_weight).squeeze(-1))


@pytest.mark.parametrize("make", [lambda: PaperActorCritic(3, 2, 41, 7, seed=4, n_goals=4),
                                  lambda: SetActorCritic(2, 41, 7, seed=4)])
def test_networks_end_in_the_shared_heads(make):
    net = make()
    obs = _obs(5)
    h = net.trunk(obs)
    logits, value = net(obs)
    assert torch.equal(logits, policy_logits(net, h[0])) and logits.shape == (5, 2, 7)
    assert torch.equal(value, state_value(net, h[1])) and value.shape == (5,)
    assert list(net.state_dict())[-4:] == HEADS


@pytest.mark.parametrize("folder", ["", "any-n-v1", "any-n"])
def test_pretrained_checkpoints_hold_the_head_keys(folder):
    """The bundled checkpoints keep loading: their head tensors are stored under these names."""
    tensors = load_file(PRETRAINED / folder / "policy.safetensors")
    assert all(any(k.endswith(name) for k in tensors) for name in HEADS)
