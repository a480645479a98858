"""``mrtanav compare --methods``: several methods, several seeds, pooled into one table."""

import json

import pytest

from mrtanav.cli import main
from mrtanav.eval.comparison import run_comparison
from tests.mdtable import parse_table


@pytest.mark.slow
def test_comparison_pools_seeds_and_writes_everything(tmp_path):
    out = tmp_path / "cmp"
    table = run_comparison(["hungarian-orca", "nearest-goal"], "paper-test", 0.02, (0, 1), out, num_envs=4,
                           log=lambda _: None)
    assert "| hungarian-orca |" in table and "| nearest-goal |" in table and "paper: Long et al." in table
    for name in ("table.md", "summary.json", "fig5_metrics.png", "fig7_collision_map.png",
                 "fig6_collisions_nearest-goal.png", "runs/hungarian-orca-seed0.json",
                 "runs/nearest-goal-seed1.json"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    crashed = {r["method"]: r["collision_pct"] > 0 for r in summary["methods"]}
    assert crashed == {"hungarian-orca": False, "nearest-goal": True}  # in these 0.04 h
    # no blank chart for a method without collisions: named in table.md instead
    assert not (out / "fig6_collisions_hungarian-orca.png").exists()
    assert "Figs. 6-7: none for `hungarian-orca`" in (out / "table.md").read_text()
    orca = summary["methods"][0]
    runs = summary["per_seed"]["hungarian-orca"]
    assert orca["episodes"] == sum(r["episodes"] for r in runs) > 0
    assert orca["tai"] == 0.0 and orca["n_goals_input"] == 1  # navigation-only: Eq. 14
    assert [r["seed"] for r in runs] == [0, 1]
    # seeds fix the goal sequence: the same seed gives the same episodes
    again = run_comparison(["hungarian-orca"], "paper-test", 0.02, (1,), None, num_envs=4, log=lambda _: None)
    row = {r["method"]: r for r in parse_table(again)}["hungarian-orca"]
    assert row["episodes"] == str(runs[1]["episodes"])


def test_cli_refuses_both_or_neither(tmp_path, capsys):
    assert main(["compare"]) == 2
    assert "either" in capsys.readouterr().err
    assert main(["compare", str(tmp_path), "--methods", "random"]) == 2
