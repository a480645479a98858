"""The paper's test protocol (Sec. 5.3), batched: run a controller for a simulated duration.

The paper ran one world for 2 h of simulated time on the 43 ``paper-test`` goal pairs, changing
the goals when every robot reached a unique goal or after E_g = 5 episodes, with deterministic
(argmax) actions. Here B worlds run in parallel, and their episodes are counted as that one world
would have played them (:mod:`mrtanav.eval.sequences`): goal sequences (a goal set and its
repeats) in the order they started, laid end to end; an episode counts if it starts within the
``sim_hours`` budget on that timeline, and is then played to its end (counting by start time keeps
long episodes, time-outs, from being under-counted). With an episode budget (``episodes`` = N,
``mrtanav eval --episodes N``) the first N episodes on that timeline count instead, and the run stops
once they have all ended. The result does not depend on B beyond sampling noise (tested).
``sim_seconds`` is the summed duration of the counted episodes.

This module steps the worlds; what is kept of each episode (paths, reward terms, records) is
:class:`~mrtanav.eval.recorder.EpisodeRecorder`, and what counts (the sequence timeline and its
bounds) :class:`~mrtanav.eval.sequences.SequenceBook`.
"""

from __future__ import annotations

import math
import numbers
import time
from dataclasses import dataclass
from typing import Any

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.eval.log import EpisodeLog, world_of
from mrtanav.eval.recorder import EpisodeRecorder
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
    budget_s: float = 0.0  # the start budget (--sim-hours x 3600); 0 with an episode budget
    budget_episodes: int | None = None  # the episode budget (--episodes N), or None


def make_eval_env(policy: Policy, scenario: ScenarioConfig, num_envs: int, device: str | torch.device,
                  seed: int) -> BatchedEnv:
    """The batched driver running the task the policy declares (``policy.task``)."""
    return BatchedEnv(scenario, num_envs=num_envs, device=device, seed=seed, task=policy.task)


def check_budget(sim_hours: float | None, episodes: int | None) -> None:
    """Exactly one budget: ``sim_hours`` (a positive number) or ``episodes`` (a positive integer)."""
    if (sim_hours is None) == (episodes is None):
        raise ValueError("give one budget: sim_hours (simulated hours) or episodes (a number of episodes), not "
                         f"{'both' if episodes is not None else 'neither'}")
    if episodes is not None:
        if isinstance(episodes, bool) or not isinstance(episodes, numbers.Integral) or episodes < 1:
            raise ValueError(f"episodes must be a positive integer, got {episodes!r}")
    elif isinstance(sim_hours, bool) or not isinstance(sim_hours, numbers.Real) or \
            not (sim_hours > 0 and math.isfinite(sim_hours)):
        raise ValueError(f"sim_hours must be a positive number, got {sim_hours!r}")


def run_protocol(policy: Policy, scenario: ScenarioConfig, sim_hours: float | None, num_envs: int = 32,
                 seed: int = 0, device: str | torch.device = "cpu", progress: bool = False,
                 episodes: int | None = None) -> ProtocolResult:
    """Run ``policy`` (argmax actions) on ``scenario``; see the module doc for what is counted.

    The budget is ``sim_hours`` of episode starts, or (``episodes`` = N, ``sim_hours`` None) the
    first N episodes of the timeline, each played to its end. Ctrl-C stops early and returns the
    episodes finished so far (``interrupted=True``). The whole run is in ``torch.inference_mode``
    (nothing here needs gradients; it skips autograd's bookkeeping on every tensor operation of the
    simulator, ~10% of an evaluation): the same kernels, so the same results, and the environment
    never outlives the call.
    """
    check_budget(sim_hours, episodes)
    with torch.inference_mode():
        return _run(policy, scenario, sim_hours, episodes, num_envs, seed, device, progress)


def _run(policy: Policy, scenario: ScenarioConfig, sim_hours: float | None, episodes: int | None, num_envs: int,
         seed: int, device: str | torch.device, progress: bool) -> ProtocolResult:
    quiet = not progress or is_quiet()
    with phase(f"start-up: {num_envs} worlds of {scenario.name}", leave=False, quiet=quiet):
        env = make_eval_env(policy, scenario, num_envs, device, seed)
        obs, _ = env.reset(seed=seed)
    budget_s = 0.0 if sim_hours is None else sim_hours * 3600.0
    longest = (scenario.goals.E_g + 1) * (env.max_steps + 1) + 1  # steps of the longest sequence
    if episodes is None:
        budget = max(1, math.ceil(budget_s / (env.dt * num_envs)))  # steps per world if every world played its share
        cap = budget + longest
    else:  # every step may book an episode that cannot count: the bounds decide from the start
        budget, cap = 0, (episodes + 1) * (env.max_steps + 1) + longest
    rec = EpisodeRecorder(num_envs, env.N, env.max_steps, env.task.reward_terms, env.poses.cpu().numpy())
    book = SequenceBook(num_envs, budget_s, episodes)
    bar = progress_bar("eval", total=budget or episodes, unit="step" if episodes is None else "episode", leave=False,
                       quiet=quiet)
    t0, step, interrupted, shown = time.perf_counter(), 0, False, 0
    try:
        while True:
            # a lower bound is at most the time all worlds have played, B x step x dt < budget_s before step `budget`
            late = step >= budget
            if late and not book.may_start(rec.elapsed(step, env.dt)).any():
                break  # no world's current (or later) episode can start within the budget
            if step >= cap:
                raise RuntimeError("evaluation exceeded its step budget; an episode did not end by T_max")
            obs, _, _, _, info = env.step(policy.act(obs, deterministic=True).to_env())
            step += 1
            _book_step(env, info, rec, book, step, late)
            if episodes is None:
                _show(bar, step, budget)
            else:
                shown = _show_episodes(bar, min(book.kept, episodes), shown)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    log = rec.log(book.counted(), env.dt, world_of(scenario), env.G)
    return ProtocolResult(log, float(log.time_s.sum()), time.perf_counter() - t0, step, num_envs, interrupted,
                          budget_s, episodes)


def _book_step(env: BatchedEnv, info: dict, rec: EpisodeRecorder, book: SequenceBook, step: int,
               late: bool) -> None:
    """Hand global ``step``'s poses and reward terms to the recorder; book the episodes that ended
    (recorded only if they may still count: ``late``, past the budget, the bounds decide)."""
    now = env.poses.cpu().numpy()
    step_terms = torch.stack([info["reward_terms"][n] for n in rec.term_names], -1).cpu().numpy()
    if "done_envs" not in info:
        rec.after_step(step, now, step_terms)
        return
    idx = info["done_envs"].cpu().numpy()
    now[idx] = info["final_poses"].cpu().numpy()
    k = rec.after_step(step, now, step_terms)
    ep = {n: v.cpu().numpy() for n, v in info["episode"].items()}
    fresh_goals = (env.schedule.episodes_with_goals == 0).cpu().numpy()  # a new sequence began
    may_count = book.may_start(rec.elapsed(step, env.dt)) if late else None  # before booking
    for j, e in enumerate(idx):
        kept = rec.keep(ep, j, e, k[e]) if may_count is None or may_count[e] else -1
        book.end_episode(int(e), float(ep["time_s"][j]), bool(fresh_goals[e]), kept)
    rec.restart(idx, step, env.poses.cpu().numpy()[idx])


def _show(bar: Any, step: int, budget: int) -> None:
    """The progress bar: steps up to the budget, then how far past it the started episodes run."""
    if step <= budget:
        bar.update(1)
    elif step % 25 == 0:  # past the start budget: the episodes started within it are played to their end
        bar.set_postfix_str(f"+{step - budget} steps finishing the episodes started within the budget")


def _show_episodes(bar: Any, done: int, shown: int) -> int:
    """The progress bar of an episode budget: ``done`` episodes that may count have ended, ``shown``
    of them are on the bar; returns what the bar shows now."""
    if done > shown:
        bar.update(done - shown)
    return max(done, shown)
