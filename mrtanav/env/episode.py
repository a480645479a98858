"""Per-episode bookkeeping: returns, reward terms, arrivals, path length, outcome summaries."""

from __future__ import annotations

from collections.abc import Sequence

import torch

from mrtanav.utils.state import check_tensors

SUCCESS, COLLISION, TIMEOUT = 0, 1, 2
OUTCOME_NAMES = {SUCCESS: "success", COLLISION: "collision", TIMEOUT: "timeout"}


class EpisodeTracker:
    """Running totals per environment and robot, reset together with the environments.

    ``terms`` are the task's reward-term names (:attr:`mrtanav.env.task.Task.reward_terms`); the
    summary holds ``return_<term>`` for each.
    """

    def __init__(self, n_envs: int, n_robots: int, device: torch.device, terms: Sequence[str]):
        z = torch.zeros(n_envs, n_robots, device=device)
        self.term_names = tuple(terms)
        self.ret = z.clone()
        self.terms = {k: z.clone() for k in self.term_names}
        self.distance = z.clone()
        self.arrival_step = torch.full((n_envs, n_robots), -1, dtype=torch.long, device=device)
        self.category = torch.zeros(n_envs, n_robots, dtype=torch.long, device=device)

    def add(self, reward: torch.Tensor, terms: dict[str, torch.Tensor], step_len: torch.Tensor,
            reached: torch.Tensor, t: torch.Tensor, cat: torch.Tensor) -> None:
        self.ret = self.ret + reward
        self.terms = {k: self.terms[k] + terms[k] for k in self.term_names}
        self.distance = self.distance + step_len
        self.arrival_step = torch.where(reached, t.unsqueeze(-1).expand_as(reached), self.arrival_step)
        self.category = torch.where(cat > 0, cat, self.category)

    def summary(self, idx: torch.Tensor, outcome: torch.Tensor, ep_cat: torch.Tensor,
                length: torch.Tensor, dt: float, parked_goal: torch.Tensor, starts: torch.Tensor,
                goals: torch.Tensor, combo: torch.Tensor) -> dict[str, torch.Tensor]:
        """Summary of the finished episodes ``idx`` (D,) as tensors with leading dimension D."""
        reached = parked_goal[idx] >= 0
        return {
            "env": idx, "outcome": outcome[idx], "category": ep_cat[idx],
            "length": length[idx], "time_s": length[idx].float() * dt,
            "return": self.ret[idx], **{f"return_{k}": self.terms[k][idx] for k in self.term_names},
            "reached": reached, "goal": parked_goal[idx],
            "arrival_time_s": torch.where(reached, self.arrival_step[idx].float() * dt,
                                          torch.full_like(self.ret[idx], float("nan"))),
            "distance_m": self.distance[idx], "robot_category": self.category[idx],
            "start": starts[idx], "goals": goals[idx], "combo": combo[idx],
            "success": outcome[idx] == SUCCESS,
        }

    def reset(self, mask: torch.Tensor) -> None:
        m = mask.unsqueeze(-1)
        self.ret = self.ret.masked_fill(m, 0.0)
        self.terms = {k: v.masked_fill(m, 0.0) for k, v in self.terms.items()}
        self.distance = self.distance.masked_fill(m, 0.0)
        self.arrival_step = self.arrival_step.masked_fill(m, -1)
        self.category = self.category.masked_fill(m, 0)

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {"ret": self.ret.clone(), "distance": self.distance.clone(), "arrival_step": self.arrival_step.clone(),
                "category": self.category.clone(), **{f"term_{k}": v.clone() for k, v in self.terms.items()}}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        check_tensors("tracker", self.state_dict(), state)
        dev = self.ret.device
        self.ret, self.distance = state["ret"].to(dev).clone(), state["distance"].to(dev).clone()
        self.arrival_step, self.category = state["arrival_step"].to(dev).clone(), state["category"].to(dev).clone()
        self.terms = {k: state[f"term_{k}"].to(dev).clone() for k in self.term_names}
