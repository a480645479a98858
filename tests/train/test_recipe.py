"""Recipes: the shipped runs restated as schedules, stages chained by weights, resume, refusals."""

import json

import pytest
import torch
import yaml
from safetensors.torch import load_file

from mrtanav.train.config import load_train_config
from mrtanav.train.diff import differences
from mrtanav.train.recipe import load_recipe, train_recipe
from mrtanav.utils.config import ConfigError, to_dict

TINY = {"env.num_envs": 2, "ppo.rollout_steps": 8, "ppo.minibatch_size": 16, "ppo.epochs": 1,
        "run.checkpoint_every": 1}


def _resolved(data: dict) -> dict:
    d = to_dict(load_train_config(data).resolved())
    for k in ("name", "description"):
        d.pop(k)
    d["run"].pop("init_from")  # where the original stage's weights came from: a folder of that run
    return d


# each recipe stage against the resolved config the shipped run recorded, with what we know differs:
# the budget and lr_final of a stage that was stopped by hand (its schedule is restated), and the
# stage-1/2 records of Long et al., written before long_network existed (they ran squashed heads)
SHIPPED = {
    "pretrained": [("docs/results/stage1-config.yaml", {"run.total_steps": 1925120,
                                                        "ppo.lr_final": 7.116803278688524e-4}),
                   ("mrtanav/pretrained/config.yaml", {})],
    "long": [("docs/results/long/stage1-config.yaml", {"run.total_steps": 1335296, "long_network.squash": True,
                                                       "ppo.lr_final": 1.8012295081967214e-4}),
             ("docs/results/long/stage2-config.yaml", {"run.total_steps": 602112, "long_network.squash": True,
                                                       "ppo.lr_final": 1.281967213114754e-4}),
             ("docs/results/long/stage3-config.yaml", {})],
    "any-n": [("mrtanav/pretrained/any-n-v1/config.yaml", {})],  # any-n-v1 (shipped as any-n until 2026-12-22)
}


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_recipes_are_the_shipped_runs(name):
    rec = load_recipe(name)
    assert len(rec.stages) == len(SHIPPED[name])
    for k, (path, known) in enumerate(SHIPPED[name]):
        data = yaml.safe_load(open(path))
        for key, v in known.items():
            sec, leaf = key.split(".")
            data.setdefault(sec, {})[leaf] = v
        assert differences(_resolved(data), _resolved(to_dict(rec.stage_config(k)))) == [], (name, k)


def test_stopped_stage_lr_reaches_the_stopped_runs_rate():
    """lr_final = lr + (lr_final - lr) * 469 / 1464: iteration 469 of the 6M-step schedule (1,465 iterations)."""
    from mrtanav.train.ppo import iterations_for, learning_rate

    cfg = load_recipe("pretrained").stage_config(0)
    n = iterations_for(cfg.run.total_steps, 32 * 64 * 2)
    assert n == 470
    assert learning_rate(cfg.ppo, n - 1, n) == pytest.approx(1e-3 + (1e-4 - 1e-3) * 469 / 1464, rel=1e-12)
    original = load_train_config(yaml.safe_load(open("docs/results/stage1-config.yaml")))
    for it in (0, 100, 469):
        assert learning_rate(cfg.ppo, it, n) == pytest.approx(learning_rate(original.ppo, it, 1465), rel=1e-9)


def _tiny(tmp_path, lr2: float = 0.0) -> dict:
    return {"name": "tiny", "eval": {"every": 0}, "stages": [
        {"name": "one", "config": "fast", "steps": 64, "set": TINY},
        {"name": "two", "config": "fast", "steps": 64, "set": {**TINY, "ppo.lr": lr2, "ppo.lr_final": lr2}}]}


def test_stages_chain_weights_and_resume_keeps_finished_stages(tmp_path):
    out = tmp_path / "run"
    rec = train_recipe(_tiny(tmp_path), out, seed=3, quiet=True, log=lambda s: None)
    assert [s["iterations"] for s in rec["stages"]] == [2, 2] and rec["robot_steps"] == 128
    one, two, final = (load_file(out / f) for f in ("1-one/policy.safetensors", "2-two/policy.safetensors",
                                                    "policy.safetensors"))
    assert all(torch.equal(two[k], final[k]) for k in final)
    assert all(torch.equal(one[k], two[k]) for k in one)  # stage 2 at lr 0 keeps stage 1's weights exactly
    recorded = yaml.safe_load((out / "recipe.yaml").read_text())
    assert recorded["seed"] == 3 and recorded["stages"][1]["config"]["ppo"]["lr"] == 0.0
    with pytest.raises(ValueError, match="pass --resume"):
        train_recipe(_tiny(tmp_path), out, quiet=True, log=lambda s: None)
    stamp = (out / "1-one" / "policy.safetensors").stat().st_mtime_ns
    said: list[str] = []
    train_recipe(_tiny(tmp_path), out, seed=3, resume=True, quiet=True, log=said.append)
    assert said == ["stage 1/2 one: finished earlier, kept", "stage 2/2 two: finished earlier, kept"]
    assert (out / "1-one" / "policy.safetensors").stat().st_mtime_ns == stamp


def test_an_interrupted_stage_resumes_from_its_checkpoint(tmp_path):
    out = tmp_path / "run"
    calls = []

    def hook(folder, e):
        def on_iteration(trainer, row):
            calls.append((folder.name, trainer.counters.iteration))
            if folder.name == "2-two" and len(calls) == 4:  # before iteration 2 is saved
                raise KeyboardInterrupt
        return on_iteration

    spec = _tiny(tmp_path, lr2=1e-3)
    spec["eval"] = {"every": 1}
    with pytest.raises(KeyboardInterrupt):
        train_recipe(spec, out, quiet=True, make_hook=hook, log=lambda s: None)
    assert not (out / "policy.safetensors").exists() and (out / "2-two" / "checkpoint.safetensors").exists()
    rec = train_recipe(spec, out, resume=True, quiet=True, make_hook=hook, log=lambda s: None)
    assert calls == [("1-one", 1), ("1-one", 2), ("2-two", 1), ("2-two", 2), ("2-two", 2)]  # from iteration 1
    assert rec["stages"][1]["iterations"] == 2 and (out / "policy.safetensors").exists()


@pytest.mark.parametrize("bad, match", [
    ({"stages": []}, "at least one stage"),
    ({"stages": [{"name": "a", "config": "fast", "steps": 5}, {"name": "a", "config": "fast", "steps": 5}]},
     "must differ"),
    ({"stages": [{"name": "a", "config": "fast", "steps": 0}]}, r"stages\[0\].steps: 0 is out of range"),
    ({"stages": [{"name": "a", "config": "fast", "steps": 5, "set": {"ppo.lrr": 1}}]}, "unknown key 'ppo.lrr'"),
    ({"stages": [{"name": "a/b", "config": "fast", "steps": 5}]}, "names a folder"),
    ({"stagess": []}, "unknown key 'stagess'"),
])
def test_bad_recipes_are_refused_naming_the_key(bad, match):
    with pytest.raises(ConfigError, match=match):
        load_recipe(bad)


@pytest.mark.slow
def test_any_n_worlds_recipe_is_the_shipped_run():
    """Every stage of the recorded run (docs/results/any-n-worlds/run/recipe.yaml, resolved configs) is
    the bundled recipe's, and the shipped config is that of the stage whose weights ship (shipped.json)."""
    rec = load_recipe("any-n-worlds")
    recorded = yaml.safe_load(open("docs/results/any-n-worlds/run/recipe.yaml"))["stages"]
    assert [s["name"] for s in recorded] == [s.name for s in rec.stages]
    for k, st in enumerate(recorded):
        assert differences(_resolved(st["config"]), _resolved(to_dict(rec.stage_config(k)))) == [], k
    shipped = yaml.safe_load(open("mrtanav/pretrained/any-n-worlds/config.yaml"))
    stage = json.load(open("docs/results/any-n-worlds/run/shipped.json"))["stage"]
    assert stage == "2-small-teams"  # chosen on validation seeds: docs/results/any-n-worlds/legs.md
    k = [s["folder"] for s in recorded].index(stage)
    assert differences(_resolved(shipped), _resolved(recorded[k]["config"])) == []


def test_distil_v3_recipe_chains_one_network_into_leg_13b_ppo():
    """distil-any-n-v3 (docs/results/distil/legs.md, leg 14): each stage starts from the previous one's
    weights, so every stage builds the same network; DAgger stages run behind the shield with projected
    labels over N = 4, 8, 8, 16, and the last stage is leg 13b's PPO (runs/ft-11's command)."""
    rec = load_recipe("distil-any-n-v3")
    cfgs = [rec.stage_config(k) for k in range(len(rec.stages))]
    nets = [to_dict(c.fast_network) for c in cfgs]
    assert all(n == nets[0] for n in nets)
    assert (nets[0]["assign"], nets[0]["assign_attend"], nets[0]["goal_rank"]) == ("sinkhorn", 3.0, "free_first")
    assert [s.kind for s in rec.stages] == ["dagger"] * 4 + ["ppo"]
    assert [c.env.scenario for c in cfgs[:4]] == ["scale-4", "scale-8", "dense-8", "scale-16"]
    assert rec.stages[0].init == "none" and all(s.init == "previous" for s in rec.stages[1:])
    assert all(s.imitation["shield"] and s.imitation["shield_labels"] for s in rec.stages[:4])
    last = cfgs[-1]
    assert (last.env.scenario, last.env.num_envs) == ("dense-8", 24)
    assert [(g.scenario, g.num_envs) for g in last.env.mix] == [("scale-16", 16), ("scale-8", 16)]
    assert (last.ppo.shield, last.ppo.shield_penalty, last.ppo.ref_kl, last.ppo.ref_kl_final) == (True, 0.5, 0.3, 0.0)
    assert (last.ppo.lr, last.ppo.lr_final, last.run.total_steps) == (3e-4, 3e-5, 1_000_000)


def test_distil_v4_recipe_is_v3_with_ppo_before_the_scale_16_rounds():
    """distil-any-n-v4 (legs.md, leg 17): v3's first three stages unchanged (a v3 run's folders of them
    are kept by --resume), then v3's PPO for 2M steps, v3's scale-16 DAgger stage and v3's PPO again."""
    v3, v4 = load_recipe("distil-any-n-v3"), load_recipe("distil-any-n-v4")
    assert [s.name for s in v4.stages] == ["dagger-scale-4", "dagger-scale-8", "dagger-dense-8", "ppo-mix-1",
                                           "dagger-scale-16", "ppo-mix-2"]

    def cfg(rec, k):
        d = to_dict(rec.stage_config(k))
        d.pop("name")
        d["run"].pop("total_steps")
        return d

    for k4, k3 in ((0, 0), (1, 1), (2, 2), (3, 4), (4, 3), (5, 4)):
        assert cfg(v4, k4) == cfg(v3, k3), k4
    assert v4.stages[:3] == v3.stages[:3] and v4.stages[4] == v3.stages[3]
    assert [s.steps for s in v4.stages[3::2]] == [2_000_000, 1_000_000]


def test_distil_v5_recipe_is_v3_with_a_longer_ppo_stage():
    """distil-any-n-v5 (legs.md, leg 14b): v3's stages, the last one run for 2M robot-steps."""
    v3, v5 = load_recipe("distil-any-n-v3"), load_recipe("distil-any-n-v5")
    assert v5.stages[:4] == v3.stages[:4] and [s.steps for s in v5.stages[4:]] == [2_000_000]
    a, b = to_dict(v3.stage_config(4)), to_dict(v5.stage_config(4))
    for d in (a, b):
        d.pop("name")
    assert a["run"].pop("total_steps") == 1_000_000 and b["run"].pop("total_steps") == 2_000_000 and a == b


def test_distil_v6_recipe_is_v5_with_the_endgame_curriculum():
    """distil-any-n-v6 (legs.md, leg 21): v5's stages with a DAgger stage on dense-8 worlds begun with 5 of 8
    robots parked after dense-8 (its samples carried), and such worlds as a fourth PPO group."""
    v5, v6 = load_recipe("distil-any-n-v5"), load_recipe("distil-any-n-v6")
    assert [s.name for s in v6.stages] == [*[s.name for s in v5.stages[:3]], "dagger-endgame-8",
                                           *[s.name for s in v5.stages[3:]]]
    assert v6.stages[:3] == v5.stages[:3] and v6.stages[4] == v5.stages[3]
    end = v6.stage_config(3)
    assert end.scenario().starts.parked == 5 and end.scenario().n_robots == 8
    assert end.env.overrides == {**v5.stage_config(2).env.overrides, "starts_parked": 5}
    assert v6.stages[3].imitation["carry"] is True
    ppo5, ppo6 = v5.stage_config(4), v6.stage_config(5)
    assert [s.starts.parked for s in ppo6.mix_scenarios()] == [0, 0, 5]
    assert ppo6.env.num_envs + sum(g.num_envs for g in ppo6.env.mix) == \
        ppo5.env.num_envs + sum(g.num_envs for g in ppo5.env.mix)
    assert ppo6.ppo == ppo5.ppo and ppo6.run.total_steps == 2_000_000
