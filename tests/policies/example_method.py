"""An example evaluable method in one file: a scripted controller that drives every robot to the
goal nearest to it, slowly or fast (``--policy creep`` / ``creep-fast``). Registering it here is
the whole change: the grammar, ``make_policy``, ``mrtanav eval`` and compare then name it."""

from __future__ import annotations

import torch

from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import Observation, PolicyOutput
from mrtanav.policies.builtins import Request
from mrtanav.policies.methods import Method, register_method
from mrtanav.policies.scripted import value_to_index

SPEEDS = {"slow": 0.3, "fast": 1.0}


class CreepPolicy:
    """Turn toward the nearest goal of the newest o_e frame and drive at a fixed speed."""

    n_goals_input: int | None = None
    task = TaskSpec("mrta")

    def __init__(self, K: int, speed: float, heading_norm: float, name: str):
        self.K, self.speed, self.heading_norm, self.name = K, speed, heading_norm, name

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        frame = obs["o_e"][:, :, -1]  # (B, N, 2, G): distances and headings
        k = frame[:, :, 0].argmin(-1, keepdim=True)
        heading = torch.gather(frame[:, :, 1], -1, k).squeeze(-1) * self.heading_norm
        v = torch.full_like(heading, self.speed) * (heading.abs() < 0.5)
        w = (2 * heading / torch.pi).clamp(-1, 1)
        return PolicyOutput(actions=torch.stack((value_to_index(v, self.K), value_to_index(w, self.K)), -1))


def creep(req: Request) -> tuple[CreepPolicy, str]:
    mode = req.spec.mode or "slow"
    policy = CreepPolicy(req.scenario.task.K, SPEEDS[mode], req.scenario.observation.heading_norm, req.spec.base)
    return policy, f"example: drive to the nearest goal at {SPEEDS[mode]} v_max"


register_method(Method("creep", "example: drive to the nearest goal at a fixed speed", evaluate=creep,
                       modes=tuple(SPEEDS)))
