"""The paper's test protocol (Sec. 5.3), batched: run a controller for a simulated duration.

The paper ran one world for 2 h of simulated time on the 43 ``paper-test`` goal pairs, changing
the goals when every robot reached a unique goal or after E_g = 5 episodes, with deterministic
(argmax) actions. Here B worlds run in parallel, and their episodes are counted as that one world
would have played them (:mod:`mrtanav.eval.sequences`): goal sequences (a goal set and its
repeats) in the order they started, laid end to end; an episode counts if it starts within the
``sim_hours`` budget on that timeline, and is then played to its end (counting by start time keeps
long episodes, time-outs, from being under-counted). The result does not depend on B beyond
sampling noise (tested). ``sim_seconds`` is the summed duration of the counted episodes.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.eval.log import EpisodeLog, world_of
from mrtanav.eval.sequences import SequenceBook
from mrtanav.policies.base import Policy
from mrtanav.utils.progress import bar as progress_bar
from mrtanav.utils.progress import is_quiet, phase


@dataclass
class ProtocolResult:
    log: EpisodeLog
    sim_seconds: float  # summed duration of the counted episodes
    wall_s: float
    steps: int  # env steps taken (per env)
    num_envs: int
    interrupted: bool = False
    budget_s: float = 0.0  # the start budget (--sim-hours x 3600)


def make_eval_env(policy: Policy, scenario: ScenarioConfig, num_envs: int, device: str | torch.device,
                  seed: int) -> BatchedEnv:
    """The batched driver running the task the policy declares (``policy.task``)."""
    return BatchedEnv(scenario, num_envs=num_envs, device=device, seed=seed, task=policy.task)


def run_protocol(policy: Policy, scenario: ScenarioConfig, sim_hours: float, num_envs: int = 32, seed: int = 0,
                 device: str | torch.device = "cpu", progress: bool = False) -> ProtocolResult:
    """Run ``policy`` (argmax actions) on ``scenario``; see the module doc for what is counted.

    Ctrl-C stops early and returns the episodes finished so far (``interrupted=True``). The whole
    run is in ``torch.inference_mode`` (nothing here needs gradients; it skips autograd's
    bookkeeping on every tensor operation of the simulator, ~10% of an evaluation): the same
    kernels, so the same results, and the environment never outlives the call.
    """
    if not (sim_hours > 0 and math.isfinite(sim_hours)):
        raise ValueError(f"sim_hours must be a positive number, got {sim_hours!r}")
    with torch.inference_mode():
        return _run(policy, scenario, sim_hours, num_envs, seed, device, progress)


def _run(policy: Policy, scenario: ScenarioConfig, sim_hours: float, num_envs: int, seed: int,
         device: str | torch.device, progress: bool) -> ProtocolResult:
    with phase(f"start-up: {num_envs} worlds of {scenario.name}", leave=False, quiet=not progress or is_quiet()):
        env = make_eval_env(policy, scenario, num_envs, device, seed)
        obs, _ = env.reset(seed=seed)
    B, N = num_envs, env.N
    budget_s = sim_hours * 3600.0
    budget = max(1, math.ceil(budget_s / (env.dt * B)))  # steps per world if every world played its share
    cap = budget + (scenario.goals.E_g + 1) * (env.max_steps + 1) + 1  # plus the longest sequence
    # the current episode of each env only (streamed out when it ends): memory does not grow with
    # sim_hours. poses[k, e] = pose after step k of env e's episode (0 = its start)
    length = env.max_steps + 2
    poses = np.zeros((length, B, N, 3), np.float32)
    term_names = env.task.reward_terms
    terms = np.zeros((length, B, N, len(term_names)), np.float32)
    poses[0] = env.poses.cpu().numpy()
    ep_start = np.zeros(B, np.int64)  # global step at which each env's current episode began
    every = np.arange(B)
    book = SequenceBook(B, budget_s)
    records: list[dict[str, np.ndarray]] = []
    bar = progress_bar("eval", total=budget, unit="step", leave=False, quiet=not progress or is_quiet())
    t0, step, interrupted = time.perf_counter(), 0, False
    try:
        while True:
            # a lower bound is at most the time all worlds have played, B x step x dt < budget_s before step `budget`
            late = step >= budget
            if late and (book.starts_lower_bound((step - ep_start) * env.dt) >= budget_s).all():
                break  # no world's current (or later) episode can start within the budget
            if step >= cap:
                raise RuntimeError("evaluation exceeded its step budget; an episode did not end by T_max")
            actions = policy.act(obs, deterministic=True).to_env()
            obs, _, _, _, info = env.step(actions)
            step += 1
            k = step - ep_start  # (B,) steps into each env's episode, <= max_steps
            now = env.poses.cpu().numpy()
            terms[k - 1, every] = torch.stack([info["reward_terms"][n] for n in term_names], -1).cpu().numpy()
            if "done_envs" in info:
                idx = info["done_envs"].cpu().numpy()
                now[idx] = info["final_poses"].cpu().numpy()
                poses[k, every] = now
                ep = {n: v.cpu().numpy() for n, v in info["episode"].items()}
                fresh_goals = (env.schedule.episodes_with_goals == 0).cpu().numpy()  # a new sequence began
                bound = book.starts_lower_bound((step - ep_start) * env.dt) if late else None  # before booking
                for j, e in enumerate(idx):
                    keep = bound is None or bound[e] < budget_s  # only an episode that may still count is kept
                    if keep:
                        records.append(_record(ep, j, e, ep_start[e], poses[:k[e] + 1, e], terms[:k[e], e],
                                               term_names))
                    book.end_episode(int(e), float(ep["time_s"][j]), bool(fresh_goals[e]),
                                     len(records) - 1 if keep else -1)
                ep_start[idx] = step
                poses[0, idx] = env.poses.cpu().numpy()[idx]  # the next episode's path starts at its start pose
            else:
                poses[k, every] = now
            if step <= budget:
                bar.update(1)
            elif step % 25 == 0:  # past the start budget: the episodes started within it are played to their end
                bar.set_postfix_str(f"+{step - budget} steps finishing the episodes started within the budget")
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    records = [records[i] for i in book.counted()]
    log = _assemble(records, N, env.dt, term_names, world_of(scenario), env.G)
    return ProtocolResult(log, float(log.time_s.sum()), time.perf_counter() - t0, step, B, interrupted, budget_s)


def _record(ep: dict[str, np.ndarray], j: int, e: int, start_step: int, path: np.ndarray, terms: np.ndarray,
            term_names: tuple[str, ...]) -> dict[str, np.ndarray]:
    path = path.copy()
    return {
        "env": np.int64(e), "start_step": np.int64(start_step), "length": ep["length"][j],
        "time_s": ep["time_s"][j], "outcome": ep["outcome"][j], "category": ep["category"][j],
        "combo": ep["combo"][j], "start": ep["start"][j], "goals": ep["goals"][j], "goal": ep["goal"][j],
        "arrival_time_s": ep["arrival_time_s"][j], "distance_m": ep["distance_m"][j],
        "robot_category": ep["robot_category"][j], "final": path[-1],
        "returns": np.stack([ep[f"return_{k}"][j] for k in term_names], -1),
        "path": path, "terms": terms.copy(),
        **({"obstacles": ep["obstacles"][j]} if "obstacles" in ep else {}),
        **({"obstacle_boxes": ep["obstacle_boxes"][j]} if "obstacle_boxes" in ep else {}),
    }


def _assemble(records: list[dict[str, np.ndarray]], n: int, dt: float, term_names: tuple[str, ...],
              world: dict, g: int) -> EpisodeLog:
    order = sorted(range(len(records)), key=lambda i: (int(records[i]["start_step"]), int(records[i]["env"])))
    recs = [records[i] for i in order]

    def col(key: str, shape: tuple[int, ...], dtype) -> np.ndarray:
        if not recs:
            return np.zeros((0, *shape), dtype)
        return np.stack([np.asarray(r[key], dtype) for r in recs])

    return EpisodeLog(
        n_robots=n, dt=dt, env=col("env", (), np.int64), start_step=col("start_step", (), np.int64),
        length=col("length", (), np.int64), time_s=col("time_s", (), np.float64),
        outcome=col("outcome", (), np.int64), category=col("category", (), np.int64),
        combo=col("combo", (), np.int64), start=col("start", (n, 3), np.float64),
        goals=col("goals", (g, 2), np.float64), goal=col("goal", (n,), np.int64),
        arrival_time_s=col("arrival_time_s", (n,), np.float64), distance_m=col("distance_m", (n,), np.float64),
        robot_category=col("robot_category", (n,), np.int64), final=col("final", (n, 3), np.float64),
        returns=col("returns", (n, len(term_names)), np.float64),
        paths=[r["path"] for r in recs], terms=[r["terms"] for r in recs], reward_terms=tuple(term_names),
        world=world, obstacles=col("obstacles", (0, 3), np.float64) if recs and "obstacles" in recs[0] else None,
        obstacle_boxes=col("obstacle_boxes", (0, 4), np.float64) if recs and "obstacle_boxes" in recs[0] else None,
    )
