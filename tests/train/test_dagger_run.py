"""A recipe's dagger stage: it distils the expert into the student round by round, resumes bit for
bit after an interruption, hands its weights to the next (PPO) stage, and refuses what it cannot run."""

import csv

import pytest
import torch
from safetensors.torch import load_file

from mrtanav.train import dagger_run
from mrtanav.train.recipe import load_recipe, train_recipe
from mrtanav.utils.config import ConfigError

# a tiny student (the fast any-N network) on paper-train: 4 worlds x 2 robots x 8 steps = 64 robot-steps a round
SMALL = {"env.num_envs": 4, "ppo.rollout_steps": 8, "ppo.minibatch_size": 32, "ppo.microbatch_size": 32,
         "ppo.epochs": 1, "run.checkpoint_every": 1}
IMITATION = {"steps_per_round": 8, "epochs": 2, "minibatch_size": 64, "lr": 3e-3, "beta0": 1.0, "beta_decay": 0.5}


def _recipe(dagger_steps=192, then_ppo=False):
    stages = [{"name": "distil", "kind": "dagger", "config": "fast-any-n", "steps": dagger_steps, "set": SMALL,
               "init": "none", "imitation": IMITATION}]
    if then_ppo:
        stages.append({"name": "finetune", "config": "fast-any-n", "steps": 64, "set": SMALL})
    return {"name": "tiny-dagger", "stages": stages, "eval": {"every": 0}}


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_a_dagger_stage_then_ppo_runs_and_chains_its_weights(tmp_path):
    out = tmp_path / "run"
    summary = train_recipe(_recipe(then_ppo=True), out, seed=0, quiet=True, log=lambda s: None)
    rows = _rows(out / "1-distil" / "progress.csv")
    assert [int(r["round"]) for r in rows] == [0, 1, 2]  # ceil(192 / 64) rounds
    assert [float(r["beta"]) for r in rows] == [1.0, 0.5, 0.25]
    assert all(int(r["samples"]) > 0 for r in rows) and int(rows[-1]["robot_steps"]) == 192
    assert summary["stages"][0] == {**summary["stages"][0], "stage": "distil", "iterations": 3, "robot_steps": 192}
    # the fine-tuning stage started from the distilled weights (its config records where they came from)
    assert (out / "2-finetune" / "policy.safetensors").is_file() and (out / "policy.safetensors").is_file()
    assert "1-distil/policy.safetensors" in (out / "2-finetune" / "config.yaml").read_text()


def test_an_interrupted_dagger_stage_resumes_bitwise(tmp_path, monkeypatch):
    whole = tmp_path / "whole"
    train_recipe(_recipe(), whole, seed=0, quiet=True, log=lambda s: None)
    real = dagger_run._Stage.round

    def stop_at_two(self, r, per_round):
        if r == 2:
            raise KeyboardInterrupt
        return real(self, r, per_round)

    monkeypatch.setattr(dagger_run._Stage, "round", stop_at_two)
    cut = tmp_path / "cut"
    with pytest.raises(KeyboardInterrupt):
        train_recipe(_recipe(), cut, seed=0, quiet=True, log=lambda s: None)
    assert len(_rows(cut / "1-distil" / "progress.csv")) == 2 and not (cut / "1-distil" / "policy.safetensors").exists()
    monkeypatch.setattr(dagger_run._Stage, "round", real)
    train_recipe(_recipe(), cut, seed=0, resume=True, quiet=True, log=lambda s: None)
    a, b = load_file(whole / "policy.safetensors"), load_file(cut / "policy.safetensors")
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    assert _rows(whole / "1-distil" / "progress.csv")[-1]["train_loss"] == \
        _rows(cut / "1-distil" / "progress.csv")[-1]["train_loss"]


@pytest.mark.parametrize("change, words", [
    ({"imitation": {**IMITATION, "rounds": 3}}, "imitation.rounds: set by the stage's steps"),
    ({"imitation": {**IMITATION, "bogus": 1}}, "bogus"),
    ({"imitation": {**IMITATION, "beta0": 2.0}}, "beta0"),
    ({"set": {**SMALL, "env.mix": [{"scenario": "scale-4", "num_envs": 2}]}}, "env.mix: a dagger stage"),
    ({"kind": "ppo"}, "imitation: only a dagger stage takes imitation keys"),
    ({"kind": "bc"}, "kind"),
])
def test_what_a_dagger_stage_cannot_run_is_refused(change, words):
    rec = _recipe()
    rec["stages"][0].update(change)
    with pytest.raises(ConfigError, match=words):
        load_recipe(rec)


def _two_dagger_stages(carry=True, second_scenario=None, first_kind="dagger"):
    first = {"name": "distil", "kind": first_kind, "config": "fast-any-n", "steps": 128, "set": SMALL,
             "init": "none"}
    if first_kind == "dagger":
        first["imitation"] = IMITATION
    second_set = {**SMALL, **({"env.scenario": second_scenario} if second_scenario else {})}
    second = {"name": "more", "kind": "dagger", "config": "fast-any-n", "steps": 64, "set": second_set,
              "imitation": {**IMITATION, "carry": carry}}
    return {"name": "carry", "stages": [first, second], "eval": {"every": 0}}


def test_carry_starts_a_stage_with_the_previous_stages_samples(tmp_path):
    out = tmp_path / "run"
    train_recipe(_two_dagger_stages(), out, seed=0, quiet=True, log=lambda s: None)
    first = _rows(out / "1-distil" / "progress.csv")
    second = _rows(out / "2-more" / "progress.csv")
    assert len(second) == 1
    # round 0 of the second stage fit on the first stage's buffer and its own new samples
    assert int(second[0]["buffer"]) == int(first[-1]["buffer"]) + int(second[0]["samples"])
    carried = load_file(out / "1-distil" / "dagger.safetensors")["buffer/labels"]
    kept = load_file(out / "2-more" / "dagger.safetensors")["buffer/labels"]
    assert torch.equal(kept[:len(carried)], carried)
    plain = tmp_path / "plain"
    train_recipe(_two_dagger_stages(carry=False), plain, seed=0, quiet=True, log=lambda s: None)
    assert int(_rows(plain / "2-more" / "progress.csv")[0]["buffer"]) == int(second[0]["samples"])


def test_carry_refusals(tmp_path):
    with pytest.raises(ConfigError, match="no DAgger checkpoint next to run.init_from"):
        train_recipe(_two_dagger_stages(first_kind="ppo"), tmp_path / "a", seed=0, quiet=True, log=lambda s: None)
    with pytest.raises(ValueError, match="one buffer holds one team size, goal count and view"):
        train_recipe(_two_dagger_stages(second_scenario="scale-4"), tmp_path / "b", seed=0, quiet=True,
                     log=lambda s: None)


def test_carry_from_starts_a_student_of_another_size_with_those_samples(tmp_path):
    train_recipe(_two_dagger_stages(carry=False), tmp_path / "first", seed=0, quiet=True, log=lambda s: None)
    samples = tmp_path / "first" / "1-distil" / "dagger.safetensors"
    stage = {"name": "wide", "kind": "dagger", "config": "fast-any-n", "steps": 64, "init": "none",
             "set": {**SMALL, "fast_network.width": 48},
             "imitation": {**IMITATION, "carry": True, "carry_from": str(samples)}}
    train_recipe({"name": "from", "stages": [stage], "eval": {"every": 0}}, tmp_path / "wide", seed=0, quiet=True,
                 log=lambda s: None)
    carried = load_file(samples)["buffer/labels"]
    kept = load_file(tmp_path / "wide" / "1-wide" / "dagger.safetensors")
    assert torch.equal(kept["buffer/labels"][:len(carried)], carried)
    assert kept["model/set_a_weight"].shape[-1] == 48  # a student the first stage's weights could not start
    with pytest.raises(ConfigError, match="carry_from: needs imitation.carry"):
        load_recipe({**_recipe(), "stages": [{**stage, "imitation": {**IMITATION, "carry_from": str(samples)}}]})
    missing = {**stage, "imitation": {**stage["imitation"], "carry_from": str(tmp_path / "none.safetensors")}}
    with pytest.raises(ConfigError, match="carry_from: no such file"):
        train_recipe({"name": "x", "stages": [missing], "eval": {"every": 0}}, tmp_path / "x", seed=0, quiet=True,
                     log=lambda s: None)


@pytest.mark.parametrize("shield", [True, False])
def test_imitation_shield_drives_the_student_behind_the_shield(tmp_path, monkeypatch, shield):
    from mrtanav.policies.shield_policy import ShieldedPolicy

    calls = []
    real = ShieldedPolicy.act

    def spy(self, obs, deterministic=True):
        out = real(self, obs, deterministic)
        calls.append(out.actions.shape)
        return out

    monkeypatch.setattr(ShieldedPolicy, "act", spy)
    recipe = _recipe(dagger_steps=64)
    recipe["stages"][0]["imitation"] = {**IMITATION, "beta0": 0.0, "shield": shield}
    train_recipe(recipe, tmp_path / "run", seed=0, quiet=True, log=lambda s: None)
    # one shielded decision of every world's robots per collected step, or none
    assert len(calls) == (IMITATION["steps_per_round"] if shield else 0)
    assert all(c == (4, 2, 2) for c in calls)


def test_shield_labels_projects_every_label_and_needs_the_shield(tmp_path, monkeypatch):
    from mrtanav.policies.shield_policy import ShieldedPolicy

    seen = []
    real_allowed = ShieldedPolicy.allowed

    def spy(self, obs):
        allowed = real_allowed(self, obs)
        seen.append(allowed)
        return allowed

    monkeypatch.setattr(ShieldedPolicy, "allowed", spy)
    labelled = []
    real_collect = dagger_run.Collector.collect

    def keep(self, *args, **kwargs):
        def hook(state, labels, executed):
            labelled.append(labels.reshape(-1, 2).clone())
        self.on_step = hook
        return real_collect(self, *args, **kwargs)

    monkeypatch.setattr(dagger_run.Collector, "collect", keep)
    recipe = _recipe(dagger_steps=64)
    recipe["stages"][0]["imitation"] = {**IMITATION, "shield": True, "shield_labels": True}
    train_recipe(recipe, tmp_path / "run", seed=0, quiet=True, log=lambda s: None)
    assert len(labelled) == len(seen) == IMITATION["steps_per_round"]  # one projection per step
    for allowed, labels in zip(seen, labelled):
        k = labels[:, 0] * 17 + labels[:, 1]
        assert bool(allowed.gather(-1, k.unsqueeze(-1)).all())  # every label is an admissible class
    recipe["stages"][0]["imitation"] = {**IMITATION, "shield_labels": True}
    with pytest.raises(ConfigError, match="imitation.shield_labels: needs imitation.shield true"):
        train_recipe(recipe, tmp_path / "bad", seed=0, quiet=True, log=lambda s: None)


def test_the_shield_section_sets_the_shield_a_stage_drives_behind():
    """shield.margin (the train config's shield section) reaches the shield of a DAgger stage and of PPO."""
    from mrtanav.policies.shield import PARKED
    from mrtanav.train.config import load_train_config, read_train_config_data, set_keys
    from mrtanav.train.trainer import Trainer

    def cfg(**extra):
        return load_train_config(set_keys(read_train_config_data("fast-any-n"), {**SMALL, "ppo.shield": True, **extra}))

    exact = cfg(**{"shield.margin": 0.0})
    task = exact.scenario().task
    assert Trainer(exact).policy.core.clearance[PARKED] == pytest.approx(task.robot_factor * task.R)
    stage = dagger_run._Stage(exact, dagger_run.imitation_config({**IMITATION, "shield": True}))
    assert stage.driver.core.clearance[PARKED] == pytest.approx(task.robot_factor * task.R)
    assert Trainer(cfg()).policy.core.clearance[PARKED] == pytest.approx(task.robot_factor * task.R + 0.02)
    with pytest.raises(ConfigError, match="shield"):
        cfg(**{"shield.bogus": 1})
