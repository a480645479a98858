"""An example task variant in one file: every robot must drive to the goal nearest to it that no
robot holds yet, with its own reward. Nothing in the driver, trainer, registry or evaluation is
edited for it: it is registered here, and a method that trains the paper's network on it too."""

from __future__ import annotations

import torch

from mrtanav.env.observation import goal_polar
from mrtanav.env.task import StepRules, TaskSpec, register_task
from mrtanav.env.tasks.mrta import MRTATask
from mrtanav.policies.methods import Method, paper_network, register_method


@register_task
class NearestFreeGoalTask(MRTATask):
    """The paper's observation, actions and episode rules (a robot parks on the nearest free goal
    within the goal radius, Eq. 7); its own reward pulls every robot to the goal nearest to it that
    no robot holds: r_near = 10 x (decrease of that distance) [per m], +5 on parking; r_col = -5
    on a collision."""

    name = "nearest-free"
    reward_terms = ("r_near", "r_col")

    def _nearest_free(self, env) -> tuple[torch.Tensor, torch.Tensor]:
        """(distance (B, N), goal index (B, N)) of the nearest goal that no parked robot holds."""
        dist, _ = goal_polar(env.sim.poses, env.schedule.goals)
        held = torch.nn.functional.one_hot(env.parked_goal.clamp_min(0), self.G).bool() & (env.parked_goal >= 0
                                                                                         ).unsqueeze(-1)
        free = ~held.any(1)  # (B, G)
        masked = torch.where(free.unsqueeze(1), dist, torch.full_like(dist, float("inf")))
        d, k = masked.min(-1)
        return d, k

    def reset(self, env, mask: torch.Tensor) -> None:
        d, _ = self._nearest_free(env)
        self.d_min = torch.where(mask.unsqueeze(-1), d, self.d_min)

    def reward(self, env, rules: StepRules, commands: torch.Tensor) -> dict[str, torch.Tensor]:
        d, _ = self._nearest_free(env)
        d = torch.where(torch.isfinite(d), d, self.d_min)
        r_near = torch.where(rules.reached, torch.full_like(d, 5.0), 10.0 * (self.d_min - d))
        self.d_min = d
        return {"r_near": r_near, "r_col": torch.where(rules.collided, -5.0, 0.0)}


METHOD = register_method(Method(
    "nearest-free-ppo", "the paper's networks trained on the nearest-free-goal example task",
    task=lambda cfg: TaskSpec("nearest-free"), build=paper_network))
