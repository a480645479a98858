"""The benchmark tables in README.md and benchmarks/README.md are exactly what the results JSON gives."""

import json
from pathlib import Path

from tests.scripts import load_script

ROOT = Path(__file__).resolve().parent.parent


def _tables():
    return load_script("benchmarks/tables.py", "bench_tables")


def test_readme_tables_match_the_results_json():
    tables = _tables()
    block = tables.render()
    for path in tables.targets():
        text = path.read_text()
        stale = f"{path} is stale: run python benchmarks/tables.py --write"
        assert f"{tables.BEGIN}\n{block}\n{tables.END}" in text, stale


def test_every_quoted_target_verdict_follows_from_the_numbers():
    """The 'met' / 'missed' words are computed, not written: recompute two of them independently."""
    bench = ROOT / "benchmarks"
    ev = json.loads((bench / "results-eval_speed.json").read_text())
    pre = next(r for r in ev["results"] if r["policy"] == "pretrained")
    assert pre["meets_targets"] == (pre["median_protocol_s"] <= 6.0 and pre["median_total_s"] <= 10.0)
    vm = json.loads((bench / "results-vmas_compare.json").read_text())
    assert vm["meets_target"] == (vm["ours"]["median"] / vm["vmas"]["median"] >= 20.0)
    assert abs(vm["ratio"] - vm["ours"]["median"] / vm["vmas"]["median"]) < 0.01
