"""The grid distance fields: the sliced sweeps with early exit equal the first relaxation bit for bit."""

from __future__ import annotations

import math

import pytest
import torch

from mrtanav.policies.planner import distance_fields, relax_reference


def test_an_open_grid_by_hand():
    d = distance_fields(torch.ones(1, 3, 3, dtype=torch.bool), torch.tensor([[1, 1]]))[0]
    s2 = torch.tensor(math.sqrt(2), dtype=torch.float32).item()
    assert d.tolist() == [[s2, 1.0, s2], [1.0, 0.0, 1.0], [s2, 1.0, s2]]


def test_a_walled_in_goal_and_an_unreachable_pocket():
    free = torch.ones(1, 5, 5, dtype=torch.bool)
    free[0, :, 2] = False  # a full wall down the middle column
    free[0, 0, 0] = False  # the goal cell itself blocked: it still counts as free
    d = distance_fields(free, torch.tensor([[0, 0]]))[0]
    assert d[0, 0] == 0.0 and d[0, 1] == 1.0 and d[1, 0] == 1.0
    assert torch.isinf(d[:, 2:]).all()  # behind the wall, and the wall itself
    assert d[4, 1].item() == pytest.approx(3 + math.sqrt(2), rel=1e-6)


@pytest.mark.parametrize("density", [0.0, 0.15, 0.35])
def test_equals_the_reference_relaxation_bit_for_bit(density):
    g = torch.Generator().manual_seed(int(density * 100))
    e, h, w = 12, 37, 29  # fields of very different path lengths: some leave the sweeps early
    free = torch.rand(e, h, w, generator=g) >= density
    free[: e // 2, :, w // 2] = False  # half of them cut in two by a wall with one gap
    free[: e // 2, h // 3, w // 2] = True
    goal = torch.stack((torch.randint(0, h, (e,), generator=g), torch.randint(0, w, (e,), generator=g)), -1)
    ref = relax_reference(free, goal)
    out = distance_fields(free, goal)
    assert torch.equal(out, ref)
    assert torch.isfinite(out).any() and (out[torch.isfinite(out)] > 0).any()


def test_one_field_and_a_grid_of_one_row():
    free = torch.ones(1, 1, 6, dtype=torch.bool)
    assert distance_fields(free, torch.tensor([[0, 2]]))[0, 0].tolist() == [2.0, 1.0, 0.0, 1.0, 2.0, 3.0]
