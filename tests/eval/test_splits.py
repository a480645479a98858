"""Splits (mrtanav/eval/splits.yaml): labels on every result, TAI read with success."""

from mrtanav.env.config import load_scenario
from mrtanav.eval.run import evaluate, markdown_table
from mrtanav.eval.splits import split_of, splits


def test_every_family_scenario_exists_and_seeds_are_disjoint():
    s = splits()
    assert s.test_seeds == [0, 1, 2] and not set(s.test_seeds) & set(s.validation_seeds)
    for fam in s.families.values():
        for name in (*fam.train, *fam.validation, *fam.test_only):
            load_scenario(name)
        assert not set(fam.validation) & set(fam.test_only)


def test_split_labels():
    assert split_of("paper-test", 2) == {"family": "paper", "split": "test", "training_distribution": False}
    assert split_of("paper-random-goals", 0)["training_distribution"]  # stage 1 of the shipped policy trained on it
    assert split_of("scale-32", 1) == {"family": "scale", "split": "test", "training_distribution": False}
    assert split_of("dense-4", 100)["split"] == "validation" and split_of("random-3", 5)["split"] == "other"


def test_results_record_their_split(tmp_path):
    res = evaluate("nearest-goal", "paper-test", 0.01, tmp_path / "ev", num_envs=2, seed=1)
    assert res["split"] == {"family": "paper", "split": "test", "training_distribution": False}


def test_tai_is_shown_with_the_success_rate():
    table = markdown_table([{"method": "crashes", "tai": 0.98, "success_rate": 0.06},
                            {"method": "good", "tai": 1.0, "success_rate": 0.995}])
    crash, good = (line for line in table.splitlines() if line.startswith("| crashes") or line.startswith("| good"))
    assert "0.98 (at 6% success; **success < 50%: TAI alone misleads**)" in crash
    assert "1 (at 99.5% success)" in good and "misleads" not in good
