"""Controllers by name: ``--policy SPEC`` is a built-in name or a policy/checkpoint file, either
with an optional ``+shield`` suffix (the action shield, :mod:`mrtanav.policies.shield`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import torch

from mrtanav.env.assignment import MODES
from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.base import Policy
from mrtanav.policies.fan import FanConfig, FanPolicy
from mrtanav.policies.fast_network import FastActorCritic
from mrtanav.policies.io import load_policy
from mrtanav.policies.long import LongPolicy, navigation_task
from mrtanav.policies.orca import AssignmentORCAPolicy, ORCAConfig, ORCAController
from mrtanav.policies.scripted import NearestGoalPolicy, RandomPolicy
from mrtanav.policies.set_network import SetActorCritic
from mrtanav.utils.config import from_dict
from mrtanav.utils.yamlio import read_yaml_file

BUILTIN = {
    "pretrained": "the shipped end-to-end MRTA policy (mrtanav/pretrained, see its MODEL_CARD.md); argmax",
    "any-n": "the shipped any-N MRTA policy (mrtanav/pretrained/any-n, see its MODEL_CARD.md): one attention "
             "network for every number of robots and goals; argmax",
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
NAVIGATION = ("long", "fan")  # accept a "-<mode>" suffix: long-hungarian, fan-minmax, ...
ASSIGNMENT_TEXT = {"index": "robot i -> goal i (index; the paper does not say how it assigned them)",
                   "hungarian": "by minimum total distance (hungarian)",
                   "minmax": "by minimum largest distance (minmax, Eq. 2)", "greedy": "greedily, cheapest pair first"}


def _shipped_files() -> dict[str, tuple[Path, str]]:
    """The shipped learned policies by name: their file and the config that trains one."""
    from mrtanav.pretrained import ANY_N_POLICY_FILE, ANY_N_WORLDS_POLICY_FILE, POLICY_FILE

    return {"pretrained": (POLICY_FILE, "fast"), "any-n": (ANY_N_POLICY_FILE, "any-n"),
            "any-n-worlds": (ANY_N_WORLDS_POLICY_FILE, "--recipe any-n-worlds")}


def policy_names() -> list[str]:
    return sorted(BUILTIN)


@dataclass(frozen=True)
class BaselineConfig:
    """Settings of the classical and hybrid baselines (``--baseline-config FILE.yaml``: sections
    ``fan`` and ``orca``, every key validated)."""

    fan: FanConfig = field(default_factory=FanConfig)
    orca: ORCAConfig = field(default_factory=ORCAConfig)


def load_baseline_config(source: str | Path | dict | BaselineConfig | None) -> BaselineConfig:
    """A :class:`BaselineConfig` from a YAML file, a dict or None (defaults)."""
    if source is None or isinstance(source, BaselineConfig):
        return source or BaselineConfig()
    if isinstance(source, dict):
        return from_dict(BaselineConfig, source)
    return from_dict(BaselineConfig, read_yaml_file(Path(source), "--baseline-config"))


def _navigation(spec: str, scenario: ScenarioConfig, seed: int, device: str | torch.device,
                baselines: BaselineConfig) -> tuple[Policy, str] | None:
    """``long[-mode]``, ``fan[-mode]`` and ``<mode>-orca``; None for other names."""
    base, _, mode = spec.partition("-")
    r = scenario.robot
    if spec.endswith("-orca") and base in MODES:
        ctrl = ORCAController(baselines.orca, r.v_max, r.w_max, r.v_scale, r.w_scale, scenario.task.dt)
        about = BUILTIN.get(spec, f"classical: centralised {base} assignment + ORCA; PRIVILEGED")
        return AssignmentORCAPolicy(base, ctrl), about
    if base not in NAVIGATION or ("-" in spec and mode not in MODES):
        return None
    mode = mode or "index"
    from mrtanav.pretrained import LONG_POLICY_FILE

    if not LONG_POLICY_FILE.exists():
        raise ValueError(f"no shipped Long et al. policy at {LONG_POLICY_FILE}; train one (`mrtanav train long`)")
    long = load_policy(LONG_POLICY_FILE, device=device, seed=seed)
    if not isinstance(long, LongPolicy) or long.net.beams != scenario.lidar.beams:
        raise ValueError(f"{LONG_POLICY_FILE}: not a Long et al. policy for {scenario.lidar.beams} lidar beams")
    how = ASSIGNMENT_TEXT[mode]
    about = (f"Long et al. 2018 navigation policy retrained here (mrtanav/pretrained/long); goals pre-assigned "
             f"{how}; mean actions" if base == "long" else
             f"Fan et al. 2020 hybrid (PID / safe policy / RL policy switched on lidar and goal distance) around "
             f"the shipped long policy; goals pre-assigned {how}")
    if base == "long":
        long.task, long.name = navigation_task(mode, long.net.frames), spec
        return long, about
    fan = FanPolicy(long, scenario.observation.lidar_norm, r.v_scale, r.w_scale, baselines.fan, assignment=mode)
    fan.name = spec
    return fan, about


def make_policy(spec: str, scenario: ScenarioConfig, seed: int = 0, device: str | torch.device = "cpu",
                baselines: BaselineConfig | None = None) -> tuple[Policy, str]:
    """The controller for ``spec`` and a one-line description of it.

    A learned policy must have been trained for the scenario's number of robots and goals,
    frames, lidar beams and classes per head; otherwise the error names the mismatch.
    ``baselines`` sets the Fan et al. and ORCA constants (default: :class:`BaselineConfig`).
    """
    if spec.endswith("+shield"):  # any method behind the action shield (docs/shield.md)
        from mrtanav.policies.shield_policy import ShieldedPolicy, split_spec

        inner, about = make_policy(split_spec(spec)[0], scenario, seed, device, baselines)
        return ShieldedPolicy(inner, scenario), f"{about}; behind the action shield (docs/shield.md)"
    K = scenario.task.K
    nav = _navigation(spec, scenario, seed, device, baselines or BaselineConfig())
    if nav is not None:
        return nav
    if spec == "expert":
        from mrtanav.policies.expert import ExpertPolicy

        return ExpertPolicy(scenario), BUILTIN["expert"]
    if spec == "random":
        return RandomPolicy(K, seed=seed, device=device), BUILTIN["random"]
    if spec == "nearest-goal":
        return NearestGoalPolicy(K, heading_norm=scenario.observation.heading_norm), BUILTIN["nearest-goal"]
    shipped = _shipped_files()
    if spec in shipped:
        file, config = shipped[spec]
        if not file.exists():
            raise ValueError(f"no shipped {spec} policy at {file}; train one (`mrtanav train {config} ...`) "
                             "and pass its policy.safetensors")
        policy, _ = make_policy(str(file), scenario, seed, device, baselines)
        policy.name = spec
        return policy, BUILTIN[spec]
    if spec.startswith("sb3:"):  # a Stable-Baselines3 zip (the [sb3] extra); never unpickled
        try:
            from mrtanav.policies.sb3 import load_sb3_zip
        except ImportError:
            raise ValueError("--policy sb3:...: Stable-Baselines3 is missing (pip install 'mrtanav[sb3]')") from None
        if not Path(spec[4:]).is_file():
            raise ValueError(f"--policy {spec!r}: no such file {spec[4:]!r}")
        policy = load_sb3_zip(spec[4:], scenario, device)
        return policy, policy.description
    path = Path(spec)
    if not path.exists():
        raise ValueError(f"--policy {spec!r} is neither a built-in name {policy_names()} nor an existing file")
    policy = load_policy(path, device=device, seed=seed)
    if isinstance(policy, LongPolicy):
        if policy.net.beams != scenario.lidar.beams:
            raise ValueError(f"{path}: the policy was trained for {policy.net.beams} lidar beams "
                             f"(scenario: {scenario.lidar.beams})")
        policy.name = path.stem if path.stem not in ("policy", "checkpoint") else path.parent.name or path.stem
        return policy, f"Long et al. policy from {path}; goals pre-assigned by index; mean actions"
    net = policy.net
    want = {"n_robots": scenario.n_robots, "n_goals": scenario.G, "q": scenario.observation.q,
            "beams": scenario.lidar.beams, "K": K}
    if isinstance(net, (SetActorCritic, FastActorCritic)):  # any N and G
        want = {k: want[k] for k in ("q", "beams", "K")}
    have = {k: getattr(net, k) for k in want}
    bad = [f"{k} {have[k]} (scenario: {want[k]})" for k in want if want[k] != have[k]]
    if bad:
        raise ValueError(f"{path}: the policy was trained for a different setting: " + ", ".join(bad))
    policy.name = path.stem if path.stem not in ("policy", "checkpoint") else path.parent.name or path.stem
    if isinstance(net, SetActorCritic):
        return policy, (f"learned (PPO, any-N attention network, width {net.cfg.width}) from {path}; argmax actions")
    if isinstance(net, FastActorCritic):
        return policy, (f"learned (PPO, fast any-N network, {net.cfg.sectors} lidar sectors, width {net.cfg.width}) "
                        f"from {path}; argmax actions")
    return policy, (f"learned (PPO, paper networks, laser width {net.cfg.laser_width}) from {path}; "
                    "argmax actions")
