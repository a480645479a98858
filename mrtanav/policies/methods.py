"""Training methods as objects: which task a method trains in, how its policy is built.

The trainer, the policy registry and evaluation read a method from here instead of branching on
its name: ``task(cfg)`` gives the :class:`~mrtanav.env.task.TaskSpec` it runs in,
``build(scenario, cfg, seed, device)`` its learned policy, ``continuous`` the action kind
(float (v, w) or class indices) and ``n_goals_input`` N_i of Eq. 14 (None: every goal of the
scenario). A new method is one :func:`register_method` call; it may run in a new task
(:func:`mrtanav.env.task.register_task`) without editing the driver, trainer or evaluation.
``cfg`` is a :class:`~mrtanav.train.config.TrainConfig` (read by attribute only).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.task import TaskSpec
from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.base import LearnedPolicy
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.long import LongPolicy, navigation_task
from mrtanav.utils.registry import lookup, register


@dataclass(frozen=True)
class Method:
    """One training method (see the module doc)."""

    name: str
    description: str
    task: Callable[[Any], TaskSpec]
    build: Callable[[ScenarioConfig, Any, int, torch.device], LearnedPolicy]
    continuous: bool = False
    n_goals_input: int | None = None
    config_sections: tuple[str, ...] = ()  # the TrainConfig sections this method reads
    any_n: bool = False  # one network for every N and G: may train on several team sizes at once (env.mix)

    def make_policy(self, scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> LearnedPolicy:
        """A fresh policy that declares this method's task."""
        policy = self.build(scenario, cfg, seed, device)
        policy.task = self.task(cfg)
        return policy


METHODS: dict[str, Method] = {}


def register_method(method: Method) -> Method:
    return register(METHODS, method, isinstance(method, Method), "register_method", "a named Method")


def get_method(name: str) -> Method:
    return lookup(METHODS, name, "method")


def paper_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> ActorCriticPolicy:
    """The paper's networks (Fig. 1-2) for the scenario's robots, goals, frames and beams."""
    return ActorCriticPolicy.build(scenario.n_robots, scenario.observation.q, scenario.lidar.beams, scenario.task.K,
                                   cfg.network, seed=seed, device=device, n_goals=scenario.G)


def set_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> SetPolicy:
    """The any-N network (:mod:`mrtanav.policies.set_network`): N and G are not part of its shape."""
    return SetPolicy.build_set(scenario.observation.q, scenario.lidar.beams, scenario.task.K, cfg.set_network,
                               seed=seed, device=device)


def fast_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> FastPolicy:
    """The fast any-N network (:mod:`mrtanav.policies.fast_network`, issue 35)."""
    return FastPolicy.build_fast(scenario.observation.q, scenario.lidar.beams, scenario.task.K, cfg.fast_network,
                                 seed=seed, device=device)


def _long_network(scenario: ScenarioConfig, cfg: Any, seed: int, device: torch.device) -> LongPolicy:
    return LongPolicy.build(scenario.lidar.beams, seed=seed, device=device, log_std_init=cfg.long_network.log_std_init,
                            squash=cfg.long_network.squash)


register_method(Method(
    "mrta", "the paper's networks on the paper's MRTA task (every robot picks its goal)",
    task=lambda cfg: TaskSpec("mrta"), build=paper_network, config_sections=("network",)))
register_method(Method(
    "long", "Long et al.'s network on the navigation task (goals pre-assigned by env.assignment)",
    task=lambda cfg: navigation_task(cfg.env.assignment, reward=cfg.env.navigation_reward),
    build=_long_network, continuous=True, n_goals_input=1, config_sections=("long_network",)))
register_method(Method(
    "any-n", "the any-N attention network (one set of weights for every N and G) on the paper's MRTA task",
    task=lambda cfg: TaskSpec("mrta"), build=set_network, config_sections=("set_network",), any_n=True))
register_method(Method(
    "fast-any-n", "the fast any-N network (lidar sectors, local goals and robots, small widths) on the MRTA task",
    task=lambda cfg: TaskSpec("mrta"), build=fast_network, config_sections=("fast_network",), any_n=True))
