"""One entry for comparisons: :func:`compare` (``mrtanav compare``).

``compare(methods, target, settings, executor)`` evaluates every method (``--policy`` names or
files) for every seed of ``settings`` on ``target``:

* one scenario (a bundled name or a YAML path): every method on the same protocol and seeds (the
  seed fixes the goal sequence and the sensor noise), the seeds' episodes pooled into one row per
  method (:mod:`mrtanav.eval.aggregate`); written into ``settings.out``: ``table.md``,
  ``summary.json``, ``report.html``, Figures 5-7, ``timeouts.png`` and ``runs/<method>-seed<k>.json``
  (:mod:`mrtanav.eval.outputs`);
* a family (``scale``, ``dense``), a comma-separated list or a list of scenarios: that comparison
  per scenario in ``out/<scenario>/`` (a method that cannot run a scenario is left out of it, with
  the reason), then ``family.md``, ``family.json``, ``report.html``, ``family_metrics.png`` and
  ``family_timeouts.png`` in ``out``;
* ``None``: ``methods`` are folders that ``mrtanav eval`` wrote, tabulated as they are.

The evaluations run through ``executor`` (:class:`~mrtanav.eval.executor.SerialExecutor` by
default, or :class:`~mrtanav.eval.parallel.ProcessExecutor`); each one is cached in ``out/runs``
(:mod:`mrtanav.eval.single`), so ``settings.resume`` reads back what a stopped run finished.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from mrtanav.eval import adding
from mrtanav.eval.aggregate import ScenarioTable, add_family_columns, pool_scenario
from mrtanav.eval.evaluated import compare_folders, scenario_folders
from mrtanav.eval.executor import Executor, SerialExecutor
from mrtanav.eval.families import family_scenarios, is_family, method_fits, render_family_table, scenario_list
from mrtanav.eval.outputs import finished_scenario, write_family, write_scenario
from mrtanav.eval.parallel import ProcessExecutor
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import EvalTask
from mrtanav.eval.tables import markdown_table
from mrtanav.policies.registry import make_policy


@dataclass
class Comparison:
    """What :func:`compare` returns: the markdown (a scenario's table, or ``family.md``) and the pooled rows."""

    text: str
    rows: list[dict]


def executor_for(jobs: int) -> Executor:
    """In this process for ``jobs`` <= 1, else in ``jobs`` worker processes (``--jobs``)."""
    return ProcessExecutor(jobs) if jobs > 1 else SerialExecutor()


def compare(methods: Sequence[str | Path], target: str | Sequence[str] | None, settings: EvalSettings | None = None,
            executor: Executor | None = None, log: Callable[[str], None] = print) -> Comparison:
    """Compare ``methods`` on ``target`` (a scenario, a family, a list of scenarios, or None for
    finished ``mrtanav eval`` folders); see the module doc."""
    settings = settings if settings is not None else EvalSettings()
    executor = executor if executor is not None else SerialExecutor()
    if target is None:
        text, rows = compare_folders(methods, settings)
        return Comparison(text, rows)
    if getattr(executor, "needs_out", False) and settings.out is None:
        raise ValueError("--jobs needs --out: each process writes its evaluations there")
    if isinstance(target, str) and not is_family(target):
        text, table = compare_scenario([str(m) for m in methods], target, settings, executor, log)
        return Comparison(text, table.rows)
    return compare_family([str(m) for m in methods], target, settings, executor, log)


def compare_scenario(methods: list[str], scenario: str, settings: EvalSettings, executor: Executor,
                     log: Callable[[str], None] = print) -> tuple[str, ScenarioTable]:
    """Every method on one scenario: the markdown table (with the paper's rows when
    ``settings.with_paper``) and the pooled rows; the files in ``settings.out`` when set."""
    if not methods:
        raise ValueError("give at least one method")
    scen = settings.load(scenario)
    for spec in methods:  # refuse unknown names before anything runs
        make_policy(spec, scen, seed=0, device=settings.device, baselines=settings.baselines)
    kept = adding.kept_rows(settings.out, scen.name, settings) if settings.add and settings.out is not None else None
    tasks = [EvalTask(spec, scenario, seed) for spec in methods for seed in settings.seeds]
    table = pool_scenario(methods, scen, executor.run(tasks, settings, log), settings)
    if kept is not None:
        table = adding.merge(kept, table)
    text = markdown_table(table.rows, with_paper=settings.with_paper)
    if settings.out is not None:
        write_scenario(settings.out, table, text, settings)
    return text, table


def compare_family(methods: list[str], family: str | Sequence[str], settings: EvalSettings, executor: Executor,
                   log: Callable[[str], None] = print) -> Comparison:
    """Every method on every scenario of ``family``, one scenario after another (each one's files
    written before the next starts); with ``settings.resume``, a scenario whose folder holds a
    finished comparison of these settings is read back."""
    label = family if isinstance(family, str) else ",".join(family)
    names = family_scenarios(family) if isinstance(family, str) else scenario_list(list(family))
    cfgs = {s: settings.load(s) for s in names}
    fits = {s: {m: method_fits(m, cfgs[s], settings) for m in methods} for s in names}
    plan = {s: [m for m in methods if fits[s][m] is None] for s in names}
    skipped = {s: {m: why for m, why in fits[s].items() if why is not None} for s in names}
    rows: list[dict] = []
    folders = scenario_folders(names)  # a YAML path's folder by its stem: never outside out
    for s in names:
        if plan[s]:
            rows.extend(_family_member(plan[s], s, folders[s], settings, executor, log))
        elif settings.add and settings.out is not None:  # nothing new runs here: the kept rows stay in the table
            rows.extend(adding.kept_rows(settings.out / folders[s], cfgs[s].name, settings)[0])
    add_family_columns(rows, settings.reference, {cfg.name: cfg.n_robots for cfg in cfgs.values()})
    if settings.add and settings.out is not None:  # the notes on kept methods that could not run a scenario
        old = adding.kept_skipped(settings.out, rows)
        skipped = {s: {**old.get(s, {}), **skipped[s]} for s in names}
    text = render_family_table(rows, names, settings.sim_hours, settings.seeds, settings.reference, skipped)
    if settings.out is not None:
        write_family(settings.out, label, names, rows, skipped, text, settings)
    return Comparison(text, rows)


def _family_member(methods: list[str], scenario: str, folder: str, settings: EvalSettings, executor: Executor,
                   log: Callable[[str], None]) -> list[dict]:
    """The pooled rows of one scenario of a family: read back from ``out/<folder>`` or run there."""
    sub = settings.out / folder if settings.out is not None else None
    done = None
    if settings.resume and sub is not None:
        done = adding.finished(sub, methods, settings.load(scenario).name, settings) if settings.add \
            else finished_scenario(sub, methods, settings)
    if done is not None:
        log(f"== {scenario}: reusing the finished comparison in {sub}")
        return done
    log(f"== {scenario}: {', '.join(methods)}")
    mine = replace(settings, out=sub, with_paper=settings.with_paper and scenario == "paper-test")
    return compare_scenario(methods, scenario, mine, executor, log)[1].rows


# what a comparison writes into its --out (a scenario's files, a family's files, the runs/ records);
# ``fig6_collisions_<method>.png`` per method, and a family's scenario folders, besides
COMPARISON_OUTPUTS = ("table.md", "summary.json", "report.html", "fig5_metrics.png", "timeouts.png",
                      "fig7_collision_map.png", "family.md", "family.json", "family_metrics.png", "family_timeouts.png",
                      "runs")


def check_methods(methods: Sequence[str], target: str | Sequence[str], settings: EvalSettings) -> None:
    """Refuse, before anything is removed or run, a scenario or a method (``--policy`` name or file)
    that :func:`compare` would refuse; a method that only cannot run some scenarios of a family passes."""
    if not methods:
        raise ValueError("give at least one method")
    if isinstance(target, str) and not is_family(target):
        scen = settings.load(target)
        for spec in methods:
            make_policy(str(spec), scen, seed=0, device=settings.device, baselines=settings.baselines)
        return
    names = family_scenarios(target) if isinstance(target, str) else scenario_list(list(target))
    for s in names:
        cfg = settings.load(s)
        for spec in methods:
            method_fits(str(spec), cfg, settings)


def is_comparison_folder(folder: Path) -> bool:
    """Whether ``folder`` holds a comparison's files (its ``summary.json`` or ``runs/``)."""
    return (folder / "summary.json").is_file() or (folder / "runs").is_dir()


def clear_comparison(out: Path) -> list[str]:
    """Remove what an earlier comparison wrote into ``out`` (``compare --overwrite``): the files of
    :data:`COMPARISON_OUTPUTS`, every ``fig6_collisions_*.png`` and, in each subfolder that holds a
    scenario's comparison (a family's), the same, and the subfolder once empty. Other files (a
    user's own) are kept. Returns the names removed, sorted."""
    removed: list[str] = []
    if not out.is_dir():
        return removed
    for p in sorted(out.iterdir()):
        if p.is_dir() and not p.is_symlink() and p.name != "runs" and is_comparison_folder(p):
            removed.extend(f"{p.name}/{n}" for n in clear_comparison(p))
            if not any(p.iterdir()):
                p.rmdir()
                removed.append(p.name)
        elif p.name in COMPARISON_OUTPUTS or (p.name.startswith("fig6_collisions_") and p.suffix == ".png"):
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
            removed.append(p.name)
    return sorted(removed)
