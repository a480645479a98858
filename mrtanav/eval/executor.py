"""How a comparison's evaluations run: the :class:`Executor` interface and the in-process one.

An executor takes the (method, scenario, seed) tasks of a comparison and returns each task's
result row and episode log, in the order given. :class:`SerialExecutor` runs them one after
another in this process (reading back, with ``settings.resume``, those a stopped run finished);
:class:`mrtanav.eval.parallel.ProcessExecutor` runs them in worker processes first. Both give the
same rows, bit for bit (``tests/eval/test_executor.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

from mrtanav.env.config import ScenarioConfig
from mrtanav.eval.log import EpisodeLog
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import EvalTask, evaluate_or_read
from mrtanav.utils.progress import phase

Evaluated = tuple[dict, EpisodeLog]  # an evaluation's result row and its episode log


class Executor(Protocol):
    """Runs evaluations; :meth:`run` returns one (row, log) per task, in the order of ``tasks``;
    ``needs_out``: whether it needs ``settings.out`` (worker processes hand their results over there)."""

    needs_out: bool

    def run(self, tasks: Sequence[EvalTask], settings: EvalSettings,
            log: Callable[[str], None] = print) -> list[Evaluated]:
        """Every task's result row and episode log (written to ``settings.out/runs`` when set)."""
        ...


def load_scenarios(tasks: Sequence[EvalTask], settings: EvalSettings) -> dict[str, ScenarioConfig]:
    """Each scenario of ``tasks``, loaded once (with the settings' overrides)."""
    return {name: settings.load(name) for name in dict.fromkeys(t.scenario for t in tasks)}


class SerialExecutor:
    """Every evaluation in this process, one after another, with a bar over them."""

    needs_out = False

    def run(self, tasks: Sequence[EvalTask], settings: EvalSettings,
            log: Callable[[str], None] = print) -> list[Evaluated]:
        """Every task's row and log, in order (see :func:`mrtanav.eval.single.evaluate_or_read`)."""
        if not tasks:
            return []
        scenarios = load_scenarios(tasks, settings)
        what = next(iter(scenarios.values())).name if len(scenarios) == 1 else f"{len(scenarios)} scenarios"
        out: list[Evaluated] = []
        with phase(f"compare on {what}", total=len(tasks), unit="run", quiet=settings.bar_quiet) as bar:
            say = bar.write if log is print and settings.progress else log  # above the bar
            for task in tasks:
                bar.set_postfix_str(f"{task.spec} seed {task.seed}")
                out.append(evaluate_or_read(task, scenarios[task.scenario], settings, say, settings.progress))
                bar.update()
        return out
