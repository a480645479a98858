"""The evaluations of a comparison in worker processes (``mrtanav compare --jobs J``).

A comparison is many independent (scenario, method, seed) evaluations, each a seeded run of the
test protocol. :class:`ProcessExecutor` runs them first, in ``jobs`` worker processes (``spawn``;
each with ``settings.threads`` torch threads, by default the parent's), and each writes its result
and episode log into ``<out>/runs/`` exactly as a sequential comparison does. They are then all
read back, as ``--resume`` does (:class:`~mrtanav.eval.executor.SerialExecutor`), and pooled,
tabulated and drawn as usual: the numbers are those of a sequential run at the same thread count
(``tests/eval/test_parallel.py`` checks it). A stopped parallel run keeps every evaluation it
finished, for ``--resume``. A family (several scenarios) runs its scenarios one after another,
each in ``jobs`` processes, so that every finished scenario's table is written before the next starts.

On a 2-core machine two jobs at one thread each use both cores; one comparison process uses
one (``docs/threads.md``: one thread is fastest per process).
"""

from __future__ import annotations

import multiprocessing as mp
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import torch

from mrtanav.eval.executor import Evaluated, SerialExecutor, load_scenarios
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import EvalTask, done_line, evaluate_one, finished_run
from mrtanav.utils.progress import phase


def _init_worker(threads: int) -> None:
    torch.set_num_threads(threads)


def _run_task(job: tuple[EvalTask, EvalSettings]) -> tuple[EvalTask, dict, float]:
    task, settings = job
    t0 = time.perf_counter()
    r, _ = evaluate_one(task.spec, settings.load(task.scenario), task.seed, settings, progress=False)
    return task, r, time.perf_counter() - t0


class ProcessExecutor:
    """The evaluations in ``jobs`` worker processes, each writing into ``settings.out``; then read back."""

    needs_out = True

    def __init__(self, jobs: int):
        if jobs < 1:
            raise ValueError(f"--jobs must be at least 1, got {jobs}")
        self.jobs = jobs

    def pending(self, tasks: Sequence[EvalTask], settings: EvalSettings) -> list[EvalTask]:
        """The tasks still to run (with ``settings.resume``, those a stopped run finished are left
        out), largest teams first so that the longest runs start first."""
        cfgs = load_scenarios(tasks, settings)
        left = [t for t in tasks
                if not (settings.resume and finished_run(t.spec, cfgs[t.scenario].name, t.seed, settings))]
        return sorted(left, key=lambda t: -cfgs[t.scenario].n_robots)

    def run(self, tasks: Sequence[EvalTask], settings: EvalSettings,
            log: Callable[[str], None] = print) -> list[Evaluated]:
        """Run the pending tasks in the worker processes, then read every task back in order."""
        if settings.out is None:
            raise ValueError("--jobs needs --out: each process writes its evaluations there")
        self.run_ahead(self.pending(tasks, settings), settings, log)
        return SerialExecutor().run(tasks, replace(settings, resume=True), log)  # every one is on disk now

    def run_ahead(self, tasks: Sequence[EvalTask], settings: EvalSettings,
                  log: Callable[[str], None] = print) -> None:
        """Run ``tasks`` in the worker processes; returns once every one has written its files
        (re-raises the first error, or KeyboardInterrupt, after stopping the workers)."""
        if not tasks:
            return
        threads = settings.threads or torch.get_num_threads()
        ctx = mp.get_context("spawn")
        with phase(f"evaluations in {self.jobs} processes", total=len(tasks), unit="run",
                   quiet=settings.bar_quiet) as bar:
            pool = ctx.Pool(min(self.jobs, len(tasks)), initializer=_init_worker, initargs=(threads,))
            try:
                for task, r, wall in pool.imap_unordered(_run_task, [(t, settings) for t in tasks]):
                    bar.update()
                    log(f"{Path(task.scenario).stem}: {done_line(r)} ({wall:.0f} s)")
                pool.close()
            except BaseException:
                pool.terminate()
                raise
            finally:
                pool.join()
