"""mrtanav.results.targets: one ``meets`` for every op (boundaries by hand) and the target sets."""

import math

import pytest

from mrtanav.eval.paper_table import PAPER_TABLE3
from mrtanav.results import targets as tg
from mrtanav.results.targets import Target, first_met, meets_all, rules_of, targets_from_rules, verdict


@pytest.mark.parametrize("op, below, at, above", [(">=", False, True, True), ("<=", True, True, False),
                                                  (">", False, False, True), ("<", True, False, False)])
def test_meets_each_op_at_the_boundary(op, below, at, above):
    t = Target("tai", op, 0.5)
    assert (t.meets(0.499), t.meets(0.5), t.meets(0.501)) == (below, at, above)


def test_missing_or_nan_meets_nothing_and_bad_ops_are_refused():
    t = Target("collision_pct", "<=", 2.0)
    assert not t.meets(None) and not t.meets(math.nan) and not Target("tai", ">=", -1.0).meets(math.inf)
    with pytest.raises(ValueError, match="op '=>'"):
        Target("tai", "=>", 1.0)


def test_throughput_target_is_strict():
    """425 episodes / 2 h is Fan et al.'s: equalling it is not beating it."""
    t = next(t for t in tg.ACCEPTANCE_TARGETS if t.metric == "episodes_per_2h")
    assert (t.op, t.value) == (">", 425.0) and not t.meets(425.0) and t.meets(425.01)


def test_paper_level_is_the_papers_row_with_its_timeouts():
    row = PAPER_TABLE3["paper: ours (Elfakharany & Ismail)"]
    assert rules_of(tg.PAPER_LEVEL) == {"tai": (">=", row["tai"]), "collision_pct": ("<=", row["collision_pct"]),
                                     "timeout_pct": ("<=", row["timeout_pct"])}
    waits = {"tai": 1.0, "collision_pct": 0.0, "timeout_pct": 100.0}  # a policy that only waits
    assert not meets_all(waits, tg.PAPER_LEVEL)
    assert meets_all(row, tg.PAPER_LEVEL)  # the paper's own row is at its level (inclusive bounds)


def test_sweep_targets_are_the_acceptance_targets_without_throughput():
    assert tg.SWEEP_TARGETS == tuple(t for t in tg.ACCEPTANCE_TARGETS if t.metric != "episodes_per_2h")
    assert targets_from_rules(rules_of(tg.SWEEP_TARGETS)) == tg.SWEEP_TARGETS


def test_meets_all_first_met_worst_bound_and_verdict():
    rules = (Target("tai", ">=", 0.9), Target("collision_pct", "<", 2.0))
    rows = [{"tai": 0.95, "collision_pct": 2.0}, {"tai": 0.95}, {"tai": 0.9, "collision_pct": ""},
            {"tai": 0.9, "collision_pct": 1.99, "i": 3}]
    assert [meets_all(r, rules) for r in rows] == [False, False, False, True]
    assert first_met(rows, rules)["i"] == 3 and first_met(rows[:3], rules) is None
    assert rules[0].worst([0.8, 0.99]) == 0.8 and rules[1].worst([0.5, 3.0]) == 3.0
    assert [t.bound() for t in tg.ANY_N_TARGETS["scale-4"]] == [">= 98%", "<= 1.5%", ">= 0.98", "<= 1.2x"]
    assert (verdict(True), verdict(False), verdict(False, emphasis=False), verdict(None)) == (
        "met", "**missed**", "missed", "not run yet")
