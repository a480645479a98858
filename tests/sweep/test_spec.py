"""Sweep specs: settings (grid x seeded search draws), trials, and refusals naming the key."""

from pathlib import Path

import numpy as np
import pytest

from mrtanav.sweep.runner import plan
from mrtanav.sweep.spec import PAPER_LEVEL, load_sweep
from mrtanav.utils.config import ConfigError

BASE = {"config": "fast", "steps": 1000, "seeds": [0, 1]}


def test_grid_is_the_cross_product_in_order_and_trials_cross_seeds():
    sw = load_sweep({**BASE, "grid": {"ppo.lr": [1e-3, 5e-4], "ppo.c2": [0.01, 0.0]}, "set": {"env.num_envs": 4}})
    assert sw.settings() == [{"ppo.lr": 1e-3, "ppo.c2": 0.01}, {"ppo.lr": 1e-3, "ppo.c2": 0.0},
                             {"ppo.lr": 5e-4, "ppo.c2": 0.01}, {"ppo.lr": 5e-4, "ppo.c2": 0.0}]
    rec = plan(sw)
    assert [t["id"] for t in rec["trials"]][:3] == ["s0-seed0", "s0-seed1", "s1-seed0"] and len(rec["trials"]) == 8
    assert rec["trials"][2]["changes"] == {"env.num_envs": 4, "ppo.lr": 1e-3, "ppo.c2": 0.0}
    assert rec["settings"][1]["label"] == "ppo.lr=0.001, ppo.c2=0"


def test_search_draws_are_seeded_and_in_range():
    spec = {**BASE, "search": {"ppo.lr": {"loguniform": [1e-4, 1e-2]}, "ppo.epochs": {"choice": [2, 4]}},
            "samples": 50, "seed": 7}
    a, b = load_sweep(spec).settings(), load_sweep(spec).settings()
    assert a == b and len(a) == 50
    lr = np.array([s["ppo.lr"] for s in a])
    assert lr.min() >= 1e-4 and lr.max() <= 1e-2 and {s["ppo.epochs"] for s in a} == {2, 4}
    assert np.median(np.log10(lr)) == pytest.approx(-3.0, abs=0.4)  # log-uniform: centred on the log scale
    assert load_sweep({**spec, "seed": 8}).settings() != a


def test_recipe_spec_and_default_quality():
    sw = load_sweep({"recipe": "pretrained", "seeds": [0, 1, 2, 3, 4]})
    assert len(sw.recipe_config().stages) == 2 and len(plan(sw)["trials"]) == 5
    assert sw.quality_rules()["paper"] == PAPER_LEVEL and PAPER_LEVEL["timeout_pct"] == ("<=", 0.746)


@pytest.mark.parametrize("bad, match", [
    ({**BASE, "grid": {"ppo.lrr": [1.0]}}, "setting ppo.lrr=1 in stage train: unknown key 'ppo.lrr'"),
    ({**BASE, "grid": {"ppo.lr": [2.0]}}, "ppo.lr: 2.0 is out of range"),
    ({**BASE, "grid": {"ppo.lr": []}}, "grid.ppo.lr: expected a non-empty list"),
    ({**BASE, "search": {"ppo.lr": {"loguniform": [0.0, 1.0]}}}, "search.ppo.lr.loguniform"),
    ({**BASE, "search": {"ppo.lr": {"normal": [0, 1]}}}, "search.ppo.lr: expected one of"),
    ({"recipe": "pretrained", "config": "fast"}, "give exactly one"),
    ({"config": "fast"}, "steps: required with config"),
    ({**BASE, "seeds": [1, 1]}, "distinct seeds"),
    ({**BASE, "score": {"scenario": "paper-test"}}, "test-only scenario"),
    ({**BASE, "score": {"metric": "makespan_s"}}, "not a quick-evaluation metric"),
    ({**BASE, "quality": {"paper": {"tai": ["=", 1]}}}, "quality.paper.tai"),
    ({**BASE, "final": {"scenarios": ["nope"]}}, "nope"),
    ({**BASE, "resources": {"cpu": -1}}, "resources.cpu: -1.0 is out of range"),
    ({**BASE, "asha": {"grace_periodd": 2}}, "unknown key 'asha.grace_periodd'"),
])
def test_bad_specs_are_refused_naming_the_key(bad, match):
    with pytest.raises((ConfigError, ValueError), match=match):
        load_sweep(bad)


@pytest.mark.parametrize("path", sorted(str(p) for p in Path("sweeps").glob("*.yaml")))
def test_every_bundled_sweep_spec_loads(path):
    """The specs the Makefile and docs name (sweeps/*.yaml) are valid: every stage's config and every
    final scenario is checked at load time, so a stale key fails here rather than hours into a sweep."""
    sw = load_sweep(path)
    assert sw.seeds and plan(sw)["trials"]
