"""Controllers by name: ``--policy SPEC`` is a built-in name or a policy/checkpoint file."""

from __future__ import annotations

from pathlib import Path

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.base import Policy
from mrtanav.policies.io import load_policy
from mrtanav.policies.scripted import NearestGoalPolicy, RandomPolicy

BUILTIN = {
    "pretrained": "the shipped end-to-end MRTA policy (mrtanav/pretrained, see its MODEL_CARD.md); argmax",
    "random": "uniformly random class indices for both heads (sees nothing)",
    "nearest-goal": "scripted: turn to the nearest goal in o_e and drive; allocates and avoids nothing",
}


def policy_names() -> list[str]:
    return sorted(BUILTIN)


def make_policy(spec: str, scenario: ScenarioConfig, seed: int = 0,
                device: str | torch.device = "cpu") -> tuple[Policy, str]:
    """The controller for ``spec`` and a one-line description of it.

    A learned policy must have been trained for the scenario's number of robots, frames, lidar
    beams and classes per head; otherwise the error names the mismatch.
    """
    K = scenario.task.K
    if spec == "random":
        return RandomPolicy(K, seed=seed, device=device), BUILTIN["random"]
    if spec == "nearest-goal":
        return NearestGoalPolicy(K, heading_norm=scenario.observation.heading_norm), BUILTIN["nearest-goal"]
    if spec == "pretrained":
        from mrtanav.pretrained import POLICY_FILE

        if not POLICY_FILE.exists():
            raise ValueError(f"no shipped policy at {POLICY_FILE}; train one (`mrtanav train fast ...`) "
                             "and pass its policy.safetensors")
        policy, _ = make_policy(str(POLICY_FILE), scenario, seed, device)
        policy.name = "pretrained"
        return policy, BUILTIN["pretrained"]
    path = Path(spec)
    if not path.exists():
        raise ValueError(f"--policy {spec!r} is neither a built-in name {policy_names()} nor an existing file")
    policy = load_policy(path, device=device, seed=seed)
    net = policy.net
    want = {"n_robots": scenario.n_robots, "q": scenario.observation.q, "beams": scenario.lidar.beams, "K": K}
    have = {"n_robots": net.n_robots, "q": net.q, "beams": net.beams, "K": net.K}
    bad = [f"{k} {have[k]} (scenario: {want[k]})" for k in want if want[k] != have[k]]
    if bad:
        raise ValueError(f"{path}: the policy was trained for a different setting: " + ", ".join(bad))
    policy.name = path.stem if path.stem not in ("policy", "checkpoint") else path.parent.name or path.stem
    return policy, (f"learned (PPO, paper networks, laser width {net.cfg.laser_width}) from {path}; "
                    "argmax actions")
