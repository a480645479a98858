"""One (method, scenario, seed) evaluation and its record on disk.

:func:`evaluate_one` runs the test protocol (:func:`~mrtanav.eval.protocol.run_protocol`) once and,
when the settings name an ``out`` folder, writes its episode log and then its result row into
``out/runs/<method>-seed<k>.{log.npz,json}`` (the log first, so a record always has its log).
:func:`finished_run` reads such a record back when it was made with the same settings (what
``--resume`` and the worker processes rely on); :func:`evaluate_or_read` is the two together.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from mrtanav.env.config import ScenarioConfig
from mrtanav.eval.evaluated import check_run_record
from mrtanav.eval.log import EpisodeLog, load_log, save_log
from mrtanav.eval.metrics import METRICS, compute_metrics
from mrtanav.eval.protocol import ProtocolResult, run_protocol
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.splits import split_of
from mrtanav.policies.registry import make_policy
from mrtanav.utils.config import to_dict
from mrtanav.utils.files import write_json
from mrtanav.utils.provenance import provenance


@dataclass(frozen=True)
class EvalTask:
    """One evaluation: ``spec`` (a ``--policy`` name or file) on ``scenario`` (a bundled name or a
    YAML path) with ``seed``; the rest is in the :class:`EvalSettings` it runs with."""

    spec: str
    scenario: str
    seed: int


def summarize(res: ProtocolResult, scenario: ScenarioConfig, method: str, n_goals_input: int, seed: int,
              n_boot: int = 2000, policy_spec: str | None = None) -> dict:
    """results.json content: metadata, the split (for ``policy_spec``, a ``--policy`` name or file:
    what the policy saw there, ``eval.splits``), every metric and its 95% CI."""
    metrics = compute_metrics(res.log, scenario.robot.v_max, n_goals_input, n_boot=n_boot, seed=seed,
                              goal_radius=scenario.task.goal_radius)
    budget = {"budget": "sim_hours", "sim_hours_budget": res.budget_s / 3600} if res.budget_episodes is None else \
        {"budget": "episodes", "episodes_budget": res.budget_episodes}
    out = {"method": method, "scenario": scenario.name, "split": split_of(scenario.name, seed, policy_spec),
           "episodes": res.log.n_episodes, "sim_seconds": res.sim_seconds, **budget,
           "simulated_s": res.steps * res.num_envs * scenario.task.dt, "n_goals_input": n_goals_input,
           "n_goals": scenario.G,
           "n_robots": scenario.n_robots, "num_envs": res.num_envs, "seed": seed, "wall_s": res.wall_s,
           "steps_per_env": res.steps, "v_max": scenario.robot.v_max, "interrupted": res.interrupted, **metrics,
           "provenance": provenance(), "scenario_config": to_dict(scenario)}
    out["warnings"] = budget_warnings(out)
    return out


MIN_EPISODES = 30  # fewer counted episodes than this: a warning (the metrics' CIs are wide)


def budget_warnings(r: dict) -> list[str]:
    """What a result row's budget warns of (one sentence each, no prefix): fewer than
    :data:`MIN_EPISODES` episodes counted, or more than half of the simulated time discarded
    (episodes that started after the budget, and those still running at the end)."""
    more = "--episodes" if r.get("budget") == "episodes" else "--sim-hours (or give --episodes N)"
    out = []
    if r["episodes"] < MIN_EPISODES:
        out.append(f"only {r['episodes']} episodes counted (fewer than {MIN_EPISODES}): the metrics are noisy; "
                   f"raise {more}")
    total = r.get("simulated_s") or 0.0
    if total > 0 and (total - r["sim_seconds"]) / total > 0.5:
        out.append(f"{100 * (total - r['sim_seconds']) / total:.0f}% of the {total / 3600:.2f} simulated h was "
                   f"discarded (episodes that started after the budget): use fewer --envs (now {r['num_envs']}) or "
                   f"more {more}")
    return out


def safe_name(spec: str) -> str:
    """A file-name-safe label: a built-in name as is, a policy file by its stem."""
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in Path(spec).stem) or "method"


def run_record(out: Path, spec: str, seed: int) -> Path:
    """The record's path without its suffix: ``out/runs/<method>-seed<k>``."""
    return out / "runs" / f"{safe_name(spec)}-seed{seed}"


def done_line(r: dict) -> str:
    """The one line said when an evaluation finishes."""
    return (f"{r['method']} seed {r['seed']}: {r['episodes']} episodes, success {100 * r['success_rate']:.1f}%, "
            f"collisions {r['collision_pct']:.2f}%")


def evaluate_one(spec: str, scenario: ScenarioConfig, seed: int, settings: EvalSettings,
                 progress: bool = False) -> tuple[dict, EpisodeLog]:
    """One (method, seed) evaluation: its result row and episode log, both written to
    ``settings.out/runs`` when ``out`` is set (the log first), where :func:`finished_run` reads them back."""
    policy, about = make_policy(spec, scenario, seed=seed, device=settings.device, baselines=settings.baselines)
    n_in = policy.n_goals_input or scenario.G
    res = run_protocol(policy, scenario, settings.budget_hours, num_envs=settings.num_envs, seed=seed,
                       device=settings.device, progress=progress, episodes=settings.episodes)
    if res.interrupted:
        raise KeyboardInterrupt
    r = summarize(res, scenario, spec, n_in, seed, policy_spec=spec)
    r["description"] = about
    if settings.out is not None:
        base = run_record(settings.out, spec, seed)
        base.parent.mkdir(parents=True, exist_ok=True)
        save_log(res.log, Path(f"{base}.log.npz"))  # before its record
        write_json(Path(f"{base}.json"), {**r, "budget_sim_hours": settings.budget_hours,
                                          "budget_episodes": settings.episodes})
    return r, res.log


def finished_run(spec: str, scenario_name: str, seed: int, settings: EvalSettings
                 ) -> tuple[dict, EpisodeLog] | None:
    """The results and episode log of (spec, seed) that a stopped comparison in ``settings.out``
    finished on ``scenario_name`` with these settings (seed, envs, hours or episodes), else None."""
    if settings.out is None:
        return None
    base = run_record(settings.out, spec, seed)
    try:
        r = check_run_record(json.loads(Path(f"{base}.json").read_text(encoding="utf-8")), f"{base}.json")
        if (r.get("seed"), r.get("num_envs"), r.get("budget_sim_hours"), r.get("budget_episodes"), r.get("scenario")) \
                != (seed, settings.num_envs, settings.budget_hours, settings.episodes, scenario_name):
            return None
        lg = load_log(Path(f"{base}.log.npz"))
    except (OSError, ValueError, KeyError):
        return None
    r.pop("budget_sim_hours", None)
    r.pop("budget_episodes", None)
    for k in METRICS:  # JSON has no NaN: an undefined metric was written as null
        if k in r and r[k] is None:
            r[k] = float("nan")
    missing = [k for k in METRICS if k not in r]
    if missing:  # a metric added after this evaluation ran: computed from its episode log (same seed and draws)
        goal_radius = r.get("scenario_config", {}).get("task", {}).get("goal_radius", 0.2)
        m = compute_metrics(lg, r["v_max"], r["n_goals_input"], seed=seed, goal_radius=goal_radius)
        r.update({key: m[key] for k in missing for key in (k, f"{k}_ci95")})
    return r, lg


def evaluate_or_read(task: EvalTask, scenario: ScenarioConfig, settings: EvalSettings,
                     say: Callable[[str], None], progress: bool = False) -> tuple[dict, EpisodeLog]:
    """``task``'s record read back (with ``settings.resume``, when one with these settings is on
    disk), else :func:`evaluate_one`; says which, in one line."""
    done = finished_run(task.spec, scenario.name, task.seed, settings) if settings.resume else None
    if done is not None:
        say(f"{task.spec} seed {task.seed}: read back from {settings.out / 'runs'}")
        return done
    t0 = time.perf_counter()
    r, lg = evaluate_one(task.spec, scenario, task.seed, settings, progress=progress)
    say(f"{done_line(r)} ({time.perf_counter() - t0:.0f} s)")
    return r, lg
