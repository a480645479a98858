"""mrtanav.results.reproduce (tools/reproduce_row.py): the comparison of one eval with a row's pooled CIs, by hand."""

from pathlib import Path

import pytest

from mrtanav.results import reproduce

ROOT = Path(__file__).resolve().parents[2]


def _tool():
    return reproduce


def test_inside_and_outside_the_pooled_intervals():
    tool = _tool()
    row = {k: 1.0 for k in tool.METRICS} | {f"{k}_ci95": [0.5, 1.5] for k in tool.METRICS}
    result = {k: 1.2 for k in tool.METRICS} | {"tai": 1.5, "success_rate": 0.49}
    out = tool.compare(result, row)
    assert out["tai"]["inside"] and out["makespan_s"]["inside"]  # the bound itself counts as inside
    assert not out["success_rate"]["inside"] and out["success_rate"]["card_ci95"] == [0.5, 1.5]


def test_the_shipped_scale_16_row_is_found_and_a_missing_one_is_refused():
    tool = _tool()
    row, summary = tool.card_row("any-n-v1", "scale-16")
    assert all(f"{k}_ci95" in row for k in tool.METRICS) and summary["num_envs"] > 0
    with pytest.raises(ValueError, match="no row for 'nobody'"):
        tool.card_row("nobody", "scale-16")
    with pytest.raises(ValueError, match="not found"):
        tool.card_row("any-n-v1", "scale-999")
