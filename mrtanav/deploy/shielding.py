"""The action shield on the robot: the simulator's ``<policy>+shield`` choice, from the exported graph.

:class:`RobotShield` takes robot i's observation as :class:`~mrtanav.deploy.observation.ObservationBuilder`
builds it (its stacked scans, its previous command, the goal frames it observes: the simulator's own
observation code) and the exported graph's ``logits`` output (1, 2, K), and returns the class the
simulator's shielded learned policy would command: :meth:`ShieldCore.allowed
<mrtanav.policies.shield.ShieldCore.allowed>` gives the admissible joint classes, and
:func:`~mrtanav.policies.shield_policy.joint_logits`, :func:`~mrtanav.policies.shield_policy.masked_log_probs`
and :func:`~mrtanav.policies.shield_policy.choose` (``ShieldConfig.select``) pick among them, the very
functions ``ShieldedPolicy`` runs (nothing is re-implemented here, so the two cannot drift;
``tests/deploy/test_shield_deploy.py`` replays a shielded simulator bag through ONNX Runtime).

Only MRTA-head graphs (the paper's network, ``any-n``: outputs ``actions`` and ``logits``) can be
shielded on the robot; a graph without a ``logits`` output of the scenario's (2, K), e.g. a Long et
al. graph (continuous means), is refused in one line (``docs/deploy.md``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.shield import ShieldCore
from mrtanav.policies.shield_policy import choose, joint_logits, masked_log_probs
from mrtanav.policies.shield_tables import ShieldConfig

LOGITS = "logits"  # the MRTA graph's second output (mrtanav/deploy/export.py)


def shield_config(shield: ShieldConfig | bool | None) -> ShieldConfig | None:
    """The shield's settings from a controller's ``shield`` option: None / False off, True the defaults
    (what ``<policy>+shield`` uses in the simulator), or a :class:`ShieldConfig`."""
    if shield is None or shield is False:
        return None
    if shield is True:
        return ShieldConfig()
    if isinstance(shield, ShieldConfig):
        return shield
    raise ValueError(f"shield must be True, False or a ShieldConfig, got {type(shield).__name__} {shield!r}")


def require_logits(actor: Any, scenario: ScenarioConfig) -> None:
    """ValueError (one line) unless ``actor`` gives an MRTA graph's ``logits`` of ``scenario``'s (2, K)."""
    shapes = getattr(actor, "output_shapes", None)
    if shapes is None or not callable(getattr(actor, "outputs", None)):
        raise ValueError("shield: the actor must give the policy's logits (onnx_actor of an MRTA graph exported by "
                         "mrtanav export), not only action classes")
    where = f"ONNX graph {getattr(actor, 'path', '?')}"
    if LOGITS not in shapes:
        raise ValueError(f"{where} has no output {LOGITS!r} (outputs: {list(shapes)}); the shield on the robot needs "
                         "an MRTA graph (the paper's network or any-n); a Long et al. graph cannot be shielded")
    got, k = list(shapes[LOGITS]), scenario.task.K
    if len(got) != 3 or any(isinstance(g, int) and g != s for g, s in zip(got[1:], (2, k))):
        raise ValueError(f"{where}: output {LOGITS!r} has shape {got}, but scenario {scenario.name!r}'s shield needs "
                         f"[M, 2, {k}] (two heads of K = {k} classes)")


class RobotShield:
    """The shield of one robot (or several sharing a scenario): :meth:`choose` per decision."""

    def __init__(self, scenario: ScenarioConfig, cfg: ShieldConfig):
        self.core = ShieldCore(scenario, cfg)
        self.K = self.core.K
        self.select = self.core.cfg.select

    def choose(self, obs: dict[str, torch.Tensor], logits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The shielded classes (2,) (linear, angular) for robot i's observation ``obs`` (leading dims
        (1, 1)) and the graph's ``logits`` (2, K) or (1, 2, K), and its admissible joint classes (K K,)."""
        lg = torch.as_tensor(np.asarray(logits, np.float32)).reshape(1, 2, self.K)
        allowed = self.core.allowed(obs)
        first = joint_logits(lg).argmax(-1)
        k = int(choose(first, masked_log_probs(lg, allowed), allowed, self.K, self.select)[0])
        return np.array([k // self.K, k % self.K], np.int64), allowed[0].numpy()
