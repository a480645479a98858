"""The clipped PPO objective (Alg. 1 lines 20-27) on a tiny hand-made batch."""

import math

import pytest
import torch

from mrtanav.train.ppo import explained_variance, ppo_loss


def test_clipped_loss_by_hand():
    # ratios 1.5, 0.5, 1.0; advantages 1, -1, 2; eps 0.2
    #   min(1.5, 1.2) = 1.2; min(-0.5, -0.8) = -0.8; min(2, 2) = 2  -> L_clip = 2.4 / 3 = 0.8
    # values 0, 1, 2 vs returns 1, 1, 0 -> L_v = (1 + 0 + 4) / 3;  entropy mean = 2
    log_prob = torch.log(torch.tensor([1.5, 0.5, 1.0])).requires_grad_(True)
    parts = ppo_loss(log_prob, torch.zeros(3), torch.tensor([1.0, -1.0, 2.0]),
                     torch.tensor([0.0, 1.0, 2.0]), torch.tensor([1.0, 1.0, 0.0]), torch.tensor([1.0, 2.0, 3.0]),
                     clip_eps=0.2, c1=0.5, c2=0.1)
    assert parts.policy_loss.item() == pytest.approx(-0.8)
    assert parts.value_loss.item() == pytest.approx(5 / 3)
    assert parts.entropy.item() == pytest.approx(2.0)
    assert parts.loss.item() == pytest.approx(-(0.8 - 0.5 * 5 / 3 + 0.1 * 2.0))
    assert parts.clip_fraction.item() == pytest.approx(2 / 3)
    kl = ((0.5 - math.log(1.5)) + (-0.5 - math.log(0.5)) + 0.0) / 3
    assert parts.approx_kl.item() == pytest.approx(kl)
    parts.loss.backward()
    # clipped samples carry no policy gradient; the unclipped one: -ratio * A / 3 = -2/3
    assert log_prob.grad.tolist() == pytest.approx([0.0, 0.0, -2 / 3])


def test_value_gradient_and_entropy_sign():
    value = torch.tensor([0.0, 1.0, 2.0], requires_grad=True)
    entropy = torch.tensor([1.0, 2.0, 3.0], requires_grad=True)
    parts = ppo_loss(torch.zeros(3), torch.zeros(3), torch.zeros(3), value, torch.tensor([1.0, 1.0, 0.0]),
                     entropy, clip_eps=0.2, c1=5.0, c2=0.01)
    parts.loss.backward()
    # d(c1 * mean((R - V)^2))/dV = -2 c1 (R - V) / 3
    assert value.grad.tolist() == pytest.approx([-10 / 3, 0.0, 20 / 3])
    assert entropy.grad.tolist() == pytest.approx([-0.01 / 3] * 3)  # entropy is maximised


def test_explained_variance():
    y = torch.tensor([1.0, 2.0, 3.0, 4.0])
    assert explained_variance(y, y) == pytest.approx(1.0)
    assert explained_variance(torch.full((4,), 2.5), y) == pytest.approx(0.0)
