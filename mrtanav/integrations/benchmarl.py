"""BenchMARL task (``pip install mrtanav[benchmarl]``): run BenchMARL's algorithms on the MRTA task.

``MRTABenchMARLTask.PAPER.get_task(config={"scenario": "paper"})`` (any bundled scenario name or YAML
path in ``scenario``) gives a BenchMARL ``TaskClass`` whose environment is
:class:`~mrtanav.integrations.torchrl.MRTATorchRLEnv`: one ``agents`` group of N robots, discrete
joint actions (K^2 classes), batched and on the requested device. ``examples/benchmarl_mappo.py``
runs a short MAPPO experiment. (Named apart from the core task
:class:`mrtanav.env.tasks.mrta.MRTATask`, which is what this BenchMARL task runs.)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from benchmarl.environments.common import Task, TaskClass
from torchrl.data import Composite
from torchrl.envs import EnvBase

from mrtanav.integrations.torchrl import MRTATorchRLEnv


class MRTABenchMARLTaskClass(TaskClass):
    """Config keys: ``scenario`` (default: the task's name in lower case with '-' for '_')."""

    def _scenario(self) -> str:
        return str(self.config.get("scenario", self.name.lower().replace("_", "-")))

    def get_env_fun(self, num_envs: int, continuous_actions: bool, seed: int | None, device: Any
                    ) -> Callable[[], EnvBase]:
        if continuous_actions:
            raise ValueError("the MRTA task has discrete actions only (Eq. 3-4); set prefer_continuous_actions=False")
        scenario = self._scenario()
        return lambda: MRTATorchRLEnv(scenario, num_envs=num_envs, seed=seed, device=device)

    def supports_continuous_actions(self) -> bool:
        return False

    def supports_discrete_actions(self) -> bool:
        return True

    def has_render(self, env: EnvBase) -> bool:
        return False

    def max_steps(self, env: EnvBase) -> int:
        return int(env.max_steps)

    def group_map(self, env: EnvBase) -> dict[str, list[str]]:
        return {"agents": [f"robot_{i}" for i in range(env.N)]}

    def observation_spec(self, env: EnvBase) -> Composite:
        spec = env.full_observation_spec_unbatched.clone()
        del spec[("agents", "active")]
        return spec

    def info_spec(self, env: EnvBase) -> Composite | None:
        return None

    def state_spec(self, env: EnvBase) -> Composite | None:
        return None

    def action_spec(self, env: EnvBase) -> Composite:
        return env.full_action_spec_unbatched

    def action_mask_spec(self, env: EnvBase) -> Composite | None:
        return None

    @staticmethod
    def env_name() -> str:
        return "mrtanav"


class MRTABenchMARLTask(Task):
    """The bundled scenarios most used for MRTA experiments (any other: ``scenario`` in the config)."""

    PAPER = None
    PAPER_RANDOM_GOALS = None
    SCALE_4 = None
    DENSE_4 = None

    @staticmethod
    def associated_class() -> type[TaskClass]:
        return MRTABenchMARLTaskClass
