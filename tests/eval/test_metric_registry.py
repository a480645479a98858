"""One registry feeds every output: a new metric is one entry; TAI with G > N goals."""

import csv
import json

import numpy as np
import pytest

from mrtanav.eval import metrics as m_reg
from mrtanav.eval.periodic import fields
from mrtanav.eval.plots import bar_metrics
from mrtanav.eval.report import results_table
from mrtanav.eval.run import evaluate
from mrtanav.eval.tables import markdown_table
from tests.eval.synthetic import synthetic_log
from tests.mdtable import parse_table


@pytest.fixture
def path_ratio_metric():
    """Adding a metric: this one registration is the whole change."""
    def per_episode(log, ctx):  # mean path length per robot, over every robot
        return log.distance_m.sum(1), np.full(log.n_episodes, float(log.n_robots))

    m_reg.register_metric(m_reg.Metric("path_length_m", "path length", "m", per_episode, figure=True,
                               doc="mean path length per robot"))
    yield "path_length_m"
    del m_reg.METRICS["path_length_m"]


def test_a_new_metric_is_one_registry_entry(path_ratio_metric, tmp_path):
    log = synthetic_log()
    out = m_reg.compute_metrics(log, 0.26, 2, n_boot=50)
    assert out["path_length_m"] == pytest.approx(log.distance_m.sum() / (5 * 2))  # 7.0 m / 10 robot-episodes
    assert len(out["path_length_m_ci95"]) == 2
    row = parse_table(markdown_table([{"method": "m", **out}]))[0]
    lo, hi = out["path_length_m_ci95"]
    assert row["path length m"] == f"{0.7:.3g} [{lo:.3g}, {hi:.3g}]"
    assert "path_length_m" in fields() and ("path_length_m", "path length m", 1.0) in bar_metrics()
    assert "path length" in results_table(out)
    res = evaluate("nearest-goal", "paper-test", 0.02, tmp_path / "ev", num_envs=2)
    saved = json.loads((tmp_path / "ev" / "results.json").read_text())
    assert saved["path_length_m"] == pytest.approx(res["path_length_m"])
    with open(tmp_path / "ev" / "episodes.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert res["path_length_m"] == pytest.approx(np.mean([float(r["distance_m"]) for r in rows]), abs=1e-3)


def test_tai_counts_all_g_goals():
    """Eq. 14 with N_g = G: 2 robots choosing among 4 goals, 1 Category B episode in 5."""
    log = synthetic_log()
    log.goals = np.concatenate([log.goals, np.zeros((5, 2, 2))], 1)  # G = 4
    out = m_reg.compute_metrics(log, 0.26, n_goals_input=4, n_boot=20)
    assert out["tai"] == pytest.approx((4 - 1) / (4 - 1) * (1 - 1 / 5))
    out = m_reg.compute_metrics(log, 0.26, n_goals_input=2, n_boot=20)
    assert out["tai"] == pytest.approx((2 - 1) / (4 - 1) * (1 - 1 / 5))
    assert out["success_rate"] == pytest.approx(3 / 10)  # per robot started, G does not enter
