"""A checker for Gymnasium vector envs, built from Gymnasium's own checks.

Gymnasium 1.x ships ``gymnasium.utils.env_checker.check_env`` for single environments only.
:func:`check_vector_env` applies its parts to a ``VectorEnv``: Gymnasium's space checks on the
single spaces, the batched spaces equal to ``batch_space`` of them, ``check_obs`` and
``data_equivalence`` on what ``reset`` and ``step`` return, and the Gymnasium 1.x contract of the
declared autoreset mode (``final_obs`` / ``_final_obs`` exactly where an episode ended for
``SAME_STEP``). Every failure raises ``AssertionError`` naming the rule.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.utils.passive_env_checker import check_action_space, check_obs, check_observation_space
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space


def _contained(space, value, what: str) -> None:  # noqa: ANN001
    check_obs(value, space, what)
    assert space.contains(value), f"{what}: the value is not in its space"


def _leaves(data) -> list[np.ndarray]:  # noqa: ANN001
    return [v for x in data.values() for v in _leaves(x)] if isinstance(data, dict) else [np.asarray(data)]


def check_vector_env(make: Callable[[], VectorEnv], steps: int = 300, seed: int = 123) -> None:
    """Check the vector env that ``make()`` builds (called twice, for the determinism checks)."""
    env, twin = make(), make()
    n = env.num_envs
    assert isinstance(env, VectorEnv), "not a gymnasium.vector.VectorEnv"
    mode = env.metadata.get("autoreset_mode")
    assert isinstance(mode, AutoresetMode), "metadata['autoreset_mode'] must be a gymnasium.vector.AutoresetMode"
    check_observation_space(env.single_observation_space)
    check_action_space(env.single_action_space)
    assert env.observation_space == batch_space(env.single_observation_space, n), "observation_space != batch_space"
    assert env.action_space == batch_space(env.single_action_space, n), "action_space != batch_space"

    obs, info = env.reset(seed=seed)
    obs2, info2 = twin.reset(seed=seed)
    _contained(env.observation_space, obs, "reset observation")
    assert isinstance(info, dict), "reset must return an info dict"
    assert data_equivalence(obs, obs2, exact=True), "reset(seed) is not deterministic"
    env.action_space.seed(seed)
    ended_total = 0
    previous = obs
    for t in range(steps):
        action = env.action_space.sample()
        out, out2 = env.step(action), twin.step(action)
        obs, reward, term, trunc, info = out
        assert data_equivalence(out, out2, exact=True), f"step {t}: the same actions after reset(seed) differ"
        _contained(env.observation_space, obs, f"step {t} observation")
        for name, arr, dtype in (("reward", reward, np.floating), ("terminated", term, np.bool_),
                                 ("truncated", trunc, np.bool_)):
            assert isinstance(arr, np.ndarray) and arr.shape == (n,), f"step {t}: {name} must be an array ({n},)"
            assert np.issubdtype(arr.dtype, dtype), f"step {t}: {name} has dtype {arr.dtype}"
        assert np.all(np.isfinite(reward)), f"step {t}: reward is not finite"
        assert not np.any(term & trunc), f"step {t}: a sub-env both terminated and truncated"
        assert isinstance(info, dict), f"step {t}: info must be a dict"
        ended = term | trunc
        if mode is AutoresetMode.SAME_STEP:
            if ended.any():
                assert "final_obs" in info and "_final_obs" in info, f"step {t}: SAME_STEP needs final_obs"
                assert np.array_equal(info["_final_obs"], ended), f"step {t}: _final_obs != terminated | truncated"
                for i in np.flatnonzero(ended):
                    row = {k: v[i] for k, v in info["final_obs"].items()} if isinstance(obs, dict) \
                        else info["final_obs"][i]
                    _contained(env.single_observation_space, row, f"step {t} final_obs[{i}]")
            else:
                assert "final_obs" not in info, f"step {t}: final_obs without an ended episode"
        ended_total += int(ended.sum())
        for a in _leaves(obs):  # a later step must not write into arrays handed out before
            assert not any(np.shares_memory(a, b) for b in _leaves(previous)), f"step {t}: observation reused"
        previous = obs
    assert ended_total > 0, f"no episode ended in {steps} random steps: the end-of-episode contract went unchecked"
    env.close()
    twin.close()
