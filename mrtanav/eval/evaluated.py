"""Evaluations that ``mrtanav eval`` already wrote: read back from their folders, validated, and
tabulated (``mrtanav compare RUN_DIR ...``).

A folder is checked whole when read (:func:`read_folder`): ``results.json`` against the schema of
an evaluation's results (:data:`EVAL_REQUIRED`, :data:`EVAL_OPTIONAL`; also the schema of
:class:`mrtanav.results.records.EvalResult`), ``episodes.csv`` complete and of as many episodes and
robots as ``results.json`` says, and ``trajectories.npz``, when present, a whole archive of those
episodes. Anything else is refused in one line naming the folder and the file
(:class:`RecordError`, a ValueError).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mrtanav.eval.log import EpisodeLog, read_episode_csv, read_trajectories
from mrtanav.eval.metrics import METRICS

if TYPE_CHECKING:
    from mrtanav.eval.settings import EvalSettings

NUM, INT, STR, BOOL, LIST, DICT = "number", "integer", "string", "boolean", "list", "object"
TYPE_CHECKS = {NUM: lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
               INT: lambda v: isinstance(v, int) and not isinstance(v, bool), STR: lambda v: isinstance(v, str),
               BOOL: lambda v: isinstance(v, bool), LIST: lambda v: isinstance(v, list),
               DICT: lambda v: isinstance(v, dict)}


class RecordError(ValueError):
    """A results file that does not hold what its record expects."""


@dataclass(frozen=True)
class Kind:
    """A key's type; ``null``: it may also be JSON null."""

    type: str
    null: bool = False


def kinds(**named: str) -> dict[str, Kind]:
    """``{key: Kind}`` from ``key="type"`` (``"type?"``: or null)."""
    return {k: Kind(v.rstrip("?"), v.endswith("?")) for k, v in named.items()}


def metric_keys(per_seed: bool = False) -> dict[str, Kind]:
    """Every metric (a number or null) and its CI (or, ``per_seed``, its per-seed list)."""
    out = {}
    for m in METRICS:
        out[m] = Kind(NUM, True)
        out[f"{m}_per_seed" if per_seed else f"{m}_ci95"] = Kind(LIST, not per_seed)
    return out


def check(data: Any, required: Mapping[str, Kind], optional: Mapping[str, Kind], where: str | Path,
          prefixes: Mapping[str, Kind] | None = None) -> dict[str, Any]:
    """``data`` if it is an object with every ``required`` key, only known keys (``optional`` ones, or
    names starting with a ``prefixes`` key) and values of their kinds; else :class:`RecordError`."""
    if not isinstance(data, dict):
        raise RecordError(f"{where}: expected a JSON object, got {type(data).__name__}")
    prefixes = prefixes or {}
    for k in data:
        if k not in required and k not in optional and not any(k.startswith(p) for p in prefixes):
            raise RecordError(f"{where}: unknown key {k!r}")
    for k in required:
        if k not in data:
            raise RecordError(f"{where}: missing key {k!r}")
    for k, v in data.items():
        kind = required.get(k) or optional.get(k) or next(p for n, p in prefixes.items() if k.startswith(n))
        if not ((v is None and kind.null) or (v is not None and TYPE_CHECKS[kind.type](v))):
            raise RecordError(f"{where}: key {k!r} should be {kind.type}{' or null' if kind.null else ''}, "
                              f"got {type(v).__name__}")
    return data


def read_json(path: str | Path) -> Any:
    """The JSON in ``path``; :class:`RecordError` naming it if missing or unreadable."""
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RecordError(f"{path}: missing") from None
    except (OSError, ValueError) as err:
        raise RecordError(f"{path}: not readable JSON ({err})") from None


EVAL_REQUIRED = {**kinds(method="string", scenario="string", split="object", episodes="integer",
                         sim_seconds="number", n_goals_input="integer", n_goals="integer", n_robots="integer",
                         num_envs="integer", seed="integer", wall_s="number", steps_per_env="integer",
                         v_max="number", interrupted="boolean"), **metric_keys()}
EVAL_OPTIONAL = kinds(sim_hours_budget="number", budget="string", episodes_budget="integer", warnings="list",
                      simulated_s="number", provenance="object",
                      scenario_config="object", description="string", solved_rate_na="string")


FOLDER_NAME_MAX = 64  # characters of a scenario's folder name inside a results folder


def scenario_folders(scenarios: Sequence[str]) -> dict[str, str]:
    """The folder name, inside a results folder (a family comparison's ``--out``, a sweep trial's
    ``final/``), of each scenario: a bundled name as it is, a YAML path (absolute, with ``..``) by its
    file's stem reduced to letters, digits, ``.``, ``_`` and ``-`` and cut to :data:`FOLDER_NAME_MAX`
    characters, so that nothing is written outside that folder; a name already taken gets ``-2``,
    ``-3``, ... (in the order given: the same list, the same folders)."""
    names: dict[str, str] = {}
    for scen in scenarios:
        bundled = re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", scen) and not scen.endswith((".yaml", ".yml"))
        base = scen if bundled else re.sub(r"[^A-Za-z0-9._-]+", "_", Path(scen).stem).strip("._-")
        base = base[:FOLDER_NAME_MAX] or "scenario"
        name, k = base, 2
        while name in names.values():
            name, k = f"{base}-{k}", k + 1
        names[scen] = name
    return names


RUN_RECORD_OPTIONAL = {**EVAL_OPTIONAL, **metric_keys(), **kinds(budget_sim_hours="number?",
                                                                   budget_episodes="integer?")}


def check_run_record(data: Any, where: str | Path) -> dict[str, Any]:
    """``data`` if it is a comparison's ``runs/<method>-seed<k>.json`` record (the results of
    :data:`EVAL_REQUIRED` and the budget it ran with; a metric added since may be absent), else
    :class:`RecordError` naming ``where``."""
    return check(data, {k: v for k, v in EVAL_REQUIRED.items() if k not in metric_keys()}, RUN_RECORD_OPTIONAL,
                 where)


def load_results(run_dir: str | Path) -> dict:
    """``run_dir/results.json``, validated (:data:`EVAL_REQUIRED`); an undefined metric, written as
    null, read as NaN, and a metric added after the evaluation ran (absent) too."""
    path = Path(run_dir) / "results.json"
    if Path(run_dir).exists() and not Path(run_dir).is_dir():
        raise RecordError(f"{run_dir}: not a folder (give folders that `mrtanav eval --out` wrote)")
    if not path.is_file():
        raise RecordError(f"{run_dir}: no results.json (run `mrtanav eval ... --out {run_dir}` first)")
    data = read_json(path)
    if isinstance(data, dict):
        data = {**{k: None for k in metric_keys() if k not in data}, **data}
    check(data, EVAL_REQUIRED, EVAL_OPTIONAL, path)
    for m in METRICS:
        if data[m] is None:
            data[m] = float("nan")
    return data


def read_folder(run_dir: str | Path) -> tuple[dict, EpisodeLog]:
    """An evaluation folder's results (:func:`load_results`) and its episode log (``episodes.csv``
    with the paths of ``trajectories.npz`` when present), checked to belong together; one line
    (ValueError) naming the folder and the file otherwise."""
    results = load_results(run_dir)
    folder = Path(run_dir)
    log = read_episode_csv(folder / "episodes.csv")  # ValueError naming the file (so the folder)
    if log.n_episodes != results["episodes"] or (log.n_episodes and log.n_robots != results["n_robots"]):
        raise RecordError(f"{run_dir}: episodes.csv holds {log.n_episodes} episodes of {log.n_robots} robots, "
                          f"results.json says {results['episodes']} of {results['n_robots']} (a truncated or "
                          "mismatched file)")
    if (folder / "trajectories.npz").exists():
        log.paths, log.terms = read_trajectories(folder / "trajectories.npz", log.n_episodes, log.n_robots)
    return results, log


def compare_folders(run_dirs: Sequence[str | Path], settings: EvalSettings) -> tuple[str, list[dict]]:
    """Table 3 layout (markdown) of the evaluations in ``run_dirs`` (each read whole, :func:`read_folder`)
    and their rows; writes Fig. 5, the time-out figure, Fig. 7, ``table.md`` and ``report.html``
    into ``settings.out`` when set."""
    from mrtanav.eval import plots  # matplotlib: imported where it is used
    from mrtanav.eval.report import write_comparison_report
    from mrtanav.eval.tables import markdown_table
    from mrtanav.utils.files import write_text

    read = [read_folder(d) for d in run_dirs]  # every folder checked before anything is written
    results = [r for r, _ in read]
    table = markdown_table(results, with_paper=settings.with_paper)
    if settings.out is not None:
        out = settings.out
        out.mkdir(parents=True, exist_ok=True)
        logs = {r["method"]: lg for r, lg in read}
        figures = {"Fig. 5: metrics": plots.fig5_metric_bars(results, out / "fig5_metrics.png"),
                   "Time-outs: episodes that timed out": plots.fig_timeouts(results, out / "timeouts.png"),
                   "Fig. 7: collision locations": plots.fig7_collision_map(logs, out / "fig7_collision_map.png")}
        write_text(out / "table.md", table + "\n")
        write_comparison_report(out / "report.html", f"{len(results)} evaluations", table, figures,
                                {"table.md": "table.md"})
    return table, results
