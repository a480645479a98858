"""The sweep driver without running trials: what it hands to Ray Tune, the trial states it records,
and its refusals (Ray's init and Tuner replaced by stand-ins)."""

import json

import pytest
import ray
import yaml
from ray import tune
from ray.tune import schedulers

from mrtanav.sweep import runner

SPEC = {"name": "w", "config": "fast", "steps": 64, "seeds": [0, 1], "grid": {"ppo.lr": [1e-3, 5e-4]},
        "resources": {"cpu": 1, "gpu": 0}, "max_concurrent": 3,
        "asha": {"grace_period": 2, "reduction_factor": 3, "max_t": 9}}


@pytest.fixture()
def fake_tune(monkeypatch):
    seen = {}

    class Tuner:
        def __init__(self, trainable, param_space, tune_config, run_config):
            seen.update(param_space=param_space, tune_config=tune_config, run_config=run_config)

        def fit(self):
            seen["fit"] = True

    monkeypatch.setattr(tune, "Tuner", Tuner)
    monkeypatch.setattr(schedulers, "ASHAScheduler", lambda **kw: ("asha", kw))
    monkeypatch.setattr(ray, "init", lambda **kw: seen.setdefault("init", kw))
    monkeypatch.setattr(ray, "shutdown", lambda: seen.setdefault("shutdown", True))
    return seen


def test_tuner_gets_the_pending_trials_asha_and_placement(tmp_path, fake_tune):
    out = tmp_path / "sw"
    (out / "trials" / "s0-seed1").mkdir(parents=True)
    (out / "trials" / "s0-seed1" / "trial.json").write_text("{}")  # finished
    (out / "trials" / "s1-seed0").mkdir(parents=True)
    (out / "trials" / "s1-seed0" / "status.json").write_text(json.dumps({"status": "failed"}))
    out.mkdir(exist_ok=True)
    runner.run_sweep(SPEC, tmp_path / "first", log=lambda m: None)  # a fresh folder: all four
    assert fake_tune["param_space"]["trial"] == {"grid_search": ["s0-seed0", "s0-seed1", "s1-seed0", "s1-seed1"]}
    (out / "sweep.yaml").write_text((tmp_path / "first" / "sweep.yaml").read_text())
    states = runner.run_sweep(SPEC, out, resume=True, log=lambda m: None)
    # the finished trial is kept; the failed one is retried
    assert fake_tune["param_space"]["trial"] == {"grid_search": ["s0-seed0", "s1-seed0", "s1-seed1"]}
    assert states["s0-seed1"] == "finished" and states["s1-seed0"] == "failed"
    cfg = fake_tune["tune_config"]
    assert cfg.metric == "score" and cfg.mode == "max" and cfg.max_concurrent_trials == 3
    assert cfg.scheduler == ("asha", {"grace_period": 2, "max_t": 9, "reduction_factor": 3.0})
    assert fake_tune["init"]["include_dashboard"] is False and fake_tune["shutdown"]


def test_driver_records_early_stops_and_failures(tmp_path):
    class Trial:
        def __init__(self, tid, result):
            self.config, self.last_result, self.error_file = {"trial": tid}, result, "/x/error.txt"

    said = []
    cb = runner._callback(tmp_path, said.append, 2)
    (tmp_path / "trials" / "a").mkdir(parents=True)
    (tmp_path / "trials" / "b").mkdir(parents=True)
    (tmp_path / "trials" / "b" / "trial.json").write_text("{}")
    a, b = Trial("a", {"score": 0.4}), Trial("b", {"score": 0.9})
    cb.on_trial_complete(0, [a, b], a)  # ended by the scheduler: no trial.json
    cb.on_trial_complete(0, [a, b], b)
    assert runner.trial_state(tmp_path, "a") == "stopped" and runner.trial_state(tmp_path, "b") == "finished"
    assert not (tmp_path / "trials" / "b" / "status.json").exists()
    cb.on_trial_error(0, [a, b], Trial("c", {}))
    assert runner.trial_state(tmp_path, "c") == "failed" and "c: failed" in said[-1]


def test_refusals(tmp_path, fake_tune):
    runner.run_sweep(SPEC, tmp_path, log=lambda m: None)
    with pytest.raises(ValueError, match="pass --resume"):
        runner.run_sweep(SPEC, tmp_path, log=lambda m: None)
    with pytest.raises(ValueError, match="no sweep in"):
        runner.run_sweep(SPEC, tmp_path / "empty", resume=True, log=lambda m: None)
    with pytest.raises(ValueError, match=r"the spec differs .*: spec\.seeds: recorded \[0, 1\] vs now \[0\]; trials: "
                                         r".*; only resources, max_concurrent, threads may change"):
        runner.run_sweep({**SPEC, "seeds": [0]}, tmp_path, resume=True, log=lambda m: None)
    runner.run_sweep({**SPEC, "max_concurrent": 1, "resources": {"cpu": 2}}, tmp_path, resume=True,
                     log=lambda m: None)  # placement may change


def test_a_sweep_recorded_before_a_new_spec_key_resumes(tmp_path, fake_tune):
    """A sweep.yaml written before final.shield existed (the key absent) resumes: the absent key is
    its default, the behaviour the sweep started with; a real change is still refused."""
    runner.run_sweep(SPEC, tmp_path, log=lambda m: None)
    path = tmp_path / "sweep.yaml"
    record = yaml.safe_load(path.read_text())
    del record["spec"]["final"]["shield"]
    path.write_text(yaml.safe_dump(record, sort_keys=False))
    runner.run_sweep(SPEC, tmp_path, resume=True, log=lambda m: None)
    with pytest.raises(ValueError, match=r"spec\.final\.shield: recorded False vs now True"):
        runner.run_sweep({**SPEC, "final": {**SPEC.get("final", {}), "shield": True}}, tmp_path, resume=True,
                         log=lambda m: None)


def test_seeds_runs_a_subset_of_the_spec(tmp_path, fake_tune):
    logs = []
    runner.run_sweep(SPEC, tmp_path / "some", seeds=[1], log=logs.append)
    assert fake_tune["param_space"]["trial"] == {"grid_search": ["s0-seed1", "s1-seed1"]}
    assert "2 settings x 1 seeds = 2 trials" in logs[0]
    for bad, why in (([2], r"--seeds 2: expected distinct seeds among the spec's \[0, 1\] \(\[2\] are not\)"),
                     ([1, 1], "expected distinct seeds")):
        with pytest.raises(ValueError, match=why):
            runner.run_sweep(SPEC, tmp_path / "bad", seeds=bad, log=lambda m: None)
    assert not (tmp_path / "bad" / "sweep.yaml").exists()


def test_trials_are_named_by_their_setting_and_seed(tmp_path, fake_tune):
    """Ray Tune shows ``s1-seed0 ppo.lr=0.0005`` (and a ``setting`` parameter), not only the id."""
    from ray.tune.search.variant_generator import generate_variants

    record = runner.plan(runner.load_sweep(SPEC))
    assert runner.trial_name(record, "s1-seed0") == "s1-seed0 ppo.lr=0.0005"
    assert runner.trial_dirname(record, "s0-seed1") == "s0-seed1_ppo.lr=0.001"
    long = {**record, "settings": [{**record["settings"][0], "label": "x=" + "9" * 200}]}
    assert len(runner.trial_name(long, "s0-seed0")) == 80 and runner.trial_name(long, "s0-seed0").endswith("...")
    with pytest.raises(ValueError, match=r"trial 's9-seed0': not a trial of this sweep \(expected one of s0-seed0"):
        runner.trial_name(record, "s9-seed0")
    variants = [v for _, v in generate_variants(runner.param_space(record, ["s0-seed0", "s1-seed1"]))]
    assert variants == [{"trial": "s0-seed0", "setting": "ppo.lr=0.001"},
                        {"trial": "s1-seed1", "setting": "ppo.lr=0.0005"}]

    runner.run_sweep(SPEC, tmp_path / "named", log=lambda m: None)  # what the driver hands to Tune

    class Trial:
        config = {"trial": "s1-seed1", "setting": "ppo.lr=0.0005"}

    cfg = fake_tune["tune_config"]
    assert cfg.trial_name_creator(Trial()) == "s1-seed1 ppo.lr=0.0005"
    assert cfg.trial_dirname_creator(Trial()) == "s1-seed1_ppo.lr=0.0005"
    assert fake_tune["param_space"]["trial"] == {"grid_search": ["s0-seed0", "s0-seed1", "s1-seed0", "s1-seed1"]}
