"""tools/shield_label_veto.py: the counts of a short shielded run are consistent, and a test seed is refused."""

import pytest

from tests.scripts import load_script


def test_counts_are_consistent_and_test_seeds_refused():
    tool = load_script("tools/shield_label_veto.py")
    r = tool.measure("random", "scale-4", steps=20, num_envs=4, seed=12345)
    assert r["acting"] > 0
    assert 0 <= r["label_vetoed_there"] <= min(r["label_vetoed"], r["first_choice_vetoed"]) <= r["acting"]
    assert r["first_choice_vetoed"] > 0  # the random policy is vetoed now and then: the count is not vacuous
    assert r["label_vetoed_share"] == r["label_vetoed"] / r["acting"]
    with pytest.raises(ValueError, match="seed"):
        tool.measure("random", "scale-4", steps=1, num_envs=1, seed=0)
