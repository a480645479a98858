"""An integration is one file (tests/integrations/example_integration.py): it runs, and placed in
mrtanav/integrations/ it would keep every architecture rule."""

from pathlib import Path

import numpy as np

from tests.import_graph import read_graph, violations
from tests.integrations.example_integration import NumpyMRTAEnv

ROOT = Path(__file__).resolve().parents[2]


def test_it_steps_with_numpy_arrays():
    env = NumpyMRTAEnv(num_envs=2, seed=3)
    obs = env.reset()
    assert all(isinstance(v, np.ndarray) and v.shape[:2] == (2, 2) for v in obs.values())
    obs, reward, done, info = env.step(np.full((2, 2, 2), 8))
    assert reward.shape == (2, 2) and done.shape == (2,) and info["active"].all()


def test_as_a_module_of_the_package_it_breaks_no_rule():
    modules = read_graph(ROOT / "mrtanav", "mrtanav",
                         {"mrtanav.integrations.numpy_env": Path(__file__).with_name("example_integration.py")})
    assert [v for v in violations(modules, "mrtanav") if "numpy_env" in v] == []
    assert {t for t, _ in modules["mrtanav.integrations.numpy_env"].imports} == {"mrtanav.env"}
