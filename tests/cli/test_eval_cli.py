"""``mrtanav eval`` writes results.json with the documented keys; ``mrtanav compare`` tabulates runs."""

import json

import pytest

from mrtanav.cli import main
from mrtanav.eval.metrics import METRICS

KEYS = ("method", "scenario", "episodes", "sim_seconds", "success_rate", "extra_time_s", "extra_distance_m",
        "average_speed_ratio", "collision_pct", "category_a_pct", "category_b_pct", "category_c_pct", "timeout_pct",
        "episodes_per_2h", "tai", "n_goals_input", "n_goals")


@pytest.mark.slow
def test_eval_and_compare(tmp_path, capsys):
    a, b = tmp_path / "random", tmp_path / "ng"
    assert main(["eval", "--policy", "random", "--scenario", "paper-test", "--sim-hours", "0.2", "--out", str(a),
                 "--envs", "8", "--seed", "1", "--quiet"]) == 0
    assert main(["eval", "--policy", "nearest-goal", "--sim-hours", "0.2", "--out", str(b), "--envs", "8",
                 "--quiet"]) == 0
    res = json.loads((a / "results.json").read_text())
    for k in KEYS:
        assert k in res, k
    for m in METRICS:
        assert len(res[f"{m}_ci95"]) == 2
    assert res["method"] == "random" and res["n_goals_input"] == 1 and res["tai"] == 0.0
    assert res["sim_seconds"] >= 0.2 * 3600 * 0.9
    for f in ("episodes.csv", "trajectories.npz", "report.html", "figures/fig6_collisions.png"):
        assert (a / f).is_file(), f
    capsys.readouterr()
    assert main(["compare", str(a), str(b), "--out", str(tmp_path / "cmp")]) == 0
    table = capsys.readouterr().out
    assert "| random |" in table and "| nearest-goal |" in table and "paper: Fan et al." in table
    assert (tmp_path / "cmp" / "fig5_metrics.png").is_file() and (tmp_path / "cmp" / "table.md").is_file()


def test_eval_errors(tmp_path, capsys):
    assert main(["eval", "--policy", "nobody", "--out", str(tmp_path / "x"), "--quiet"]) == 2
    assert "neither a built-in name" in capsys.readouterr().err
    assert main(["compare", str(tmp_path / "missing")]) == 2
    assert "no results.json" in capsys.readouterr().err


def test_eval_help_names_every_built_in_policy():
    """The --policy help is written by hand (no registry import for --help); it must not drift."""
    from mrtanav.cli.common import POLICY_HELP
    from mrtanav.policies.registry import policy_names

    named = POLICY_HELP.replace("[-MODE]", "").replace("MODE-orca", "")
    missing = [n for n in policy_names() if n not in named and not n.endswith("-orca")]
    assert not missing, f"eval --help does not name {missing}"
    assert "sb3:FILE.zip" in POLICY_HELP and "+shield" in POLICY_HELP


def test_eval_help_offers_both_budgets(capsys):
    import pytest as _pytest

    with _pytest.raises(SystemExit):
        main(["eval", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--sim-hours SIM_HOURS | --episodes N" in text and "count the first N episodes" in text
