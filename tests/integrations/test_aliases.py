"""The adapters' old module paths (kept for one release): importing each warns and gives the very
objects of its new path in ``mrtanav.integrations``."""

import importlib
import sys

import pytest

ALIASES = [  # (old module, new module, framework, {old name: new name})
    ("mrtanav.env.gym_vector", "mrtanav.integrations.gymnasium", "gymnasium",
     {n: n for n in ("MRTAJointEnv", "MRTAVectorEnv", "flat_observation_space", "obs_to_vector", "vector_to_obs")}),
    ("mrtanav.env.gym_check", "mrtanav.integrations.gymnasium", "gymnasium", {"check_vector_env": "check_vector_env"}),
    ("mrtanav.env.sb3_vec", "mrtanav.integrations.sb3", "stable_baselines3",
     {"SB3VecEnv": "SB3VecEnv", "ActiveRolloutBuffer": "ActiveRolloutBuffer"}),
    ("mrtanav.policies.sb3", "mrtanav.integrations.sb3", "stable_baselines3",
     {"SB3Policy": "SB3Policy", "load_sb3_zip": "load_sb3_zip", "ACTIVATIONS": "ACTIVATIONS"}),
    ("mrtanav.env.pettingzoo_env", "mrtanav.integrations.pettingzoo", "pettingzoo",
     {"MRTAParallelEnv": "MRTAParallelEnv"}),
    ("mrtanav.env.torchrl_env", "mrtanav.integrations.torchrl", "torchrl", {"MRTATorchRLEnv": "MRTATorchRLEnv"}),
    ("mrtanav.env.benchmarl_task", "mrtanav.integrations.benchmarl", "benchmarl",
     {"MRTATask": "MRTABenchMARLTask", "MRTATaskClass": "MRTABenchMARLTaskClass",
      "MRTABenchMARLTask": "MRTABenchMARLTask"}),
]


@pytest.mark.parametrize(("old", "new", "framework", "names"), ALIASES, ids=[a[0] for a in ALIASES])
def test_old_path_warns_and_gives_the_same_objects(old, new, framework, names, monkeypatch):
    pytest.importorskip(framework)
    target = importlib.import_module(new)
    monkeypatch.delitem(sys.modules, old, raising=False)  # import it afresh, so its warning fires
    with pytest.warns(DeprecationWarning, match=f"{old} is deprecated; use {new}"):
        module = importlib.import_module(old)
    assert module.__doc__.startswith("Deprecated alias")
    for old_name, new_name in names.items():
        assert getattr(module, old_name) is getattr(target, new_name)


def test_the_benchmarl_task_is_named_apart_from_the_core_task():
    pytest.importorskip("benchmarl")
    from mrtanav.env.tasks.mrta import MRTATask
    from mrtanav.integrations.benchmarl import MRTABenchMARLTask

    assert MRTABenchMARLTask is not MRTATask and MRTABenchMARLTask.__name__ != MRTATask.__name__


def test_the_gymnasium_adapter_imports_the_real_gymnasium():
    import gymnasium

    from mrtanav.integrations import gymnasium as adapter

    assert adapter.gymnasium is gymnasium and issubclass(adapter.MRTAVectorEnv, gymnasium.vector.VectorEnv)
