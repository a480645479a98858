"""mrtanav.results.shield (tools/shield_card.py): issue 34's targets judged on hand-made rows, a
partial comparison read, the rows and policies those of the Makefile, and the document up to date."""

import json
import re
from pathlib import Path

from mrtanav.results import shield
from mrtanav.results.paths import RESULTS

TEMPLATE = json.loads((RESULTS / "scale" / "scale-4" / "summary.json").read_text(encoding="utf-8"))


def _row(scen, method, solved, success, a=0.0, b=0.0, c=0.0, timeouts=0.0):
    return {**TEMPLATE["methods"][0], "scenario": scen, "method": method, "solved_rate": solved,
            "success_rate": success, "category_a_pct": a, "category_b_pct": b, "category_c_pct": c,
            "collision_pct": a + b + c, "timeout_pct": timeouts}


def _by(rows):
    return {(r["scenario"], r["method"]): r for r in rows}


def test_document_is_up_to_date_with_its_files():
    for path, text in shield.documents().items():
        assert text == path.read_text(encoding="utf-8"), "run python tools/shield_card.py --write"


def test_checks_by_hand():
    rows = _by([_row("dense-8", "any-n-v1", 0.14, 0.50, b=40.0, c=40.0),
                _row("dense-8", "any-n-v1+shield", 0.30, 0.80, c=8.0, timeouts=62.0),  # C 40 -> 8: exactly -80%
                _row("scale-16", "any-n-v1", 0.21, 0.60, c=30.0),
                _row("scale-16", "any-n-v1+shield", 0.20, 0.70, a=0.2, c=6.5),  # A > 0, C above 6, solved lower
                _row("movers-4", "fan-hungarian", 0.90, 0.95, c=3.0),
                _row("movers-4", "fan-hungarian+shield", 0.92, 0.96, a=1.0)])  # movers: A+B not judged
    got = {(c["row"], c["policy"], c["target"]): c["ok"] for c in shield.checks(rows)}
    assert got[("dense-8", "any-n-v1", "category_ab_pct")] and got[("dense-8", "any-n-v1", "category_c_pct")]
    assert got[("dense-8", "any-n-v1", "solved_rate")] and got[("dense-8", "any-n-v1", "success_rate")]
    assert got[("scale-16", "any-n-v1", "category_ab_pct")] is False
    assert got[("scale-16", "any-n-v1", "category_c_pct")] is False  # 6.5 > 0.2 x 30 = 6
    assert got[("scale-16", "any-n-v1", "solved_rate")] is False and got[("scale-16", "any-n-v1", "success_rate")]
    assert ("movers-4", "fan-hungarian", "category_ab_pct") not in got
    assert got[("movers-4", "fan-hungarian", "solved_rate")]
    assert ("movers-4", "fan-hungarian", "category_c_pct") not in got  # the C target is any-n-v1's on two rows
    assert got[("dense-8", "fan-hungarian", "solved_rate")] is None  # not run


def test_a_partial_comparison_is_read_row_by_row(tmp_path):
    rows = [_row("scale-4", "any-n", 0.80, 0.90, b=10.0, c=5.0), _row("scale-4", "any-n+shield", 0.85, 0.95,
                                                                        timeouts=15.0),
            _row("scale-4", "fan-hungarian", 0.97, 0.98, c=3.0), _row("scale-4", "fan-hungarian+shield", 0.96, 0.99)]
    (tmp_path / "scale" / "scale-4").mkdir(parents=True)
    (tmp_path / "scale" / "scale-4" / "summary.json").write_text(json.dumps({**TEMPLATE, "methods": rows}))
    got, done = shield.load_rows(tmp_path)
    assert done == ["scale-4"] and len(got) == 4
    block = shield.targets_block(tmp_path)
    assert "| `scale-4` | `any-n` | 80.0% -> 85.0% | 90.0% -> 95.0% | 10% -> 0% | 5% -> 0% | 0% -> 15% | met |" in block
    assert "| `scale-4` | `fan-hungarian` | 97.0% -> 96.0% |" in block and "**missed** (solved)" in block
    assert "5 of 6 checks met on the 1 rows finished" in block and "not run yet: paper-test, scale-8" in block


def test_rows_and_policies_are_the_makefiles():
    make = (Path(__file__).resolve().parents[2] / "Makefile").read_text(encoding="utf-8")
    scale = tuple(re.search(r"^SCALE_ROWS := (.*)$", make, re.M).group(1).split(","))
    worlds = tuple(re.search(r"^WORLDS := (.*)$", make, re.M).group(1).split())
    assert scale == shield.SCALE_ROWS
    assert shield.WORLD_ROWS == tuple(f"{w}{r}" for w in worlds for r in ("", "-realistic"))
    for key, table, var in (("scale", "SCALE_METHODS", "SHIELD_SCALE"), ("worlds", "WORLD_METHODS", "SHIELD_WORLDS")):
        plain = re.search(rf"^{table} := (.*)$", make, re.M).group(1).split()
        added = re.search(rf"^{var} := (.*)$", make, re.M).group(1).split()
        for p in shield.PAIRS[key]:  # the unshielded row is the table's own; the shielded one the table's or added
            assert p in plain and (f"{p}+shield" in plain or f"{p}+shield" in added), (key, p)
        assert all(m.endswith("+shield") and m.removesuffix("+shield") in shield.PAIRS[key] for m in added)


def test_a_table_row_without_its_episodes_is_judged_by_its_complement():
    """The protocol tables' unshielded rows kept no episodes (solved_rate None): solved = 100% - C - T."""
    off = {**_row("scale-8", "fan-hungarian", None, 0.97, b=4.0, c=2.0), "solved_rate": None}
    on = _row("scale-8", "fan-hungarian+shield", 0.95, 0.98, timeouts=5.0)
    got = {c["target"]: c for c in shield.checks(_by([off, on]))
           if c["policy"] == "fan-hungarian" and c["row"] == "scale-8"}
    assert got["solved_rate"]["bound"] == ">= 94.0%" and got["solved_rate"]["ok"] is True  # 95% >= 100 - 4 - 2
    assert got["category_ab_pct"]["ok"] is True and got["success_rate"]["ok"] is True
