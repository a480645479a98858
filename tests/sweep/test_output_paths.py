"""A sweep writes only inside its --out: a final scenario given as a YAML path (absolute, with ``..``,
odd characters, a long name, the same stem twice) gets a safe folder name inside the trial's
``final/`` (issue 38: ``final.scenarios: [/abs/s.yaml]`` wrote ``/abs/s.yaml-seed0/``). Ray is not
run: the final evaluations' step is called directly, with the evaluation replaced by a stand-in."""

import json
from pathlib import Path

import pytest
import yaml

import mrtanav.eval.run as eval_run
from mrtanav.env.config import load_scenario
from mrtanav.eval.evaluated import EVAL_REQUIRED, FOLDER_NAME_MAX
from mrtanav.eval.metrics import METRICS
from mrtanav.sweep.runner import final_folders, run_finals
from mrtanav.sweep.spec import load_sweep
from mrtanav.utils.config import ConfigError, to_dict

BASE = {"config": "fast", "steps": 1000, "seeds": [0]}


def test_final_folder_names_are_one_safe_component_each():
    scenarios = ["paper-test", "/abs/x/s.yaml", "/abs/y/s.yml", "../../up.yaml", "/a/we ird$name.yaml",
                 "/a/" + "n" * 300 + ".yaml", "/a/....yaml", "paper-test.yaml"]
    names = final_folders(scenarios)
    assert names == {"paper-test": "paper-test", "/abs/x/s.yaml": "s", "/abs/y/s.yml": "s-2",
                     "../../up.yaml": "up", "/a/we ird$name.yaml": "we_ird_name",
                     "/a/" + "n" * 300 + ".yaml": "n" * FOLDER_NAME_MAX, "/a/....yaml": "scenario",
                     "paper-test.yaml": "paper-test-2"}
    assert final_folders(scenarios) == names  # the same spec, the same folders (a resumed trial finds its own)


def _results(scenario: str, seed: int) -> dict:
    """A results.json of every required key (what ``mrtanav eval`` writes, in short)."""
    values = {"number": 1.0, "integer": 1, "string": "x", "object": {}, "list": [], "boolean": False}
    out = {k: values[kind.type] for k, kind in EVAL_REQUIRED.items()}
    return {**out, "scenario": scenario, "seed": seed, **{m: 0.5 for m in METRICS},
            **{f"{m}_ci95": [0.4, 0.6] for m in METRICS}}


def _tree(root: Path, skip: Path) -> set[str]:
    return {str(p) for p in root.rglob("*") if skip not in p.parents and p != skip}


@pytest.fixture()
def stand_in(monkeypatch):
    """``mrtanav.eval.run.evaluate`` replaced: writes a results.json where it is asked to, records where."""
    calls: list[Path] = []

    def evaluate(policy, scenario, sim_hours, out, num_envs, seed, device, overwrite):
        out = Path(out)
        calls.append(out)
        specs.append(policy)
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(_results(scenario, seed)))
        return _results(scenario, seed)

    specs: list[str] = []
    monkeypatch.setattr(eval_run, "evaluate", evaluate)
    monkeypatch.setattr(evaluate, "specs", specs, raising=False)
    return calls


def test_final_evaluations_of_yaml_paths_stay_inside_out(tmp_path, stand_in):
    world = yaml.safe_dump(to_dict(load_scenario("paper-test")))
    a, b = tmp_path / "abs" / "s.yaml", tmp_path / "elsewhere" / "s.yaml"
    for p in (a, b):
        p.parent.mkdir()
        p.write_text(world)
    sw = load_sweep({**BASE, "final": {"scenarios": [str(a), str(b), "paper-test"], "seeds": [0, 1]}})
    out = tmp_path / "out"
    trial = out / "trials" / "s0-seed0"
    before = _tree(tmp_path, out)
    final = run_finals(sw, trial, "cpu")
    assert _tree(tmp_path, out) == before  # nothing created outside --out
    assert sorted(p.relative_to(trial).as_posix() for p in stand_in) == [
        "final/paper-test-seed0", "final/paper-test-seed1", "final/s-2-seed0", "final/s-2-seed1", "final/s-seed0",
        "final/s-seed1"]
    assert set(final) == {str(a), str(b), "paper-test"} and final[str(a)]["1"]["success_rate"] == 0.5

    stand_in.clear()  # a resumed trial: the finished evaluations are read back ...
    (trial / "final" / "s-2-seed1" / "results.json").write_text('{"method": ')  # ... but not a damaged one
    assert run_finals(sw, trial, "cpu") == final
    assert stand_in == [trial / "final" / "s-2-seed1"]


def test_final_shield_evaluates_each_scenario_behind_the_shield_too(tmp_path, stand_in):
    """final.shield: every scenario x seed again as ``<policy>+shield``, in ``<name>+shield-seed<k>/``,
    reported as the column ``<scenario>+shield``; the plain columns are unchanged."""
    sw = load_sweep({**BASE, "final": {"scenarios": ["paper-test", "scale-4"], "seeds": [0], "shield": True}})
    assert [c for c, _, _ in sw.final.columns()] == ["paper-test", "scale-4", "paper-test+shield", "scale-4+shield"]
    trial = tmp_path / "out" / "trials" / "s0-seed0"
    final = run_finals(sw, trial, "cpu")
    assert [p.relative_to(trial).as_posix() for p in stand_in] == [
        "final/paper-test-seed0", "final/scale-4-seed0", "final/paper-test+shield-seed0", "final/scale-4+shield-seed0"]
    policy = str(trial / "policy.safetensors")
    assert eval_run.evaluate.specs == [policy, policy, policy + "+shield", policy + "+shield"]
    assert list(final) == ["paper-test", "scale-4", "paper-test+shield", "scale-4+shield"]
    plain = load_sweep({**BASE, "final": {"scenarios": ["paper-test"], "seeds": [0]}})
    assert plain.final.columns() == [("paper-test", "paper-test", "")]  # the default: no shield column


def test_a_final_scenario_named_twice_is_refused():
    with pytest.raises(ConfigError, match="final.scenarios names paper-test more than once"):
        load_sweep({**BASE, "final": {"scenarios": ["paper-test", "paper-test"]}})


@pytest.mark.parametrize("text", ["[1]", '"stopped"', '{"status": "bogus"}', '{"status": ', ""])
def test_a_damaged_trial_status_counts_as_pending(tmp_path, text):
    from mrtanav.sweep.runner import trial_state

    (tmp_path / "trials" / "t").mkdir(parents=True)
    (tmp_path / "trials" / "t" / "status.json").write_text(text)
    assert trial_state(tmp_path, "t") == "pending"
    (tmp_path / "trials" / "t" / "status.json").write_text('{"status": "stopped"}')
    assert trial_state(tmp_path, "t") == "stopped"
