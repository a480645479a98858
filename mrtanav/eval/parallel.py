"""The evaluations of a comparison in worker processes (``mrtanav compare --jobs J``).

A comparison is many independent (scenario, method, seed) evaluations, each a seeded run of the
test protocol. With ``jobs`` > 1 they run first, in ``jobs`` worker processes (``spawn``; each with
the parent's torch thread count), and each writes its result and episode log into
``<out>/runs/`` exactly as a sequential comparison does. The comparison then reads them all back,
as ``--resume`` does, and pools, tabulates and draws as usual: the numbers are those of a
sequential run at the same thread count (``tests/eval/test_parallel.py`` checks it). A stopped
parallel run keeps every evaluation it finished, for ``--resume``. A family (several scenarios)
runs its scenarios one after another, each in ``jobs`` processes, so that every finished
scenario's table is written before the next starts.

On a 2-core machine two jobs at one thread each use both cores; one comparison process uses
one (``docs/threads.md``: one thread is fastest per process).
"""

from __future__ import annotations

import multiprocessing as mp
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import torch

from mrtanav.env.config import load_scenario
from mrtanav.eval.comparison import _finished_run, done_line, evaluate_one
from mrtanav.policies.registry import BaselineConfig
from mrtanav.utils.progress import phase


@dataclass(frozen=True)
class EvalTask:
    """One evaluation: ``spec`` on ``scenario`` (a bundled name or a YAML path) with ``seed``,
    written into ``out`` (that scenario's comparison folder)."""

    spec: str
    scenario: str
    seed: int
    sim_hours: float
    num_envs: int
    device: str
    out: str
    baselines: BaselineConfig | None = None


def _init_worker(threads: int) -> None:
    torch.set_num_threads(threads)


def _run_task(task: EvalTask) -> tuple[EvalTask, dict, float]:
    t0 = time.perf_counter()
    r, _ = evaluate_one(task.spec, load_scenario(task.scenario), task.seed, task.sim_hours, task.num_envs,
                        task.device, task.baselines, Path(task.out), progress=False)
    return task, r, time.perf_counter() - t0


def plan_tasks(plan: dict[str, list[str]], seeds: tuple[int, ...], sim_hours: float, num_envs: int,
               device: str | torch.device, baselines: BaselineConfig | None, out_of: Callable[[str], Path],
               resume: bool) -> list[EvalTask]:
    """The evaluations of ``plan`` (scenario -> methods) still to run (with ``resume``, those a
    stopped run finished are left out), largest teams first so that the longest runs start first."""
    cfgs = {scen: load_scenario(scen) for scen in plan}
    tasks = [EvalTask(spec, scen, seed, sim_hours, num_envs, str(device), str(out_of(scen)), baselines)
             for scen, methods in plan.items() for spec in methods for seed in seeds
             if not (resume and _finished_run(out_of(scen), spec, seed, sim_hours, num_envs, cfgs[scen].name))]
    return sorted(tasks, key=lambda t: -cfgs[t.scenario].n_robots)


def run_tasks(tasks: list[EvalTask], jobs: int, log: Callable[[str], None] = print) -> None:
    """Run ``tasks`` in ``jobs`` worker processes; returns once every one has written its files
    (re-raises the first error, or KeyboardInterrupt, after stopping the workers)."""
    if jobs < 1:
        raise ValueError(f"--jobs must be at least 1, got {jobs}")
    if not tasks:
        return
    threads = torch.get_num_threads()
    ctx = mp.get_context("spawn")
    with phase(f"evaluations in {jobs} processes", total=len(tasks), unit="run") as bar:
        pool = ctx.Pool(min(jobs, len(tasks)), initializer=_init_worker, initargs=(threads,))
        try:
            for task, r, wall in pool.imap_unordered(_run_task, tasks):
                bar.update()
                log(f"{Path(task.scenario).stem}: {done_line(r)} ({wall:.0f} s)")
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            pool.join()
