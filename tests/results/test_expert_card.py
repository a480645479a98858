"""mrtanav.results.expert (tools/expert_card.py): issue 33's targets judged on hand-made rows, a
partial comparison read, and the document up to date."""

import json

from mrtanav.results import expert
from mrtanav.results.paths import RESULTS

TEMPLATE = json.loads((RESULTS / "scale" / "scale-4" / "summary.json").read_text(encoding="utf-8"))


def _row(scen, method, solved, makespan=10.0, a=0.0, b=0.0, c=0.0, timeouts=0.0):
    coll = a + b + c
    return {**TEMPLATE["methods"][0], "scenario": scen, "method": method, "solved_rate": solved,
            "solved_rate_ci95": [solved - 0.01, solved],
            "success_rate": solved, "makespan_s": makespan, "category_a_pct": a, "category_b_pct": b,
            "category_c_pct": c, "collision_pct": coll, "timeout_pct": timeouts}


def test_document_is_up_to_date_with_its_files():
    for path, text in expert.documents().items():
        assert text == path.read_text(encoding="utf-8"), "run python tools/expert_card.py --write"


def test_checks_by_hand():
    rows = [_row("scale-8", "expert", 0.995, 11.0), _row("scale-8", "hungarian-orca", 0.8, 10.0),
            _row("dense-8", "expert", 0.96, 12.5, b=0.5), _row("movers-4", "expert", 0.96, c=0.8)]
    by = {(r["scenario"], r["method"]): {**r, "category_ab_pct": r["category_a_pct"] + r["category_b_pct"],
                                         "makespan_vs_hungarian-orca": r["makespan_s"] / 10.0} for r in rows}
    got = {(c["row"], c["target"]): c["ok"] for c in expert.checks(by)}
    assert got[("scale-8", "solved_rate")] and got[("scale-8", "category_ab_pct")]
    assert got[("scale-8", "makespan_vs_hungarian-orca")]  # 1.1x is within <= 1.1x
    assert got[("dense-8", "solved_rate")] is False and got[("dense-8", "category_ab_pct")] is False
    assert got[("dense-8", "makespan_vs_hungarian-orca")] is False  # 1.25x against <= 1.2x
    assert got[("movers-4", "collision_pct")]  # 0.8% of episodes with movers: within <= 1%
    assert got[("scale-16", "solved_rate")] is None  # not run


def test_a_partial_comparison_is_read_row_by_row(tmp_path):
    rows = [_row("scale-4", "expert", 1.0, 10.5), _row("scale-4", "hungarian-orca", 0.9, 10.0),
            _row("scale-4", "fan-hungarian", 0.97, 9.0)]
    (tmp_path / "scale" / "scale-4").mkdir(parents=True)
    summary = {**TEMPLATE, "methods": rows}
    (tmp_path / "scale" / "scale-4" / "summary.json").write_text(json.dumps(summary))
    got, done = expert.load_rows(tmp_path)
    assert done == ["scale-4"] and abs(got[("scale-4", "expert")]["makespan_vs_hungarian-orca"] - 1.05) < 1e-12
    block = expert.targets_block(tmp_path)
    assert "| `scale-4` | 100% [99, 100] (>= 99%) | 90% | 0% (<= 0%) | 1.05x (<= 1.1x) | met | - |" in block
    assert "not run yet: paper-test, scale-8" in block


def test_rows_are_the_makefiles():
    """make expert-tables runs the Makefile's SCALE_ROWS and WORLD_ROWS: the card judges the same rows."""
    import re
    from pathlib import Path

    make = (Path(__file__).resolve().parents[2] / "Makefile").read_text(encoding="utf-8")
    scale = tuple(re.search(r"^SCALE_ROWS := (.*)$", make, re.M).group(1).split(","))
    worlds = tuple(re.search(r"^WORLDS := (.*)$", make, re.M).group(1).split())
    assert scale == expert.SCALE_ROWS
    assert tuple(f"{w}{r}" for w in worlds for r in ("", "-realistic")) == expert.WORLD_ROWS
