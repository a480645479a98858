"""mrtanav.results.shipping: the time to quality, recomputed from the committed quick evaluations,
is the committed one; the paper's level needs the time-outs too (rows by hand)."""

from mrtanav.results import shipping
from mrtanav.results.records import read_json
from mrtanav.results.shipped import level_text
from mrtanav.results.targets import ACCEPTANCE_TARGETS, PAPER_LEVEL


def test_retime_gives_the_committed_summary():
    assert shipping.retime() == read_json(shipping.RESULTS / "summary.json")


def test_first_time_at_the_papers_level_counts_timeouts():
    rows = [{"iteration": "10", "robot_steps": "100", "wall_time_s": "5.5", "tai": "1.0", "collision_pct": "8.9",
             "timeout_pct": "37.8"},
            {"iteration": "20", "robot_steps": "200", "wall_time_s": "9.0", "tai": "0.926", "collision_pct": "8.955",
             "timeout_pct": "0.746"}]
    assert shipping.first_time(rows, PAPER_LEVEL) == {"iteration": 20, "robot_steps": 200, "wall_time_s": 9.0}
    assert shipping.first_time(rows, ACCEPTANCE_TARGETS) is None
    assert level_text(PAPER_LEVEL) == "TAI >= 0.926, collisions <= 8.955% and timeouts <= 0.746%"
