"""Controllers by name: ``make_policy(SPEC, scenario)`` for ``--policy SPEC``.

``SPEC`` follows the one grammar of :mod:`mrtanav.policies.spec` (a method of the one registry,
:mod:`mrtanav.policies.methods`, optionally with a ``-MODE``; ``MODE-orca``; a policy or checkpoint
file; ``sb3:FILE.zip``; ``benchmarl:FILE``; any of them ``+shield``). Every policy comes out fully constructed: its
``name`` and ``task`` are constructor arguments.
"""

from __future__ import annotations

import importlib
from dataclasses import asdict
from pathlib import Path

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.base import Policy
from mrtanav.policies.builtins import BUILTIN, BaselineConfig, Request, load_baseline_config, load_learned
from mrtanav.policies.methods import evaluable_methods, get_method
from mrtanav.policies.shield_policy import ShieldedPolicy
from mrtanav.policies.shield_tables import ShieldConfig
from mrtanav.policies.spec import PolicySpec, parse_policy_spec

__all__ = ["BUILTIN", "BaselineConfig", "load_baseline_config", "make_policy", "parse", "policy_names"]

# loaders of framework files (``FRAMEWORK:FILE``), keyed by the spec's prefix: (module, function,
# framework, pip extra). Found by module name at call time: the core never imports an integration.
# Each loader is ``loader(path, scenario, device) -> Policy`` with a ``description``.
SPEC_LOADERS = {
    "sb3": ("mrtanav.integrations.sb3", "load_sb3_zip", "Stable-Baselines3", "sb3"),
    "benchmarl": ("mrtanav.integrations.benchmarl", "load_benchmarl_policy", "BenchMARL", "benchmarl"),
}


def policy_names() -> list[str]:
    """The built-in names ``--policy`` lists (``mrtanav list policies``)."""
    return sorted(BUILTIN)


def parse(spec: str) -> PolicySpec:
    """``spec`` parsed against the registered methods."""
    return parse_policy_spec(spec, evaluable_methods())


def _load_framework_file(spec: PolicySpec, scenario: ScenarioConfig, device: str | torch.device
                         ) -> tuple[Policy, str]:
    if spec.framework not in SPEC_LOADERS:
        raise ValueError(f"--policy {spec.base!r}: no loader for {spec.framework}: files (known: "
                         f"{', '.join(p + ':FILE' for p in sorted(SPEC_LOADERS))})")
    module, attr, framework, extra = SPEC_LOADERS[spec.framework]
    try:
        loader = getattr(importlib.import_module(module), attr)
    except ImportError:
        raise ValueError(f"--policy {extra}:...: {framework} is missing (pip install 'mrtanav[{extra}]')") from None
    if not Path(spec.file or "").is_file():
        raise ValueError(f"--policy {spec.base!r}: no such file {spec.file!r}")
    policy = loader(spec.file, scenario, device)
    return policy, policy.description


def make_policy(spec: str, scenario: ScenarioConfig, seed: int = 0, device: str | torch.device = "cpu",
                baselines: BaselineConfig | None = None) -> tuple[Policy, str]:
    """The controller for ``spec`` and a one-line description of it.

    A learned policy must have been trained for the scenario's number of robots and goals,
    frames, lidar beams and classes per head; otherwise the error names the mismatch.
    ``baselines`` sets the Fan et al. and ORCA constants (default: :class:`BaselineConfig`).
    """
    parsed = parse(spec)
    if parsed.framework is not None:
        policy, about = _load_framework_file(parsed, scenario, device)
    elif parsed.method is not None:
        method = get_method(parsed.method)
        assert method.evaluate is not None  # parse() only names evaluable methods
        policy, about = method.evaluate(Request(parsed, scenario, seed, device, baselines or BaselineConfig()))
    else:
        path = Path(parsed.file or "")
        if not path.exists():
            raise ValueError(f"--policy {parsed.base!r} is neither a built-in name {policy_names()} "
                             "nor an existing file")
        policy, about = load_learned(path, scenario, seed, device)
    if parsed.shield:  # any method behind the action shield (docs/shield.md)
        cfg = (baselines or BaselineConfig()).shield
        return ShieldedPolicy(policy, scenario, cfg), f"{about}; behind the action shield ({shield_about(cfg)})"
    return policy, about


def shield_about(cfg: ShieldConfig) -> str:
    """``docs/shield.md``, and the settings that differ from the defaults (resolved values)."""
    default = asdict(ShieldConfig())
    changed = [f"{k} {v}" for k, v in asdict(cfg).items() if v != default[k]]
    return "; ".join(["docs/shield.md", *changed])
