"""The shipped policy loads, holds its model card's level on a short seeded paper-test run (its
card: success 99.9-100%, collisions 0-0.14%, TAI 1.0 over 2 h x 3 seeds), and beats random."""

import pytest

from mrtanav.eval.run import evaluate
from mrtanav.pretrained import MODEL_CARD, POLICY_FILE


@pytest.mark.slow
def test_shipped_policy_beats_random():
    assert POLICY_FILE.is_file(), f"no shipped policy at {POLICY_FILE}"
    assert MODEL_CARD.is_file()
    trained = evaluate("pretrained", "paper-test", 0.3, None, num_envs=16, seed=0)
    rand = evaluate("random", "paper-test", 0.3, None, num_envs=16, seed=0)
    print(f"\nshipped policy: success {trained['success_rate']:.2f}, collisions {trained['collision_pct']:.1f}%, "
          f"TAI {trained['tai']:.3f} over {trained['episodes']} episodes; random: success "
          f"{rand['success_rate']:.2f}, collisions {rand['collision_pct']:.1f}%")
    assert trained["method"] == "pretrained" and trained["n_goals_input"] == 2
    assert trained["episodes"] >= 80
    assert trained["success_rate"] >= 0.95 and trained["collision_pct"] <= 2.0 and trained["tai"] >= 0.98
    assert trained["success_rate"] >= rand["success_rate"] + 0.5
    assert trained["collision_pct"] <= rand["collision_pct"] - 30
