"""Comparisons over a family of team sizes: scenario lists, skipped methods, the makespan ratio."""

import json

import pytest

from mrtanav.cli import main
from mrtanav.eval.family import family_scenarios, is_family, run_family


def test_family_names_resolve_to_bundled_scenarios_sorted_by_n():
    assert family_scenarios("scale") == ["scale-2", "scale-4", "scale-8", "scale-16", "scale-32", "scale-64",
                                         "scale-128"]
    assert family_scenarios("dense") == ["dense-3", "dense-4", "dense-6", "dense-8"]
    assert family_scenarios("paper-test, dense-4") == ["paper-test", "dense-4"]
    assert is_family("scale") and is_family("paper-test,dense-4") and not is_family("paper-test")
    with pytest.raises(ValueError, match="neither a scenario family"):
        family_scenarios("nonsense")
    with pytest.raises(ValueError, match="unknown scenario"):
        family_scenarios("paper-test,nonsense-3")


@pytest.mark.slow
def test_run_family_writes_rows_ratios_and_skips(tmp_path):
    text = run_family(["nearest-goal", "pretrained", "hungarian-orca"], "paper-test,dense-3", sim_hours=0.01,
                      seeds=(0,), out=tmp_path, num_envs=4, log=lambda s: None)
    data = json.loads((tmp_path / "family.json").read_text())
    got = {(r["scenario"], r["method"]) for r in data["rows"]}
    assert got == {("paper-test", "nearest-goal"), ("paper-test", "pretrained"), ("paper-test", "hungarian-orca"),
                   ("dense-3", "nearest-goal"), ("dense-3", "hungarian-orca")}
    assert "n_robots 2 (scenario: 3)" in data["skipped"]["dense-3"]["pretrained"]
    for r in data["rows"]:
        ref = next(x for x in data["rows"] if x["scenario"] == r["scenario"] and x["method"] == "hungarian-orca")
        if r["makespan_s"] is None:  # no successful episode (NaN, written as null)
            assert r["makespan_vs_hungarian-orca"] is None
        else:
            assert r["makespan_vs_hungarian-orca"] == pytest.approx(r["makespan_s"] / ref["makespan_s"])
        assert r["N"] == (2 if r["scenario"] == "paper-test" else 3)
    assert (tmp_path / "family_metrics.png").stat().st_size > 10_000
    assert (tmp_path / "dense-3" / "table.md").exists() and (tmp_path / "paper-test" / "summary.json").exists()
    assert text == (tmp_path / "family.md").read_text() and "| dense-3 | 3 | `hungarian-orca` |" in text
    assert "`pretrained` not run on dense-3" in text


def test_cli_compare_accepts_a_family(tmp_path, capsys):
    code = main(["compare", "--methods", "nearest-goal", "--scenario", "dense-3,dense-4", "--sim-hours", "0.005",
                 "--seeds", "1", "--envs", "2", "--out", str(tmp_path)])
    assert code == 0 and "family.md" in capsys.readouterr().out
    assert [r["N"] for r in json.loads((tmp_path / "family.json").read_text())["rows"]] == [3, 4]


@pytest.mark.slow
def test_resume_keeps_finished_scenarios_and_runs_the_rest(tmp_path, monkeypatch, capsys):
    import mrtanav.eval.pipeline as pipeline

    args = ["compare", "--methods", "nearest-goal", "--scenario", "dense-3,dense-4", "--sim-hours", "0.005",
            "--seeds", "1", "--envs", "2", "--out", str(tmp_path), "--quiet"]
    assert main(args) == 0
    first = json.loads((tmp_path / "family.json").read_text())["rows"]
    (tmp_path / "dense-4" / "summary.json").unlink()  # as if stopped during dense-4
    (tmp_path / "family.json").unlink()
    ran = []
    real = pipeline.compare_scenario
    monkeypatch.setattr(pipeline, "compare_scenario", lambda methods, scen, *a, **k: ran.append(scen) or real(
        methods, scen, *a, **k))
    assert main(args) == 2 and "pass --overwrite" in capsys.readouterr().err  # a non-empty --out needs a choice
    assert main([*args, "--resume"]) == 0
    assert ran == ["dense-4"]  # dense-3 was read back, not run again
    again = json.loads((tmp_path / "family.json").read_text())["rows"]
    assert [r["scenario"] for r in again] == ["dense-3", "dense-4"]
    assert again[0]["success_rate"] == first[0]["success_rate"] and again[1]["episodes"] == first[1]["episodes"]
    other = [*args, "--resume", "--seeds", "2"]  # other settings: nothing is reused
    ran.clear()
    assert main(other) == 0 and ran == ["dense-3", "dense-4"]


def test_family_lines_keep_scale_and_dense_apart_and_title_each_metric(tmp_path):
    """Two rows at the same N from different families are two lines (never joined), each panel is
    titled by its metric, and each method has one legend entry."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from mrtanav.eval import plots

    rows = [{"method": "a", "scenario": s, "N": n, "success_rate": v, "success_rate_ci95": [v, v]}
            for s, n, v in (("scale-4", 4, 0.9), ("scale-8", 8, 0.8), ("dense-4", 4, 0.5), ("dense-8", 8, 0.4))]
    captured = {}
    real_save = plots.save_figure

    def keep(fig, path):
        captured["fig"] = fig
        return real_save(fig, path)

    plots.save_figure = keep
    try:
        plots.family_metric_lines(rows, tmp_path / "f.png", [("success_rate", "success", 100.0),
                                                             ("success_rate", "again", 100.0)])
    finally:
        plots.save_figure = real_save
    ax = captured["fig"].axes[0]
    lines = [ln for ln in ax.get_lines() if ln.get_linestyle() != "None"]  # not the CI caps
    assert sorted(tuple(ln.get_ydata()) for ln in lines) == [(50.0, 40.0), (90.0, 80.0)]
    assert ax.get_title() == "success"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a"]  # the methods
    assert [t.get_text() for t in captured["fig"].axes[1].get_legend().get_texts()] == ["scale", "dense"]
    assert plots._family_of("scale-16") == "scale" and plots._family_of("paper-test") == "paper-test"
    plt.close("all")
