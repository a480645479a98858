"""What report.html and the figures folder hold: provenance, the paper's rows, the resolved
scenario, file links, replay controls, and "none" instead of blank charts."""

import json

import numpy as np
import pytest

from mrtanav.env.config import load_scenario
from mrtanav.eval.plots import method_colors
from mrtanav.eval.run import evaluate, markdown_table, tai_warning


@pytest.mark.slow
def test_report_holds_provenance_paper_rows_config_and_links(tmp_path):
    res = evaluate("nearest-goal", "paper-test", 0.02, tmp_path, num_envs=4, seed=0)
    page = (tmp_path / "report.html").read_text()
    saved = json.loads((tmp_path / "results.json").read_text())
    assert saved["provenance"]["mrtanav"] and "git_commit" in saved["provenance"]
    assert saved["scenario_config"]["task"]["T_max"] == 120.0  # resolved values, not names
    assert f"mrtanav {saved['provenance']['mrtanav']}" in page and "commit <code>" in page
    assert "paper: Long et al." in page and "Table 3: this run next to the paper" in page
    assert "resolved scenario" in page and "T_max: 120.0" in page
    for f in ("results.json", "episodes.csv"):
        assert f"href='{f}'" in page
    for control in ("replay-episode", "replay-play", "replay-step", "replay-back", "replay-time"):
        assert f'id="{control}"' in page
    assert res["episodes"] > 0


def test_nothing_to_draw_is_said_not_drawn(tmp_path):
    scen = load_scenario("paper-test", T_max=1.0)  # 5 steps: every episode times out
    res = evaluate("nearest-goal", scen, 0.01, tmp_path, num_envs=4, seed=0)
    assert res["timeout_pct"] == 100.0 and res["success_rate"] == 0
    page = (tmp_path / "report.html").read_text()
    assert "none: no episode was a full success" in page and "none: no episode ended in a collision" in page
    assert "none: no robot reached a goal" in page
    for name in ("fig6_collisions", "fig7_collision_map", "fig8_successes", "fig9_goals", "fig10_rewards_success",
                 "fig11_rewards_collision"):
        assert not (tmp_path / "figures" / f"{name}.png").exists(), name
    assert (tmp_path / "figures" / "fig5_metrics.png").exists()
    assert (tmp_path / "figures" / "timeouts.png").exists() and "Time-outs: episodes that timed out" in page
    assert "success < 50%: TAI alone misleads" in markdown_table([res])
    assert tai_warning({"success_rate": 0.6, "timeout_pct": 55.0}) == "most episodes time out"
    assert tai_warning({"success_rate": 0.6, "timeout_pct": 20.0}) is None


def test_method_colours_never_repeat():
    for n in (3, 10, 12, 25):
        cols = [tuple(np.round(c, 4)) for c in method_colors(n)]
        assert len(set(cols)) == n
