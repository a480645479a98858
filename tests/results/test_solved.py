"""mrtanav.results.solved (tools/solved_rerender.py): every committed result shows solved next to success, from the
episodes kept (docs/metrics.md), and only the new keys / column were added."""

import json
from pathlib import Path

import pytest

from mrtanav.results import solved
from tests.mdtable import parse_table

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results"


def _tool():
    return solved


def test_new_keys_go_right_after_success():
    tool = _tool()
    row = tool.not_kept({"success_rate": 0.5, "success_rate_ci95": [0.4, 0.6], "collision_pct": 1.0})
    assert list(row) == ["success_rate", "success_rate_ci95", "solved_rate", "solved_rate_ci95", "solved_rate_na",
                         "collision_pct"]
    assert row["solved_rate"] is None and row["solved_rate_na"] == "n/a: episodes not kept"
    assert tool.not_kept({"success_rate": 1.0, "solved_rate": 0.9}) == {"success_rate": 1.0, "solved_rate": 0.9}


def test_kept_episodes_give_solved_with_its_ci():
    """Each eval-* folder keeps episodes.csv: solved is computed and, on these simulator logs, is
    1 - collisions - time-outs (docs/metrics.md)."""
    for path in sorted(RESULTS.glob("eval-*/results.json")):
        r = json.loads(path.read_text())
        keys = list(r)
        assert keys[keys.index("success_rate_ci95") + 1:][:2] == ["solved_rate", "solved_rate_ci95"], path
        assert 100 * r["solved_rate"] == pytest.approx(100 - r["collision_pct"] - r["timeout_pct"]), path
        lo, hi = r["solved_rate_ci95"]
        assert lo <= r["solved_rate"] <= hi


def test_comparisons_say_why_solved_is_missing():
    tool = _tool()
    s = json.loads((RESULTS / "comparison" / "summary.json").read_text())
    assert all(m["solved_rate"] is None and m["solved_rate_na"] == tool.NA for m in s["methods"])
    rows = parse_table((RESULTS / "comparison" / "table.md").read_text().split("\n\n")[2])
    headings = list(rows[0])
    assert headings[headings.index("success %") + 1] == "solved %"
    assert rows[0]["solved %"] == tool.NA and rows[-1]["solved %"] == "-"  # the paper's row: not published


@pytest.mark.slow
def test_every_committed_result_is_up_to_date():
    """What ``python tools/solved_rerender.py --check`` checks: recomputed from episodes.csv (the
    stored count metrics and CIs must match it) and re-rendered, nothing differs."""
    tool = _tool()
    stale = tool.stale(tool.plan())
    assert not stale, f"run python tools/solved_rerender.py: {stale}"
