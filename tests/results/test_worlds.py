"""mrtanav.results.worlds (tools/worlds_card.py): the worlds' targets judged on hand-made rows, and
the documents up to date."""

import json

from mrtanav.results import worlds

FAMILY = json.loads(worlds.FAMILY.read_text(encoding="utf-8"))


def _tool():
    return worlds


def _row(scen, method, success, coll=0.0, tai=1.0, timeouts=0.0):
    """A complete pooled row (a real one's keys) with these values."""
    return {**FAMILY["rows"][0], "scenario": scen, "method": method, "success_rate": success, "collision_pct": coll,
            "tai": tai, "timeout_pct": timeouts}


def _summary(scen, rows):
    return {"scenario": scen, "sim_hours_per_seed": 2.0, "seeds": [0, 1, 2], "num_envs": 32, "methods": rows,
            "per_seed": {}, "metrics": []}


def test_documents_are_up_to_date_with_their_files():
    tool = _tool()
    for path, text in tool.documents().items():
        assert text == path.read_text(encoding="utf-8"), "run python tools/worlds_card.py --write"


def test_checks_by_hand(tmp_path):
    tool = _tool()
    rows = [_row("clutter-4", "any-n-worlds", 0.96, 2.0, 0.98), _row("clutter-4-realistic", "any-n-worlds", 0.93),
            _row("movers-4", "any-n-worlds", 0.94, 3.5, 0.97), _row("warehouse-4", "any-n-worlds", 0.91, 6.0, 0.5, 5.0),
            _row("clutter-4", "long-hungarian", 0.97), _row("movers-4", "long-hungarian", 0.90),
            _row("clutter-4", "hungarian-orca", 0.99), _row("movers-4", "hungarian-orca", 0.80)]
    got = {(c["target"], c["row"]): c["ok"] for c in tool.checks({(r["scenario"], r["method"]): r for r in rows})}
    assert got[("success_rate", "clutter-4")] and got[("collision_pct", "clutter-4")] and got[("tai", "clutter-4")]
    assert got[("success_rate", "movers-4")] is False and got[("collision_pct", "movers-4")] is False
    assert got[("tai", "movers-4")] is True  # 0.97 >= 0.97
    assert got[("success_rate", "warehouse-4")] is True and got[("timeout_pct", "warehouse-4")] is True
    assert ("collision_pct", "warehouse-4") not in got  # the warehouse has no collision target
    assert got[("realistic_drop", "clutter-4-realistic")] is False  # 96% -> 93%: 3 points
    assert got[("matches_long-hungarian", "clutter-4")] is False and got[("matches_long-hungarian", "movers-4")]
    fam = {**FAMILY, "sim_hours_per_seed": 2.0, "seeds": [0, 1, 2], "rows": rows}
    (tmp_path / "family.json").write_text(json.dumps(fam))
    block = tool.targets_block(tmp_path / "family.json")
    assert "| success | clutter-4 | 96.0% | >= 95% | met |" in block
    drop = "| success drop from the plain world | clutter-4-realistic | +3.0 points | <= 2 points | **missed** |"
    assert drop in block
    assert "clutter-4 (99.0% against 96.0%)" in block and "movers-4 (80.0%" not in block
    n_ok = sum(ok is True for ok in got.values())
    assert f"{n_ok} of {len(got)} checks met" in block


def test_a_partial_table_is_read_from_the_finished_rows(tmp_path):
    tool = _tool()
    finished = {"clutter-4": [_row("clutter-4", "any-n-worlds", 0.90, 5.0), _row("clutter-4", "hungarian-orca", 0.8)],
                "clutter-4-realistic": [_row("clutter-4-realistic", "any-n-worlds", 0.885)]}
    for scen, rows in finished.items():
        (tmp_path / scen).mkdir()
        (tmp_path / scen / "summary.json").write_text(json.dumps(_summary(scen, rows)))
    (tmp_path / "not-a-world").mkdir()  # only the table's rows are read
    (tmp_path / "not-a-world" / "summary.json").write_text("{}")
    rows, fam = tool.load_rows(tmp_path / "family.json")
    assert fam["partial"] and fam["done"] == ["clutter-4", "clutter-4-realistic"] and len(rows) == 3
    got = {(c["target"], c["row"]): c for c in tool.checks(rows)}
    assert got[("success_rate", "clutter-4")]["ok"] is False and got[("success_rate", "movers-4")]["ok"] is None
    assert abs(got[("realistic_drop", "clutter-4-realistic")]["value"] - 0.015) < 1e-12  # 90% -> 88.5%
    assert got[("realistic_drop", "clutter-4-realistic")]["ok"] is True
    block = tool.targets_block(tmp_path / "family.json")
    assert "**Partial table: 2 of 22 rows finished**" in block and "| collisions | clutter-4 | 5.00% | <= 3% |" in block
    status = tool.rows_block(tmp_path / "family.json")
    assert status.startswith("Status: **in progress, 2 of 22 rows** (not run yet: clutter-2, clutter-2-realistic, ")
    assert ("| [`clutter-4`](clutter-4/table.md) | 90.0% | n/a: episodes not kept | 5.0% | 0.0% | 90.0% "
            "(`any-n-worlds`) |") in status


def test_the_table_rows_are_the_makefiles_worlds():
    import re
    from pathlib import Path

    tool = _tool()
    make = (Path(__file__).resolve().parents[2] / "Makefile").read_text(encoding="utf-8")
    assert tuple(re.search(r"^WORLDS := (.*)$", make, re.M).group(1).split()) == tool.PLAIN
