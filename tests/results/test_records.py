"""mrtanav.results.records: the committed results files load; an unknown, missing or mistyped key
is refused in one line naming it and the file."""

import json
from pathlib import Path

import pytest

from mrtanav.results.records import ComparisonSummary, EvalResult, FamilyTable, RecordError, ShippedSummary

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
EVAL = RESULTS / "eval-paper-test-seed0" / "results.json"


def test_the_committed_files_load():
    evals = sorted(RESULTS.glob("eval-*/results.json"))
    assert len(evals) >= 12 and all(EvalResult.load(p)["episodes"] > 0 for p in evals)
    assert ShippedSummary.load(RESULTS / "summary.json")["paper_test"]["seeds"] == [0, 1, 2]
    for sub in ("comparison", "comparison/random-goals", "scale/scale-16", "worlds/clutter-4"):
        s = ComparisonSummary.load(RESULTS / sub / "summary.json")
        assert s.method(s["methods"][0]["method"]) is s["methods"][0] and isinstance(s["methods"][0], dict) is False
    fam = FamilyTable.load(RESULTS / "scale" / "family.json")
    assert not fam["partial"] and fam["done"] == fam["scenarios"]
    assert ("scale-16", "any-n-v1") in fam.by_scenario_method()


@pytest.mark.parametrize("change, match", [
    (lambda d: d.update(surprise=1), "unknown key 'surprise'"),
    (lambda d: d.pop("episodes"), "missing key 'episodes'"),
    (lambda d: d.pop("tai_ci95"), "missing key 'tai_ci95'"),
    (lambda d: d.update(episodes="12"), "key 'episodes' should be integer, got str"),
    (lambda d: d.update(interrupted=0), "key 'interrupted' should be boolean, got int"),
    (lambda d: d.update(success_rate=True), "key 'success_rate' should be number or null, got bool"),
])
def test_a_bad_results_json_is_refused_naming_key_and_file(tmp_path, change, match):
    data = json.loads(EVAL.read_text())
    change(data)
    path = tmp_path / "results.json"
    path.write_text(json.dumps(data))
    with pytest.raises(RecordError, match=f"^{path}: {match}$"):
        EvalResult.load(path)


def test_nested_rows_are_named_and_a_missing_file_is_refused(tmp_path):
    data = json.loads((RESULTS / "comparison" / "summary.json").read_text())
    data["methods"][1]["extra"] = 1
    (tmp_path / "summary.json").write_text(json.dumps(data))
    with pytest.raises(RecordError, match=r"summary.json methods row 1: unknown key 'extra'"):
        ComparisonSummary.load(tmp_path / "summary.json")
    with pytest.raises(RecordError, match="nothing.json: missing"):
        EvalResult.load(tmp_path / "nothing.json")
    with pytest.raises(RecordError, match="expected a JSON object, got list"):
        FamilyTable.from_json([], "family.json")


def test_a_partial_family_is_read_from_the_finished_scenarios(tmp_path):
    s = json.loads((RESULTS / "scale" / "scale-4" / "summary.json").read_text())
    (tmp_path / "scale-4").mkdir()
    (tmp_path / "scale-4" / "summary.json").write_text(json.dumps(s))
    assert FamilyTable.load_partial(tmp_path / "family.json", ["scale-8"]) is None
    fam = FamilyTable.load_partial(tmp_path / "family.json", ["scale-8", "scale-4"], "hungarian-orca")
    assert fam["partial"] and fam["done"] == ["scale-4"] and fam["seeds"] == s["seeds"]
    rows = fam.by_scenario_method()
    ref = next(r for r in s["methods"] if r["method"] == "hungarian-orca")
    assert rows[("scale-4", "hungarian-orca")]["makespan_vs_hungarian-orca"] == 1.0
    assert rows[("scale-4", "any-n-v1")]["makespan_vs_hungarian-orca"] == pytest.approx(
        rows[("scale-4", "any-n-v1")]["makespan_s"] / ref["makespan_s"])
