"""Goal pre-assignment modes give the known optimum on hand-made cases and match an exhaustive
enumeration of every injective assignment (the oracle, N <= 7)."""

import itertools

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


def _enumerate(cost):
    """Oracle: (min total, min max) over every injective robot -> goal map of one (N, G) matrix."""
    n, g = cost.shape
    perms = torch.tensor(list(itertools.permutations(range(g), n)))
    picked = cost[torch.arange(n), perms]  # (P, N)
    return picked.sum(-1).min(), picked.max(-1).values.min()


@pytest.mark.parametrize("n, g", [(1, 3), (3, 3), (4, 6), (6, 6), (7, 7), (5, 7)])
def test_exact_modes_match_the_enumeration_oracle(n, g):
    gen = torch.Generator().manual_seed(10 * n + g)
    cost = torch.rand(12, n, g, generator=gen, dtype=torch.float64) * 5
    cost[0] = cost[0].round()  # many ties: the bottleneck's tie-break must still be exact
    for mode in ("hungarian", "minmax"):
        a = assign_goals(cost, mode)
        assert all(len(set(row.tolist())) == n for row in a)  # distinct goals
        picked = torch.gather(cost, 2, a.unsqueeze(-1)).squeeze(-1)
        for e in range(cost.shape[0]):
            best_total, best_max = _enumerate(cost[e])
            if mode == "hungarian":
                assert picked[e].sum() == pytest.approx(float(best_total), abs=1e-9)
            else:
                assert picked[e].max() == pytest.approx(float(best_max), abs=1e-9)
                # among the bottleneck-optimal maps, the least total
                n_, g_ = cost[e].shape
                perms = torch.tensor(list(itertools.permutations(range(g_), n_)))
                legs = cost[e][torch.arange(n_), perms]
                ok = legs.max(-1).values <= best_max + 1e-9
                assert picked[e].sum() == pytest.approx(float(legs.sum(-1)[ok].min()), abs=1e-9)


def test_exact_assignment_scales_to_32_robots():
    gen = torch.Generator().manual_seed(0)
    cost = torch.rand(4, 32, 40, generator=gen)
    for mode in ("hungarian", "minmax"):
        a = assign_goals(cost, mode)
        assert a.shape == (4, 32) and all(len(set(row.tolist())) == 32 for row in a)
    h = torch.gather(cost, 2, assign_goals(cost, "hungarian").unsqueeze(-1)).squeeze(-1)
    m = torch.gather(cost, 2, assign_goals(cost, "minmax").unsqueeze(-1)).squeeze(-1)
    gr = torch.gather(cost, 2, assign_goals(cost, "greedy").unsqueeze(-1)).squeeze(-1)
    assert (h.sum(-1) <= gr.sum(-1) + 1e-6).all() and (m.amax(-1) <= h.amax(-1) + 1e-6).all()
    with pytest.raises(ValueError, match="finite"):
        assign_goals(torch.full((1, 2, 2), float("nan")), "hungarian")
