"""Goal pre-assignment modes give the known optimum on hand-made cases."""

import pytest
import torch

from mrtanav.env.assignment import assign_goals, distance_costs


def test_two_robots_hand_made():
    # robot 0 is 1 from goal 0 and 2 from goal 1; robot 1 is 1.5 from goal 0 and 10 from goal 1
    cost = torch.tensor([[[1.0, 2.0], [1.5, 10.0]]])
    assert assign_goals(cost, "index").tolist() == [[0, 1]]  # total 11, worst 10
    assert assign_goals(cost, "hungarian").tolist() == [[1, 0]]  # total 3.5
    assert assign_goals(cost, "minmax").tolist() == [[1, 0]]  # worst 2
    assert assign_goals(cost, "greedy").tolist() == [[0, 1]]  # takes the cheapest pair (1.0) first


def test_minmax_differs_from_total_cost():
    # 3 robots: minimum total (1 + 1 + 7 = 9) has a worst leg of 7; the bottleneck optimum
    # (4 + 4 + 4 = 12) keeps every leg at 4
    cost = torch.tensor([[[1.0, 4.0, 9.0], [9.0, 1.0, 4.0], [4.0, 9.0, 7.0]]])
    assert assign_goals(cost, "hungarian").tolist() == [[0, 1, 2]]
    assert assign_goals(cost, "minmax").tolist() == [[1, 2, 0]]


def test_batched_permutations_and_bad_input():
    g = torch.Generator().manual_seed(0)
    cost = torch.rand(64, 4, 4, generator=g)
    for mode in ("index", "hungarian", "minmax", "greedy"):
        a = assign_goals(cost, mode)
        assert (a.sort(-1).values == torch.arange(4)).all(), mode  # a permutation per env
    total = lambda a: torch.gather(cost, 2, a.unsqueeze(-1)).squeeze(-1).sum(-1)  # noqa: E731
    assert (total(assign_goals(cost, "hungarian")) <= total(assign_goals(cost, "greedy")) + 1e-6).all()
    with pytest.raises(ValueError, match="not one of"):
        assign_goals(cost, "auction")
    with pytest.raises(ValueError, match="shape"):
        assign_goals(torch.rand(2, 4, 3), "index")  # fewer goals than robots


def test_distance_costs():
    starts = torch.tensor([[[0.0, 0.0, 1.0], [3.0, 0.0, 0.0]]])
    goals = torch.tensor([[[0.0, 4.0], [3.0, 4.0]]])
    assert distance_costs(starts, goals).tolist() == [[[4.0, 5.0], [5.0, 4.0]]]
