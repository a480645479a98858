"""The README's, the model cards' and the comparison page's results are the results files
(mrtanav.results.shipped, tools/results_tables.py), and every row says what the policy saw on that setting."""

import json
from pathlib import Path

from mrtanav.results import shipped

ROOT = Path(__file__).resolve().parents[2]


def test_documents_hold_the_tables_of_the_results_files():
    tool = shipped
    for path, parts in tool.blocks().items():
        assert tool.rendered(path, parts) == path.read_text(), f"{path}: run python tools/results_tables.py --write"


def test_every_shipped_setting_names_its_split():
    tool = shipped
    summary = json.loads((ROOT / "docs" / "results" / "summary.json").read_text())
    saw = {key: summary[key]["split"]["policy_saw"] for key, _ in tool.SETTINGS}
    assert saw == {"paper_test": "development", "random_goals": "training", "scale_2": "nothing",
                   "stage2": "nothing"}
    assert all(summary[key]["split"]["split"] == "test" for key, _ in tool.SETTINGS)
    rows = tool.shipped_table().splitlines()
    assert "**used in its development**" in next(r for r in rows if r.startswith("| `paper-test`"))
    assert "**held out**" in next(r for r in rows if r.startswith("| `scale-2`"))
    # the per-seed table recomputes from each evaluation's results.json
    r = json.loads((ROOT / "docs" / "results" / "eval-scale-2-seed0" / "results.json").read_text())
    assert f"| 0 | {r['episodes']} | {r['episodes_per_2h']:.0f} | {100 * r['success_rate']:.3g}%" in tool.card_tables()
