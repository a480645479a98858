"""The one method registry: every way to get a policy, trained (``method:`` of a training
config) or evaluated by name (``--policy NAME``, :mod:`mrtanav.policies.spec` for the grammar).

The trainer, the policy registry and evaluation read a method from here instead of branching on
its name. A trainable method has ``task(cfg)``, the :class:`~mrtanav.env.task.TaskSpec` it runs
in, and ``build(scenario, cfg, seed, device, task)``, its fresh learned policy; ``continuous`` the
action kind (float (v, w) or class indices) and ``n_goals_input`` N_i of Eq. 14 (None: every goal
of the scenario). A method that can be evaluated by name has ``evaluate(request)`` (a factory of
:mod:`mrtanav.policies.builtins`) and the assignment ``modes`` it accepts as a ``-MODE`` suffix.
A new method is one :func:`register_method` call; it may run in a new task
(:func:`mrtanav.env.task.register_task`) without editing the driver, trainer or evaluation.
``cfg`` is a :class:`~mrtanav.train.config.TrainConfig` (read by attribute only).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import torch

from mrtanav.env.assignment import MODES
from mrtanav.env.config import ScenarioConfig
from mrtanav.env.task import TaskSpec
from mrtanav.policies import builtins
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.base import LearnedPolicy, Policy
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.long import LongPolicy, navigation_task
from mrtanav.utils.registry import lookup, register


@dataclass(frozen=True)
class Method:
    """One training method (see the module doc)."""

    name: str
    description: str
    task: Callable[[Any], TaskSpec] | None = None
    build: Callable[..., LearnedPolicy] | None = None  # (scenario, cfg, seed, device, task) -> policy
    continuous: bool = False
    n_goals_input: int | None = None
    config_sections: tuple[str, ...] = ()  # the TrainConfig sections this method reads
    any_n: bool = False  # one network for every N and G: may train on several team sizes at once (env.mix)
    evaluate: Callable[[builtins.Request], tuple[Policy, str]] | None = None  # --policy NAME
    modes: tuple[str, ...] = ()  # goal-assignment modes accepted as a -MODE suffix (--policy NAME-MODE)

    def __post_init__(self) -> None:
        if (self.task is None) != (self.build is None) or (self.build is None and self.evaluate is None):
            raise ValueError(f"method {self.name!r} needs task and build (trainable), evaluate, or both")

    @property
    def trainable(self) -> bool:
        return self.build is not None

    def make_policy(self, scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> LearnedPolicy:
        """A fresh policy that declares this method's task."""
        if self.build is None or self.task is None:
            raise ValueError(f"method {self.name!r} cannot be trained; trainable: {trainable_methods()}")
        return self.build(scenario, cfg, seed, device, task=self.task(cfg))


METHODS: dict[str, Method] = {}


def register_method(method: Method) -> Method:
    return register(METHODS, method, isinstance(method, Method), "register_method", "a named Method")


def get_method(name: str) -> Method:
    return lookup(METHODS, name, "method")


def trainable_methods() -> list[str]:
    """The methods a training config may name (``method:``)."""
    return sorted(k for k, m in METHODS.items() if m.trainable)


def evaluable_methods() -> dict[str, tuple[str, ...]]:
    """The methods ``--policy`` may name, each with the modes it accepts as a suffix."""
    return {k: m.modes for k, m in METHODS.items() if m.evaluate is not None}


def paper_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device,
                  task: TaskSpec | None = None) -> ActorCriticPolicy:
    """The paper's networks (Fig. 1-2) for the scenario's robots, goals, frames and beams."""
    return ActorCriticPolicy.build(scenario.n_robots, scenario.observation.q, scenario.lidar.beams, scenario.task.K,
                                   cfg.network, seed=seed, device=device, n_goals=scenario.G, task=task)


def set_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device,
                task: TaskSpec | None = None) -> SetPolicy:
    """The any-N network (:mod:`mrtanav.policies.set_network`): N and G are not part of its shape."""
    return SetPolicy.build_set(scenario.observation.q, scenario.lidar.beams, scenario.task.K, cfg.set_network,
                               seed=seed, device=device, task=task)


def fast_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device,
                 task: TaskSpec | None = None) -> FastPolicy:
    """The fast any-N network (:mod:`mrtanav.policies.fast_network`, issue 35)."""
    return FastPolicy.build_fast(scenario.observation.q, scenario.lidar.beams, scenario.task.K, cfg.fast_network,
                                 seed=seed, device=device, task=task)


def _long_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device,
                  task: TaskSpec | None = None) -> LongPolicy:
    return LongPolicy.build(scenario.lidar.beams, seed=seed, device=device, log_std_init=cfg.long_network.log_std_init,
                            squash=cfg.long_network.squash, task=task)


B = builtins.BUILTIN
register_method(Method(
    "mrta", "the paper's networks on the paper's MRTA task (every robot picks its goal)",
    task=lambda cfg: TaskSpec("mrta"), build=paper_network, config_sections=("network",)))
register_method(Method(
    "long", "Long et al.'s network on the navigation task (goals pre-assigned by env.assignment)",
    task=lambda cfg: navigation_task(cfg.env.assignment, reward=cfg.env.navigation_reward),
    build=_long_network, continuous=True, n_goals_input=1, config_sections=("long_network",),
    evaluate=builtins.long, modes=MODES))
register_method(Method(
    "any-n", "training: the any-N attention network (one set of weights for every N and G; any-n-v1's) on the "
    "paper's MRTA task; --policy any-n: the shipped any-N policy, the fast network distilled from the expert",
    task=lambda cfg: TaskSpec("mrta"), build=set_network, config_sections=("set_network",), any_n=True,
    evaluate=builtins.shipped))
register_method(Method(
    "fast-any-n", "the fast any-N network (lidar sectors, local goals and robots, small widths) on the MRTA task",
    task=lambda cfg: TaskSpec("mrta"), build=fast_network, config_sections=("fast_network",), any_n=True))
# evaluated by name only
register_method(Method("pretrained", B["pretrained"], evaluate=builtins.shipped))
register_method(Method("any-n-v1", B["any-n-v1"], evaluate=builtins.shipped))
register_method(Method("any-n-worlds", B["any-n-worlds"], evaluate=builtins.shipped))
register_method(Method("fan", B["fan"], evaluate=builtins.fan, modes=MODES))
register_method(Method("orca", "classical: centralised MODE assignment + ORCA (--policy MODE-orca); PRIVILEGED",
                       evaluate=builtins.orca, modes=MODES))
register_method(Method("expert", B["expert"], evaluate=builtins.expert))
register_method(Method("random", B["random"], evaluate=builtins.random))
register_method(Method("nearest-goal", B["nearest-goal"], evaluate=builtins.nearest_goal))
