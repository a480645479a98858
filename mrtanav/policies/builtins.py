"""How every built-in method is evaluated by name: the factories behind ``--policy NAME``.

Each factory takes a :class:`Request` (the parsed spec, the scenario, seed, device and the
baselines' settings) and returns the policy, fully constructed (its ``name`` and ``task`` are
constructor arguments, never set afterwards), and a one-line description. The method registry
(:mod:`mrtanav.policies.methods`) attaches them to the methods; :mod:`mrtanav.policies.registry`
parses the name and calls them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.base import Policy
from mrtanav.policies.expert import ExpertPolicy
from mrtanav.policies.fan import FanConfig, FanPolicy
from mrtanav.policies.fast_network import FastActorCritic
from mrtanav.policies.io import load_policy
from mrtanav.policies.long import LongPolicy, navigation_task
from mrtanav.policies.orca import AssignmentORCAPolicy, ORCAConfig, ORCAController
from mrtanav.policies.scripted import NearestGoalPolicy, RandomPolicy
from mrtanav.policies.set_network import SetActorCritic
from mrtanav.policies.shield_tables import ShieldConfig
from mrtanav.policies.spec import PolicySpec
from mrtanav.pretrained import (
    ANY_N_POLICY_FILE,
    ANY_N_V1_POLICY_FILE,
    ANY_N_WORLDS_POLICY_FILE,
    LONG_POLICY_FILE,
    POLICY_FILE,
)
from mrtanav.utils.config import from_dict
from mrtanav.utils.yamlio import read_yaml_file

BUILTIN = {
    "pretrained": "the shipped end-to-end MRTA policy (mrtanav/pretrained, see its MODEL_CARD.md); argmax",
    "any-n": "the shipped any-N MRTA policy (mrtanav/pretrained/any-n, see its MODEL_CARD.md): the fast any-N "
             "network distilled from the expert (DAgger) and fine-tuned by PPO behind the shield; argmax",
    "any-n-v1": "the first any-N MRTA policy (mrtanav/pretrained/any-n-v1, see its MODEL_CARD.md; shipped as any-n "
                "until 2026-12-22): one attention network for every number of robots and goals, PPO alone; argmax",
    "any-n-worlds": "the any-N policy fine-tuned on random clutter and moving obstacles at N = 2 and 4 "
                    "(mrtanav/pretrained/any-n-worlds, see its MODEL_CARD.md); argmax",
    "random": "uniformly random class indices for both heads (sees nothing)",
    "nearest-goal": "scripted: turn to the nearest goal in o_e and drive; allocates and avoids nothing",
    "long": "Long et al. 2018 navigation policy retrained here (mrtanav/pretrained/long); goals pre-assigned "
            "robot i -> goal i (index; the paper does not say how it assigned them); mean actions",
    "fan": "Fan et al. 2020 hybrid (PID / safe policy / RL policy switched on lidar and goal distance) around "
           "the shipped long policy; goals pre-assigned robot i -> goal i (index)",
    "hungarian-orca": "classical: centralised min-total-distance assignment + ORCA on an effective centre; "
                      "PRIVILEGED: true poses and velocities of all robots",
    "minmax-orca": "classical: centralised bottleneck (min-max distance, Eq. 2) assignment + ORCA; PRIVILEGED",
    "greedy-orca": "classical: centralised greedy assignment + ORCA; PRIVILEGED",
    "expert": "centralised planner on the mrta task: geodesic squared-distance goal re-assignment with jam-triggered "
              "goal swaps (TSWAP-like) + priority ORCA over the action classes; PRIVILEGED (policies/expert.py)",
}
ASSIGNMENT_TEXT = {"index": "robot i -> goal i (index; the paper does not say how it assigned them)",
                   "hungarian": "by minimum total distance (hungarian)",
                   "minmax": "by minimum largest distance (minmax, Eq. 2)", "greedy": "greedily, cheapest pair first"}
# the shipped learned policies: their file and what trains one
SHIPPED = {"pretrained": (POLICY_FILE, "fast"), "any-n": (ANY_N_POLICY_FILE, "--recipe distil-any-n-v6"),
           "any-n-v1": (ANY_N_V1_POLICY_FILE, "any-n"),
           "any-n-worlds": (ANY_N_WORLDS_POLICY_FILE, "--recipe any-n-worlds")}


@dataclass(frozen=True)
class BaselineConfig:
    """Settings of the classical and hybrid baselines and of the action shield that ``+shield``
    puts any policy behind (``--baseline-config FILE.yaml``: sections ``fan``, ``orca`` and
    ``shield``, every key validated)."""

    fan: FanConfig = field(default_factory=FanConfig)
    orca: ORCAConfig = field(default_factory=ORCAConfig)
    shield: ShieldConfig = field(default_factory=ShieldConfig)


def load_baseline_config(source: str | Path | dict | BaselineConfig | None) -> BaselineConfig:
    """A :class:`BaselineConfig` from a YAML file, a dict or None (defaults)."""
    if source is None or isinstance(source, BaselineConfig):
        return source or BaselineConfig()
    if isinstance(source, dict):
        return from_dict(BaselineConfig, source)
    return from_dict(BaselineConfig, read_yaml_file(Path(source), "--baseline-config"))


@dataclass(frozen=True)
class Request:
    """What a factory is asked for: the parsed spec in a scenario, seeded, on a device."""

    spec: PolicySpec
    scenario: ScenarioConfig
    seed: int = 0
    device: str | torch.device = "cpu"
    baselines: BaselineConfig = field(default_factory=BaselineConfig)


def file_name(path: Path) -> str:
    """The label of a policy loaded from ``path``: its stem, or its folder's name for the
    generic ``policy`` / ``checkpoint`` stems."""
    return path.stem if path.stem not in ("policy", "checkpoint") else path.parent.name or path.stem


def load_learned(path: Path, scenario: ScenarioConfig, seed: int, device: str | torch.device,
                 name: str | None = None) -> tuple[Policy, str]:
    """A learned policy file checked against the scenario (robots, goals, frames, beams, K; the
    any-N networks only frames, beams and K), and its description."""
    name = name or file_name(path)
    peek = load_policy(path, device=device, seed=seed, name=name)
    if isinstance(peek, LongPolicy):
        if peek.net.beams != scenario.lidar.beams:
            raise ValueError(f"{path}: the policy was trained for {peek.net.beams} lidar beams "
                             f"(scenario: {scenario.lidar.beams})")
        return peek, f"Long et al. policy from {path}; goals pre-assigned by index; mean actions"
    net = peek.net
    want = {"n_robots": scenario.n_robots, "n_goals": scenario.G, "q": scenario.observation.q,
            "beams": scenario.lidar.beams, "K": scenario.task.K}
    if isinstance(net, (SetActorCritic, FastActorCritic)):  # any N and G
        want = {k: want[k] for k in ("q", "beams", "K")}
    bad = [f"{k} {getattr(net, k)} (scenario: {want[k]})" for k in want if want[k] != getattr(net, k)]
    if bad:
        raise ValueError(f"{path}: the policy was trained for a different setting: " + ", ".join(bad))
    if isinstance(net, SetActorCritic):
        return peek, f"learned (PPO, any-N attention network, width {net.cfg.width}) from {path}; argmax actions"
    if isinstance(net, FastActorCritic):
        return peek, (f"learned (PPO, fast any-N network, {net.cfg.sectors} lidar sectors, width {net.cfg.width}) "
                      f"from {path}; argmax actions")
    return peek, f"learned (PPO, paper networks, laser width {net.cfg.laser_width}) from {path}; argmax actions"


def shipped(req: Request) -> tuple[Policy, str]:
    """``pretrained``, ``any-n``, ``any-n-v1``, ``any-n-worlds``: a shipped policy file."""
    name = req.spec.method or ""
    file, config = SHIPPED[name]
    if not file.exists():
        raise ValueError(f"no shipped {name} policy at {file}; train one (`mrtanav train {config} ...`) "
                         "and pass its policy.safetensors")
    policy, _ = load_learned(file, req.scenario, req.seed, req.device, name=name)
    return policy, BUILTIN[name]


def _shipped_long(req: Request, task_mode: str) -> LongPolicy:
    if not LONG_POLICY_FILE.exists():
        raise ValueError(f"no shipped Long et al. policy at {LONG_POLICY_FILE}; train one (`mrtanav train long`)")
    peek = load_policy(LONG_POLICY_FILE, device=req.device, seed=req.seed)
    if not isinstance(peek, LongPolicy) or peek.net.beams != req.scenario.lidar.beams:
        raise ValueError(f"{LONG_POLICY_FILE}: not a Long et al. policy for {req.scenario.lidar.beams} lidar beams")
    return LongPolicy(peek.net, peek.generator, task=navigation_task(task_mode, peek.net.frames), name=req.spec.base)


def long(req: Request) -> tuple[Policy, str]:
    """``long[-MODE]``: the shipped Long et al. policy, goals pre-assigned by MODE."""
    mode = req.spec.mode or "index"
    return _shipped_long(req, mode), (f"Long et al. 2018 navigation policy retrained here (mrtanav/pretrained/long); "
                                      f"goals pre-assigned {ASSIGNMENT_TEXT[mode]}; mean actions")


def fan(req: Request) -> tuple[Policy, str]:
    """``fan[-MODE]``: Fan et al.'s hybrid around the shipped Long et al. policy."""
    mode, r = req.spec.mode or "index", req.scenario.robot
    inner = _shipped_long(req, "index")
    policy = FanPolicy(inner, req.scenario.observation.lidar_norm, r.v_scale, r.w_scale, req.baselines.fan,
                       assignment=mode, name=req.spec.base)
    return policy, (f"Fan et al. 2020 hybrid (PID / safe policy / RL policy switched on lidar and goal distance) "
                    f"around the shipped long policy; goals pre-assigned {ASSIGNMENT_TEXT[mode]}")


def orca(req: Request) -> tuple[Policy, str]:
    """``MODE-orca``: centralised assignment + ORCA (privileged)."""
    r, mode = req.scenario.robot, req.spec.mode or "hungarian"
    ctrl = ORCAController(req.baselines.orca, r.v_max, r.w_max, r.v_scale, r.w_scale, req.scenario.task.dt)
    about = BUILTIN.get(req.spec.base, f"classical: centralised {mode} assignment + ORCA; PRIVILEGED")
    return AssignmentORCAPolicy(mode, ctrl), about


def expert(req: Request) -> tuple[Policy, str]:
    return ExpertPolicy(req.scenario), BUILTIN["expert"]


def random(req: Request) -> tuple[Policy, str]:
    return RandomPolicy(req.scenario.task.K, seed=req.seed, device=req.device), BUILTIN["random"]


def nearest_goal(req: Request) -> tuple[Policy, str]:
    return (NearestGoalPolicy(req.scenario.task.K, heading_norm=req.scenario.observation.heading_norm),
            BUILTIN["nearest-goal"])
