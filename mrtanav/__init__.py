"""mrtanav: end-to-end multi-robot task allocation and navigation with deep RL.

Public entry points: :func:`make_vec_env` (batched torch env), :func:`make_nav_env` (the same
world with pre-assigned goals, for navigation-only controllers) and :func:`make_parallel_env`
(PettingZoo ``ParallelEnv``).
"""

from __future__ import annotations

from typing import Any

from mrtanav.utils.version import VERSION

__version__ = VERSION


def make_vec_env(scenario: Any = "paper", num_envs: int = 1, device: Any = "cpu", seed: int | None = None,
                 **overrides: Any):
    """Batched MRTA env (B = ``num_envs`` worlds x N robots) on ``device``.

    ``scenario`` is a bundled name (``paper``, ``paper-test``, ``stage2``, ``dynamic``,
    ``random-N``), a YAML path, a dict or a :class:`~mrtanav.env.ScenarioConfig`; ``overrides``
    are scenario keys such as ``lidar_noise_std=0.0`` or ``T_max=60``, plus ``auto_reset`` (default
    True) and ``compile`` (default None: ``torch.compile`` the lidar scan when a full scan has at
    least 2^18 readings, e.g. 1024 envs x 2 robots; see :mod:`mrtanav.sim.accel`).
    """
    from mrtanav.env import MRTAVecEnv, load_scenario

    auto_reset = overrides.pop("auto_reset", True)
    compile_ = overrides.pop("compile", None)
    return MRTAVecEnv(load_scenario(scenario, **overrides), num_envs=num_envs, device=device, seed=seed,
                      auto_reset=auto_reset, compile=compile_)


def make_nav_env(scenario: Any = "paper-test", num_envs: int = 1, device: Any = "cpu", seed: int | None = None,
                 assignment: str = "index", **overrides: Any):
    """Batched navigation env: each robot drives to a goal pre-assigned by ``assignment``
    (``index``, ``hungarian``, ``minmax``, ``greedy``); continuous (v, w) actions in [-1, 1];
    Long et al.'s observation and reward (:class:`~mrtanav.env.tasks.navigation.NavigationTask`)."""
    from mrtanav.env import NavigationVecEnv, load_scenario

    compile_ = overrides.pop("compile", None)
    return NavigationVecEnv(load_scenario(scenario, **overrides), num_envs, device, seed=seed,
                            assignment=assignment, compile=compile_)


def make_parallel_env(scenario: Any = "paper", seed: int | None = None, render_mode: str | None = None,
                      **overrides: Any):
    """PettingZoo ``ParallelEnv`` of one world (agents ``robot_0`` .. ``robot_{N-1}``)."""
    from mrtanav.integrations.pettingzoo import MRTAParallelEnv

    return MRTAParallelEnv(scenario, seed=seed, render_mode=render_mode, **overrides)


__all__ = ["__version__", "make_nav_env", "make_parallel_env", "make_vec_env"]
