"""``mrtanav eval`` and ``mrtanav compare``: protocol -> metrics -> files, figures and report."""

from __future__ import annotations

import shutil
import warnings
from dataclasses import replace
from pathlib import Path

import torch

from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.episode import COLLISION, SUCCESS
from mrtanav.eval import pipeline, plots
from mrtanav.eval.evaluated import load_results
from mrtanav.eval.log import EpisodeLog
from mrtanav.eval.paper_table import PAPER_TABLE3
from mrtanav.eval.protocol import ProtocolResult, check_budget, run_protocol
from mrtanav.eval.report import write_report
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import summarize
from mrtanav.eval.tables import markdown_table, tai_note, tai_warning
from mrtanav.policies.base import Policy
from mrtanav.policies.registry import BaselineConfig, make_policy
from mrtanav.utils.files import check_out_folder, write_json
from mrtanav.utils.lock import LOCK_NAME, FolderLock, remove_leftover_temp_files
from mrtanav.utils.progress import is_quiet, phase
from mrtanav.utils.signals import interrupt_guard

# re-exported: callers import these from here (the tables and the results row moved to their own modules)
__all__ = ["EVAL_OUTPUTS", "PAPER_TABLE3", "budget_line", "compare", "empty_figures", "evaluate", "load_results",
           "markdown_table", "prepare_out", "summarize", "tai_note", "tai_warning", "write_outputs"]

def write_outputs(out: Path, results: dict, log: EpisodeLog, description: dict[str, str],
                  training_csv: Path | None = None, progress: bool = False) -> dict[str, Path]:
    """results.json, the episode log, figures and report.html; with ``progress``, a bar per phase."""
    quiet = not progress or is_quiet()
    out.mkdir(parents=True, exist_ok=True)
    with phase(f"writing results.json, episodes.csv, trajectories ({log.n_episodes} episodes)", quiet=quiet):
        write_json(out / "results.json", results)
        log.write_csv(out / "episodes.csv")
        log.write_world(out / "world.json")
        log.write_trajectories(out / "trajectories.npz")
    fig = out / "figures"
    jobs = [  # (label, figure, args, relative cost: the workers start with the slowest)
        ("Fig. 5: metrics", plots.fig5_metric_bars, ([results], fig / "fig5_metrics.png"), 2.0),
        ("Fig. 6: episodes ending in collisions", plots.fig6_collision_trajectories,
         (log, fig / "fig6_collisions.png"), 1.0),
        ("Fig. 7: collision locations", plots.fig7_collision_map, ({results["method"]: log},
                                                                   fig / "fig7_collision_map.png"), 1.0),
        ("Fig. 8: successful episodes", plots.fig8_success_trajectories, (log, fig / "fig8_successes.png"), 1.6),
        ("Fig. 9: goals reached per robot", plots.fig9_goal_distribution, (log, fig / "fig9_goals.png"), 1.0),
        ("Fig. 10: reward terms, a successful episode", plots.fig_reward_terms,
         (log, SUCCESS, fig / "fig10_rewards_success.png"), 1.1),
        ("Fig. 11: reward terms, a collision episode", plots.fig_reward_terms,
         (log, COLLISION, fig / "fig11_rewards_collision.png"), 1.1),
        ("Time-outs: episodes that timed out", plots.fig_timeouts, ([results], fig / "timeouts.png"), 0.8),
    ]
    empty = empty_figures(log)
    jobs = [j for j in jobs if j[0] not in empty]  # no blank charts: the report says "none" instead
    with_fig4 = training_csv is not None and training_csv.is_file()
    with phase("figures", total=len(jobs) + with_fig4, unit="fig", quiet=quiet) as bar:
        figures = plots.render(jobs, done=bar.update)
        if with_fig4:
            figures = {"Fig. 4: reward during training": plots.fig4_training_curve(
                training_csv, fig / "fig4_training.png", labels=[results["method"]]), **figures}
            bar.update()
    with phase("report.html", quiet=quiet):
        write_report(out / "report.html", results, log, figures, description, empty=empty)
    return figures


def empty_figures(log: EpisodeLog) -> dict[str, str]:
    """The per-evaluation figures that would have nothing to draw, and why."""
    collisions = bool((log.outcome == COLLISION).any())
    successes = bool((log.outcome == SUCCESS).any())
    out = {}
    if not collisions:
        why = "no episode ended in a collision"
        out.update({"Fig. 6: episodes ending in collisions": why, "Fig. 7: collision locations": why,
                    "Fig. 11: reward terms, a collision episode": why})
    if not successes:
        why = "no episode was a full success"
        out.update({"Fig. 8: successful episodes": why, "Fig. 10: reward terms, a successful episode": why})
    if log.n_episodes == 0 or not bool(log.reached.any()):
        out["Fig. 9: goals reached per robot"] = "no robot reached a goal"
    return out


# what `evaluate` writes into its folder (an --overwrite removes exactly these first)
EVAL_OUTPUTS = ("results.json", "episodes.csv", "world.json", "trajectories.npz", "report.html", "figures")


def prepare_out(out: str | Path, overwrite: bool, remove: bool = True) -> Path:
    """Check an evaluation folder before anything runs: writable, and empty unless ``overwrite``
    (then the previous evaluation's files are removed, so none of them outlives it)."""
    out = check_out_folder(out, "--out")
    present = [p.name for p in out.iterdir() if p.name != LOCK_NAME and not p.name.startswith(".write-test-")
               and not (p.name.startswith(".") and ".tmp-" in p.name)]  # a killed writer's leftovers
    if present and not overwrite:
        raise ValueError(f"--out {out} is not empty ({', '.join(sorted(present)[:4])}"
                         f"{', ...' if len(present) > 4 else ''}); pass --overwrite to replace an earlier evaluation, "
                         "or choose another folder")
    for name in EVAL_OUTPUTS if present and remove else ():
        target = out / name
        if target.is_dir():
            shutil.rmtree(target)
        elif target.exists():
            target.unlink()
    return out


def evaluate(policy_spec: str | Policy, scenario: str | ScenarioConfig, sim_hours: float | None,
             out: str | Path | None, num_envs: int = 32, seed: int = 0, device: str | torch.device = "cpu",
             progress: bool = False, n_goals_input: int | None = None, method: str | None = None,
             baselines: BaselineConfig | None = None, overwrite: bool = False, episodes: int | None = None) -> dict:
    """Run the protocol and, if ``out`` is given, write results.json, the logs, figures and report.

    The budget is ``sim_hours``, or ``episodes`` (N, with ``sim_hours`` None: the first N episodes
    are counted, ``--episodes``). ``out`` is checked (writable; empty unless ``overwrite``) and
    locked before anything runs. The first Ctrl-C or SIGTERM stops the protocol and keeps the
    episodes finished so far (``interrupted``); later ones are ignored until the results and report
    are written. SIGHUP (a closed terminal) is handled like SIGTERM, and a signal that arrives
    while the files are written only delays the exit until they are complete."""
    check_budget(sim_hours, episodes)
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)

    def load() -> tuple[Policy, str]:
        if not isinstance(policy_spec, str):
            return policy_spec, getattr(policy_spec, "description", policy_spec.name)
        with phase(f"start-up: loading {policy_spec}", quiet=not progress or is_quiet()):
            return make_policy(policy_spec, scen, seed=seed, device=device, baselines=baselines)

    settings = EvalSettings(sim_hours=EvalSettings.sim_hours if sim_hours is None else sim_hours, episodes=episodes,
                            seeds=(seed,), num_envs=num_envs, device=device,
                            baselines=baselines, overwrite=overwrite, quiet=not progress)
    if out is None:
        policy, about = load()
        return _evaluate(policy, about, policy_spec, scen, settings, n_goals_input, method)
    with FolderLock(check_out_folder(out, "--out"), "eval"):  # an unusable --out is refused before anything loads
        prepare_out(out, overwrite, remove=False)  # so is a non-empty one without --overwrite
        policy, about = load()  # and a bad --policy before --overwrite removes anything
        out = prepare_out(out, overwrite)
        remove_leftover_temp_files(out)  # of a writer killed in this folder earlier (we hold its lock)
        return _evaluate(policy, about, policy_spec, scen, replace(settings, out=out), n_goals_input, method)


def _evaluate(policy: Policy, about: str, policy_spec: str | Policy, scen: ScenarioConfig, settings: EvalSettings,
              n_goals_input: int | None, method: str | None) -> dict:
    n_in = n_goals_input or policy.n_goals_input or scen.G
    seed = settings.seeds[0]
    with interrupt_guard("mrtanav: writing the results; further interrupts are ignored until they are written"
                         ) as guard:
        res = run_protocol(policy, scen, settings.budget_hours, num_envs=settings.num_envs, seed=seed,
                           device=settings.device, progress=not settings.quiet, episodes=settings.episodes)
        guard.shield()  # the interrupt ends the protocol, never the writing
        results = summarize(res, scen, method or policy.name, n_in, seed,
                            policy_spec=policy_spec if isinstance(policy_spec, str) else None)
        if settings.out is not None:
            _write(res, results, about, policy_spec, scen, settings, n_in)
        return results


def _write(res: ProtocolResult, results: dict, about: str, policy_spec: str | Policy, scen: ScenarioConfig,
           settings: EvalSettings, n_in: int) -> None:
    budget, counted = (f"{settings.sim_hours} simulated h", "every episode started within the budget is counted") \
        if settings.episodes is None else (f"{settings.episodes} episodes", "its first episodes are counted")
    description = {"policy": f"{results['method']}: {about}", "scenario": f"{scen.name}: {scen.description}",
                   "robots / goals": f"{scen.n_robots} / {scen.G}",
                   "protocol": f"{budget} over {settings.num_envs} envs, counted as one world's timeline (goal "
                               f"sequences end to end; {counted}); argmax actions",
                   "goals input N_i": str(n_in), "v_max for the metrics": f"{scen.robot.v_max} m/s"}
    training_csv = Path(policy_spec).parent / "progress.csv" if isinstance(policy_spec, str) else None
    write_outputs(Path(settings.out), results, res.log, description, training_csv, not settings.quiet)


def budget_line(results: dict) -> str:
    """What was simulated: ``--sim-hours`` is a start budget (episodes that start within it, on one
    world's timeline, are played to their end), so the counted hours can exceed it, and the worlds
    simulate a little more than they count (the episodes started past the budget are dropped)."""
    budget = results.get("sim_hours_budget")
    if results.get("budget") == "episodes":
        head = f"{results['episodes']} episodes (the first {results['episodes_budget']} to start, --episodes)"
    elif budget:
        head = f"{results['episodes']} episodes started within the {budget:g} h budget"
    else:
        head = f"{results['episodes']} episodes"
    total = results.get("simulated_s")
    more = f"; {total / 3600:.2f} simulated h in all over {results['num_envs']} envs" if total else ""
    return f"{head}: {results['sim_seconds'] / 3600:.2f} simulated h counted{more}, in {results['wall_s']:.1f} s"


def compare(run_dirs: list[str | Path], out: str | Path | None = None, with_paper: bool = True) -> str:
    """Deprecated: use :func:`mrtanav.eval.pipeline.compare` with ``target=None``.

    Table 3 layout (markdown) of several evaluations; writes Fig. 5 and Fig. 7 into ``out``."""
    warnings.warn("mrtanav.eval.run.compare is deprecated; use mrtanav.eval.pipeline.compare(folders, None, settings)",
                  DeprecationWarning, stacklevel=2)
    settings = EvalSettings(out=Path(out) if out is not None else None, with_paper=with_paper)
    return pipeline.compare(run_dirs, None, settings).text
