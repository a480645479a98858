"""Episode rules: goal reached and parking (Eq. 7), collisions and their categories (Eq. 8-9,
Sec. 5.3). Category codes: 0 none, 1 = A (wall/obstacle), 2 = B (hit a robot parked on a goal),
3 = C (two moving robots)."""

from __future__ import annotations

import torch

NONE, CAT_A, CAT_B, CAT_C = 0, 1, 2, 3
CATEGORY_NAMES = {NONE: "none", CAT_A: "A", CAT_B: "B", CAT_C: "C"}


def reach_goals(dist: torch.Tensor, active: torch.Tensor, claimed: torch.Tensor,
                goal_radius: float, allowed: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Which active robots park on a goal this step, and which goal.

    A robot reaches goal k when its distance is < ``goal_radius`` (Eq. 7) and no robot holds k
    already; it takes the nearest such goal. If two robots reach the same goal in one step the
    lower index takes it (the other keeps driving). Returns ``reached`` (B, N) bool and ``goal``
    (B, N) long (-1 where not reached). ``allowed`` (B, N, G), if given, limits each robot to
    some goals (pre-assigned goals of the navigation baselines).
    """
    b, n, g = dist.shape
    within = (dist < goal_radius) & ~claimed.unsqueeze(1) & active.unsqueeze(-1)
    if allowed is not None:
        within = within & allowed
    masked = torch.where(within, dist, torch.full_like(dist, float("inf")))
    choice = masked.argmin(-1)
    has = within.any(-1)
    same = (choice.unsqueeze(2) == choice.unsqueeze(1)) & has.unsqueeze(1) & has.unsqueeze(2)
    lower = torch.ones(n, n, dtype=torch.bool, device=dist.device).tril(-1)  # j < i
    beaten = (same & lower).any(-1)
    reached = has & ~beaten
    return reached, torch.where(reached, choice, torch.full_like(choice, -1))


def collisions(surface_dist: torch.Tensor, robot_dist: torch.Tensor, parked: torch.Tensor,
               moving: torch.Tensor, wall_threshold: float, robot_threshold: float,
               stopped: torch.Tensor | None = None) -> torch.Tensor:
    """Collision category (B, N) of every moving robot (Eq. 8-9, Sec. 5.3).

    ``surface_dist`` (B, N): robot centre to the nearest wall/obstacle surface; ``robot_dist``
    (B, N, N) centre distances (inf on the diagonal); ``parked`` (B, N) robots standing on goals
    (including those that parked this step); ``moving`` (B, N) robots checked this step. A robot
    within ``wall_threshold`` of a surface is in category A; within ``robot_threshold`` of a parked
    robot B, of a moving robot C. When several hold, B > C > A (B is the allocation failure TAI
    counts). ``stopped`` (B, N), robots that crashed earlier and stand where they stopped
    (``task.collision_ends: robot``), are obstacles: coming within ``robot_threshold`` of one is A.
    """
    near = robot_dist <= robot_threshold
    cat_b = (near & parked.unsqueeze(1)).any(-1)
    others = ~parked if stopped is None else ~parked & ~stopped
    cat_c = (near & others.unsqueeze(1)).any(-1)
    cat_a = surface_dist < wall_threshold
    if stopped is not None:
        cat_a = cat_a | (near & stopped.unsqueeze(1)).any(-1)
    cat = torch.zeros_like(parked, dtype=torch.long)
    cat = torch.where(cat_a, torch.full_like(cat, CAT_A), cat)
    cat = torch.where(cat_c, torch.full_like(cat, CAT_C), cat)
    cat = torch.where(cat_b, torch.full_like(cat, CAT_B), cat)
    return torch.where(moving, cat, torch.zeros_like(cat))


def episode_category(robot_cat: torch.Tensor) -> torch.Tensor:
    """One category (B,) per environment from the robots' categories, with priority B > C > A."""
    prio = torch.tensor([0, 1, 3, 2], device=robot_cat.device)  # none < A < C < B
    code = torch.tensor([NONE, CAT_A, CAT_C, CAT_B], device=robot_cat.device)
    return code[prio[robot_cat].amax(-1)]
