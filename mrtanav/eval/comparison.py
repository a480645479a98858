"""``mrtanav compare --methods ...``: every method on the same protocol and seeds, one table.

Each method runs the test protocol (:func:`~mrtanav.eval.protocol.run_protocol`) for ``sim_hours``
once per seed (the seed fixes the goal sequence and the sensor noise, so every method sees the
same goals in the same order); the episodes of all seeds are pooled for the table (95% bootstrap
CIs over goal sequences) and the figures, and the per-seed results and their spread (mean +- std over
seeds) are kept in ``summary.json``. Written into ``out``:

* ``table.md``: the Table 3 layout plus success, extra time, extra distance, average speed,
  makespan and TAI, with the paper's published rows;
* ``fig5_metrics.png`` (Fig. 5), ``fig6_collisions_<method>.png`` (Fig. 6, per method),
  ``fig7_collision_map.png`` (Fig. 7);
* ``summary.json`` and ``runs/<method>-seed<k>.json`` (each evaluation's results).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.episode import COLLISION
from mrtanav.eval import plots
from mrtanav.eval.log import EpisodeLog, concat_logs, load_log, save_log
from mrtanav.eval.metrics import METRICS, compute_metrics
from mrtanav.eval.protocol import run_protocol
from mrtanav.eval.run import markdown_table, summarize
from mrtanav.policies.registry import BaselineConfig, make_policy
from mrtanav.utils.files import write_json, write_text
from mrtanav.utils.progress import is_quiet, phase


def run_comparison(methods: list[str], scenario: str = "paper-test", sim_hours: float = 2.0,
                   seeds: tuple[int, ...] = (0, 1, 2), out: str | Path | None = None, num_envs: int = 32,
                   device: str | torch.device = "cpu", with_paper: bool = True,
                   log: Callable[[str], None] = print, baselines: BaselineConfig | None = None,
                   rows_out: list[dict] | None = None, resume: bool = False, jobs: int = 1) -> str:
    """Evaluate ``methods`` (``--policy`` names or files) over ``seeds``; returns the markdown table
    (and appends the pooled row of every method to ``rows_out`` when given). With ``resume``, an
    evaluation (method, seed) that a stopped run in ``out`` finished with the same settings is
    read back from ``out/runs`` (its results and its exact episode log) instead of run again.
    With ``jobs`` > 1 the evaluations run first in that many processes (:mod:`mrtanav.eval.parallel`)."""
    if not methods:
        raise ValueError("give at least one method")
    if not seeds:
        raise ValueError("give at least one seed")
    scen = load_scenario(scenario)
    out_dir = Path(out) if out is not None else None
    if jobs > 1:
        from mrtanav.eval.parallel import plan_tasks, run_tasks

        if out_dir is None:
            raise ValueError("--jobs needs --out: each process writes its evaluations there")
        for spec in methods:
            make_policy(spec, scen, seed=0, device=device, baselines=baselines)  # refuse unknown names first
        run_tasks(plan_tasks({scenario: methods}, seeds, sim_hours, num_envs, device, baselines,
                             lambda s: out_dir, resume), jobs, log)
        resume = True  # every evaluation is on disk now: read back, pooled and drawn as usual
    pooled, logs, per_seed = evaluate_methods(methods, scen, sim_hours, seeds, num_envs, device, log, baselines,
                                              out_dir, resume)
    if rows_out is not None:
        rows_out.extend(pooled)
    table = markdown_table(pooled, with_paper=with_paper)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        crashed = {spec: lg for spec, lg in logs.items() if bool((lg.outcome == COLLISION).any())}
        with phase("comparison figures", total=len(crashed) + 2, unit="fig") as bar:
            plots.fig5_metric_bars(pooled, out_dir / "fig5_metrics.png")
            bar.update()
            for spec, lg in crashed.items():  # no blank charts: methods without collisions are named below
                plots.fig6_collision_trajectories(lg, out_dir / f"fig6_collisions_{_safe(spec)}.png")
                bar.update()
            if crashed:
                plots.fig7_collision_map(crashed, out_dir / "fig7_collision_map.png")
            bar.update()
        clean = [spec for spec in logs if spec not in crashed]
        write_json(out_dir / "summary.json", {"scenario": scen.name, "sim_hours_per_seed": sim_hours,
                                               "seeds": list(seeds), "num_envs": num_envs, "methods": pooled,
                                               "per_seed": per_seed, "metrics": list(METRICS)})
        write_text(out_dir / "table.md", table_page(scen.name, sim_hours, seeds, pooled, table, clean))
    return table


def table_page(scenario: str, sim_hours: float, seeds: tuple[int, ...] | list[int], pooled: list[dict], table: str,
               clean: list[str]) -> str:
    """``table.md``: the header, the table, the methods and the methods without collisions (``clean``)."""
    methods_md = "\n".join(f"* `{r['method']}`: {r['description']}" for r in pooled)
    none = (f"\n\nFigs. 6-7: none for {', '.join(f'`{m}`' for m in clean)} (no episode ended in a collision)."
            if clean else "")
    return _table_header(scenario, sim_hours, tuple(seeds)) + table + "\n\nMethods:\n\n" + methods_md + none + "\n"


def evaluate_methods(methods: list[str], scen: ScenarioConfig, sim_hours: float, seeds: tuple[int, ...],
                     num_envs: int, device: str | torch.device, log: Callable[[str], None],
                     baselines: BaselineConfig | None, out_dir: Path | None, resume: bool = False
                     ) -> tuple[list[dict], dict[str, EpisodeLog], dict[str, list[dict]]]:
    """Every method on ``scen`` for every seed: the pooled result row per method (metrics with
    CIs and the spread over seeds), the pooled episode logs and the per-seed results (written to
    ``out_dir/runs`` as they finish, with each episode log: ``resume`` reads them back)."""
    for spec in methods:
        make_policy(spec, scen, seed=0, device=device, baselines=baselines)  # refuse unknown names first
    with phase(f"compare on {scen.name}", total=len(methods) * len(seeds), unit="run") as bar:
        return _evaluate_all(methods, scen, sim_hours, seeds, num_envs, device, bar, log, baselines, out_dir,
                             resume)


def _evaluate_all(methods: list[str], scen: ScenarioConfig, sim_hours: float, seeds: tuple[int, ...],
                  num_envs: int, device: str | torch.device, bar: Any, log: Callable[[str], None],
                  baselines: BaselineConfig | None, out_dir: Path | None, resume: bool = False
                  ) -> tuple[list[dict], dict[str, EpisodeLog], dict[str, list[dict]]]:
    pooled: list[dict] = []
    logs: dict[str, EpisodeLog] = {}
    per_seed: dict[str, list[dict]] = {}
    say = bar.write if log is print and not is_quiet() else log  # above the bar
    for spec in methods:
        runs, seed_logs = [], []
        for seed in seeds:
            done = _finished_run(out_dir, spec, seed, sim_hours, num_envs, scen.name) if resume else None
            if done is not None:
                runs.append(done[0])
                seed_logs.append(done[1])
                bar.update()
                say(f"{spec} seed {seed}: read back from {out_dir / 'runs'}")
                continue
            t0 = time.perf_counter()
            bar.set_postfix_str(f"{spec} seed {seed}")
            r, lg = evaluate_one(spec, scen, seed, sim_hours, num_envs, device, baselines, out_dir,
                                 progress=not is_quiet())
            runs.append(r)
            seed_logs.append(lg)
            bar.update()
            say(f"{done_line(r)} ({time.perf_counter() - t0:.0f} s)")
        pool = concat_logs(seed_logs)
        metrics = compute_metrics(pool, scen.robot.v_max, runs[0]["n_goals_input"], seed=0,
                                  goal_radius=scen.task.goal_radius)
        spread = {f"{k}_seed_std": float(np.std([r[k] for r in runs])) for k in METRICS if k != "tai"}
        pooled.append({"method": spec, "description": runs[0]["description"], "scenario": scen.name,
                       "seeds": list(seeds), "sim_hours_per_seed": sim_hours, "episodes": pool.n_episodes,
                       "n_goals_input": runs[0]["n_goals_input"], "split": runs[0]["split"], **metrics, **spread})
        logs[spec] = pool
        per_seed[spec] = runs
    return pooled, logs, per_seed


def evaluate_one(spec: str, scen: ScenarioConfig, seed: int, sim_hours: float, num_envs: int,
                 device: str | torch.device, baselines: BaselineConfig | None, out_dir: Path | None,
                 progress: bool = False) -> tuple[dict, EpisodeLog]:
    """One (method, seed) evaluation: its result row and episode log, both written to ``out_dir/runs``
    (the log first, so a record always has its log) where :func:`_finished_run` reads them back."""
    policy, about = make_policy(spec, scen, seed=seed, device=device, baselines=baselines)
    n_in = policy.n_goals_input or scen.G
    res = run_protocol(policy, scen, sim_hours, num_envs=num_envs, seed=seed, device=device, progress=progress)
    if res.interrupted:
        raise KeyboardInterrupt
    r = summarize(res, scen, spec, n_in, seed, policy_spec=spec)
    r["description"] = about
    if out_dir is not None:
        (out_dir / "runs").mkdir(parents=True, exist_ok=True)
        save_log(res.log, out_dir / "runs" / f"{_safe(spec)}-seed{seed}.log.npz")  # before its record
        write_json(out_dir / "runs" / f"{_safe(spec)}-seed{seed}.json", {**r, "budget_sim_hours": sim_hours})
    return r, res.log


def done_line(r: dict) -> str:
    """The one line said when an evaluation finishes."""
    return (f"{r['method']} seed {r['seed']}: {r['episodes']} episodes, success {100 * r['success_rate']:.1f}%, "
            f"collisions {r['collision_pct']:.2f}%")


def _finished_run(out_dir: Path | None, spec: str, seed: int, sim_hours: float, num_envs: int, scenario: str
                  ) -> tuple[dict, EpisodeLog] | None:
    """The results and episode log of (spec, seed) that a stopped comparison in ``out_dir``
    finished with these settings, else None."""
    if out_dir is None:
        return None
    base = out_dir / "runs" / f"{_safe(spec)}-seed{seed}"
    try:
        r = json.loads(Path(f"{base}.json").read_text(encoding="utf-8"))
        if (r.get("seed"), r.get("num_envs"), r.get("budget_sim_hours"), r.get("scenario")) != \
                (seed, num_envs, sim_hours, scenario):
            return None
        lg = load_log(Path(f"{base}.log.npz"))
    except (OSError, ValueError, KeyError):
        return None
    r.pop("budget_sim_hours", None)
    for k in METRICS:  # JSON has no NaN: an undefined metric was written as null
        if k in r and r[k] is None:
            r[k] = float("nan")
    missing = [k for k in METRICS if k not in r]
    if missing:  # a metric added after this evaluation ran: computed from its episode log (same seed and draws)
        goal_radius = r.get("scenario_config", {}).get("task", {}).get("goal_radius", 0.2)
        m = compute_metrics(lg, r["v_max"], r["n_goals_input"], seed=seed, goal_radius=goal_radius)
        r.update({key: m[key] for k in missing for key in (k, f"{k}_ci95")})
    return r, lg


def _safe(spec: str) -> str:
    """A file-name-safe label: a built-in name as is, a policy file by its stem."""
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in Path(spec).stem) or "method"


def _table_header(scenario: str, hours: float, seeds: tuple[int, ...]) -> str:
    return (f"## {scenario}: {hours:g} simulated h x {len(seeds)} seeds ({', '.join(map(str, seeds))}) per method, "
            f"pooled ({hours * len(seeds):g} h)\n\n"
            "95% bootstrap CIs (resampling goal sequences) in brackets; `episodes` is the pooled count. "
            "Navigation-only methods see one pre-assigned goal, so their TAI is 0 by Eq. 14; compare their "
            "Category B rate and makespan instead.\n\n")
