"""The any-n model card (mrtanav.results.any_n, tools/any_n_card.py): up to date with its files, and its
pooled test rows, baseline shares and verdicts computed by hand on small records."""

import json

import pytest

from mrtanav.results import any_n


def test_card_is_up_to_date_with_its_files():
    assert any_n.rendered() == any_n.CARD.read_text(encoding="utf-8"), "run python tools/any_n_card.py --write"
    assert (any_n.CARD.parent / "policy.safetensors").is_file()


def _write(folder, name, episodes, solved, success, collisions, timeouts, makespan):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.json").write_text(json.dumps({
        "episodes": episodes, "solved_rate": solved, "success_rate": success, "collision_pct": collisions,
        "timeout_pct": timeouts, "makespan_s": makespan, "category_b_pct": 0.0}))


def test_seeds_pool_by_their_episodes(tmp_path):
    for seed, (n, solved) in enumerate([(100, 0.90), (300, 0.98), (100, 1.0)]):
        _write(tmp_path, f"dense-8+shield-seed{seed}", n, solved, 0.99, 0.0, 100 * (1 - solved), 10.0 + seed)
    r = any_n.pooled(tmp_path, "dense-8+shield")
    assert r["episodes"] == 500
    assert r["solved_rate"] == pytest.approx((90 + 294 + 100) / 500)  # 484 of 500 episodes solved
    assert r["makespan_s"] == pytest.approx((90 * 10 + 294 * 11 + 100 * 12) / 484)  # over the solved episodes
    assert r["per_seed_solved"] == [0.90, 0.98, 1.0]
    assert any_n.pooled(tmp_path, "dense-8") is None  # no seed of the plain column yet


def test_a_baselines_solved_share():
    from mrtanav.results.records import solved_share

    assert solved_share({"solved_rate": 0.5, "collision_pct": 10, "timeout_pct": 10}) == 0.5
    assert solved_share({"solved_rate": None, "collision_pct": 32.5, "timeout_pct": 0.5}) == pytest.approx(0.67)


def test_test_block_judges_each_column(tmp_path):
    folder, family = tmp_path / "test", tmp_path / "family.json"
    family.write_text(json.dumps({"rows": [
        {"scenario": "scale-4", "method": "hungarian-orca", "solved_rate": None, "collision_pct": 0.0,
         "timeout_pct": 6.0, "makespan_s": 10.0},
        {"scenario": "scale-4", "method": "fan-hungarian", "solved_rate": None, "collision_pct": 2.0,
         "timeout_pct": 0.0, "makespan_s": 12.0}]}))
    for seed in (0, 1, 2):
        _write(folder, f"scale-4-seed{seed}", 100, 0.96, 0.985, 4.0, 0.0, 11.0)  # success < 99%: missed
        _write(folder, f"scale-4+shield-seed{seed}", 100, 0.99, 0.999, 0.0, 1.0, 11.0)  # every target met
    text = any_n.test_block(folder, family)
    plain = next(line for line in text.splitlines() if line.startswith("| `scale-4` | alone"))
    shield = next(line for line in text.splitlines() if line.startswith("| `scale-4` | behind the shield"))
    assert "96.0% (96.0, 96.0, 96.0)" in plain and "1.10x" in plain and "98.0%" in plain  # best: fan 100-2
    assert plain.endswith("| **missed** | **missed** |")
    assert shield.endswith("| met | met |")
    assert "| `scale-128` | alone | - |" in text and text.count("not run yet") >= 2


def test_collect_keeps_the_metrics_only(tmp_path):
    res = tmp_path / "trial" / "final" / "scale-4+shield-seed1"
    res.mkdir(parents=True)
    (res / "results.json").write_text(json.dumps({"episodes": 5, "solved_rate": 0.8, "provenance": {"big": 1}}))
    (out,) = any_n.collect(tmp_path / "trial", tmp_path / "out")
    assert out.name == "scale-4+shield-seed1.json"
    assert json.loads(out.read_text()) == {"episodes": 5, "solved_rate": 0.8}


@pytest.mark.slow
def test_reproduce_gives_the_records_numbers(tmp_path):
    """A test record written from one evaluation is reproduced exactly by reproduce() (a tiny budget)."""
    from mrtanav.eval.run import evaluate

    res = evaluate("any-n+shield", "scale-4", 0.005, tmp_path / "run", num_envs=2, seed=3)
    folder = tmp_path / "test"
    folder.mkdir()
    (folder / "scale-4+shield-seed3.json").write_text(json.dumps({k: res[k] for k in any_n.KEEP if k in res}))
    rec = any_n.reproduce("scale-4+shield", 3, folder)
    assert rec["identical"] and rec["solved_inside_ci95"], rec
    assert rec["command"] == "mrtanav eval --policy any-n+shield --scenario scale-4 --sim-hours 0.005 --seed 3 --envs 2"
    path = tmp_path / "reproduce.json"
    path.write_text(json.dumps(rec))
    assert "the same numbers as the sweep's own evaluation of `scale-4+shield`, seed 3" in any_n.reproduce_block(path)
    with pytest.raises(ValueError, match="no test record"):
        any_n.reproduce("scale-4", 3, folder)


def test_seeds_block_reads_the_sweep_report(tmp_path):
    assert "Not reported yet" in any_n.seeds_block(tmp_path / "none.json")
    ci = {"iqm": 0.5, "ci95": [0.4, 0.6]}
    final = {"dense-8+shield": {"collision_pct": 0.0, "timeout_pct": 8.0, "success_rate": 0.99}}
    rep = {"final_scenarios": ["dense-8+shield"], "final_seeds": [0, 1, 2], "final_sim_hours": 2.0,
           "settings": [{"trials": 3, "per_seed": [{"seed": 0, "final": final},
                                                   {"seed": 1, "final": {"dense-8+shield": {
                                                       "collision_pct": 1.0, "timeout_pct": 4.0}}}],
                         "across_seeds": {k: {"dense-8+shield": ci} for k in
                                          ("success_rate", "collision_pct", "timeout_pct")}}]}
    path = tmp_path / "report.json"
    path.write_text(json.dumps(rep))
    text = any_n.seeds_block(path)
    assert text.startswith("2 of 3 training seeds finished")
    assert "| `dense-8+shield` | 92.0% | 95.0% | 50% [40, 60] | 0.5% [0.4, 0.6] | 0.5% [0.4, 0.6] |" in text
