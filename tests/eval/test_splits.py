"""Splits (mrtanav/eval/splits.yaml): labels on every result, TAI read with success."""

from mrtanav.env.config import load_scenario
from mrtanav.eval.run import evaluate
from mrtanav.eval.splits import split_label, split_of, splits
from mrtanav.eval.tables import markdown_table


def test_every_family_scenario_exists_and_seeds_are_disjoint():
    s = splits()
    assert s.test_seeds == [0, 1, 2] and not set(s.test_seeds) & set(s.validation_seeds)
    for fam in s.families.values():
        for name in (*fam.train, *fam.validation, *fam.test_only):
            load_scenario(name)
        assert not set(fam.validation) & set(fam.test_only)


def test_split_labels():
    assert split_of("paper-test", 2) == {"family": "paper", "split": "test", "training_distribution": False,
                                         "policy_saw": None}
    assert split_of("paper-random-goals", 0)["training_distribution"]  # stage 1 of the shipped policy trained on it
    assert split_of("scale-128", 1) == {"family": "scale", "split": "test", "training_distribution": False,
                                        "policy_saw": None}
    assert split_of("scale-32", 12345)["split"] == "validation"  # issue 36's curriculum trains up to 32
    assert split_of("scale-16", 0, "any-n-v1")["policy_saw"] == "nothing"  # any-n-v1 stopped at N = 8
    assert split_of("scale-16", 0, "any-n")["policy_saw"] == "training"  # the distilled any-n trained up to 16
    assert split_of("scale-32", 0, "any-n")["policy_saw"] == "development"  # validation rows chose its recipe
    assert split_of("scale-64", 0, "any-n")["policy_saw"] == "nothing"
    assert split_of("dense-4", 100)["split"] == "validation" and split_of("random-3", 5)["split"] == "other"


def test_what_each_shipped_policy_saw():
    s = splits()
    for dev in s.shipped.values():
        for name in (*dev.trained, *dev.chosen):
            load_scenario(name)
    # paper-test steered the shipped 2-robot policy and Long's (quick evaluations, stopping points)
    assert split_of("paper-test", 0, "pretrained")["policy_saw"] == "development"
    assert split_of("paper-test", 0, "fan-hungarian")["policy_saw"] == "development"
    assert split_of("paper-random-goals", 0, "pretrained")["policy_saw"] == "training"
    # scale-2 is a training distribution of the scale family, but the 2-robot policy never saw it
    assert split_of("scale-2", 1, "pretrained")["policy_saw"] == "nothing"
    assert split_of("scale-2", 1, "any-n-v1")["policy_saw"] == "training"
    assert split_of("scale-2", 1, "any-n")["policy_saw"] == "nothing"
    assert split_of("paper-test", 0, "hungarian-orca")["policy_saw"] == "nothing"
    assert split_of("paper-test", 0, "runs/none/policy.safetensors")["policy_saw"] is None
    assert split_label(split_of("paper-test", 0, "pretrained")) == \
        "test seeds; scenario used in development (not held out)"
    assert split_label(split_of("scale-2", 0, "pretrained")) == "test seeds; held out"


def test_a_run_folder_tells_what_its_policy_saw(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_text("env: {scenario: paper-train, num_envs: 2}\n")  # the run's record
    policy = str(run / "policy.safetensors")
    assert split_of("paper-train", 0, policy)["policy_saw"] == "training"
    assert split_of("paper-test", 0, policy)["policy_saw"] == "nothing"  # no quick evaluation ran
    fields = "iteration,scenario,seed"
    (run / "quick_eval.csv").write_text(f"{fields}\n1,paper-random-goals,12345\n")
    assert split_of("paper-random-goals", 1, policy)["policy_saw"] == "development"
    (run / "quick_eval.csv").write_text(f"{fields}\n1,,\n")  # an older record: unknown
    assert split_of("paper-random-goals", 1, policy)["policy_saw"] is None
    (run / "quick_eval.csv").unlink()
    (run / "config.yaml").write_text("env: {scenario: paper-train, num_envs: 2}\n"
                                     "run: {init_from: mrtanav/pretrained/policy.safetensors}\n")
    assert split_of("paper-test", 0, policy)["policy_saw"] is None  # inherits what its start weights saw


def test_results_record_their_split(tmp_path):
    res = evaluate("nearest-goal", "paper-test", 0.01, tmp_path / "ev", num_envs=2, seed=1)
    assert res["split"] == {"family": "paper", "split": "test", "training_distribution": False,
                            "policy_saw": "nothing"}


def test_tai_is_shown_with_the_success_rate():
    table = markdown_table([{"method": "crashes", "tai": 0.98, "success_rate": 0.06},
                            {"method": "good", "tai": 1.0, "success_rate": 0.995}])
    crash, good = (line for line in table.splitlines() if line.startswith("| crashes") or line.startswith("| good"))
    assert "0.98 (at 6% success; **success < 50%: TAI alone misleads**)" in crash
    assert "1 (at 99.5% success)" in good and "misleads" not in good
