"""compare --add (mrtanav.eval.adding): a method added to a finished comparison gets the row a
comparison of every method together gives it, and the other methods' rows are kept as they were."""

import json
from dataclasses import replace

import pytest

from mrtanav.eval.pipeline import compare
from mrtanav.eval.settings import EvalSettings

TINY = EvalSettings(sim_hours=0.005, seeds=(0,), num_envs=2, with_paper=False, quiet=True)


def _rows(path):
    return {r["method"]: r for r in json.loads(path.read_text())["methods"]}


@pytest.mark.slow
def test_an_added_method_gets_the_row_of_a_joint_comparison(tmp_path):
    joint = compare(["nearest-goal", "hungarian-orca"], "paper-test", replace(TINY, out=tmp_path / "joint"),
                    log=lambda m: None)
    compare(["nearest-goal"], "paper-test", replace(TINY, out=tmp_path / "b"), log=lambda m: None)
    before = _rows(tmp_path / "b" / "summary.json")["nearest-goal"]
    said = []
    added = compare(["hungarian-orca"], "paper-test", replace(TINY, out=tmp_path / "b", add=True), log=said.append)
    assert not any("nearest-goal seed" in m for m in said)  # only the new method ran
    rows = _rows(tmp_path / "b" / "summary.json")
    assert list(rows) == ["nearest-goal", "hungarian-orca"] and rows["nearest-goal"] == before
    assert rows == _rows(tmp_path / "joint" / "summary.json")
    assert [r["method"] for r in added.rows] == [r["method"] for r in joint.rows]
    page = (tmp_path / "b" / "table.md").read_text()
    assert "`nearest-goal`" in page and "`hungarian-orca`" in page
    per_seed = json.loads((tmp_path / "b" / "summary.json").read_text())["per_seed"]
    assert set(per_seed) == {"nearest-goal", "hungarian-orca"}


@pytest.mark.slow
def test_a_family_keeps_its_rows_and_its_reference_columns(tmp_path):
    fam = ["paper-test", "scale-2"]
    out = tmp_path / "fam"
    compare(["nearest-goal", "hungarian-orca"], fam, replace(TINY, out=tmp_path / "joint"), log=lambda m: None)
    compare(["hungarian-orca"], fam, replace(TINY, out=out), log=lambda m: None)
    compare(["nearest-goal"], fam, replace(TINY, out=out, add=True), log=lambda m: None)
    got = json.loads((out / "family.json").read_text())["rows"]
    want = json.loads((tmp_path / "joint" / "family.json").read_text())["rows"]
    key = lambda r: (r["scenario"], r["method"])  # noqa: E731
    assert sorted(map(key, got)) == sorted(map(key, want))
    by = {key(r): r for r in want}
    for r in got:  # the same pooled numbers, the makespan ratio to hungarian-orca included
        assert r == by[key(r)]
    said = []  # resumed: every scenario already holds the added method, nothing runs
    compare(["nearest-goal"], fam, replace(TINY, out=out, add=True, resume=True), log=said.append)
    assert sum("reusing the finished comparison" in m for m in said) == 2


@pytest.mark.slow
def test_add_refuses_a_missing_comparison_or_another_protocol(tmp_path):
    with pytest.raises(ValueError, match="no comparison in .* to add to"):
        compare(["nearest-goal"], "paper-test", replace(TINY, out=tmp_path / "none", add=True), log=lambda m: None)
    compare(["nearest-goal"], "paper-test", replace(TINY, out=tmp_path / "a"), log=lambda m: None)
    with pytest.raises(ValueError, match=r"another protocol: seeds \[0\] \(now \[1\]\)"):
        compare(["hungarian-orca"], "paper-test", replace(TINY, seeds=(1,), out=tmp_path / "a", add=True),
                log=lambda m: None)
    with pytest.raises(ValueError, match="give out"):
        replace(TINY, add=True)


@pytest.mark.slow
def test_rows_kept_without_their_episodes_are_added_to(tmp_path):
    """The committed tables' rows hold no solved share (their episodes were not kept): adding to them
    draws every figure and table, the kept rows say why they have none."""
    fam, out = ["paper-test", "scale-2"], tmp_path / "fam"
    compare(["hungarian-orca"], fam, replace(TINY, out=out), log=lambda m: None)
    for name in fam:  # as tools/solved_rerender.py leaves a row whose episodes are gone
        path = out / name / "summary.json"
        s = json.loads(path.read_text())
        for r in s["methods"]:
            r.update(solved_rate=None, solved_rate_ci95=None, solved_rate_na="n/a: episodes not kept")
        path.write_text(json.dumps(s))
    compare(["nearest-goal"], fam, replace(TINY, out=out, add=True), log=lambda m: None)
    rows = _rows(out / "scale-2" / "summary.json")
    assert rows["hungarian-orca"]["solved_rate"] is None and rows["nearest-goal"]["solved_rate"] is not None
    assert "n/a: episodes not kept" in (out / "scale-2" / "table.md").read_text()
    assert "n/a: episodes not kept" in (out / "family.md").read_text()
    assert (out / "family_metrics.png").stat().st_size > 0 and (out / "scale-2" / "fig5_metrics.png").is_file()
