"""Evaluations that ``mrtanav eval`` already wrote: read back from their folders and tabulated
(``mrtanav compare RUN_DIR ...``)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from mrtanav.eval import plots
from mrtanav.eval.log import read_episode_csv
from mrtanav.eval.metrics import METRICS
from mrtanav.eval.report import write_comparison_report
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.tables import markdown_table
from mrtanav.utils.files import write_text


def load_results(run_dir: str | Path) -> dict:
    """``run_dir/results.json`` (an undefined metric, written as null, read as NaN)."""
    path = Path(run_dir) / "results.json"
    if not path.is_file():
        raise ValueError(f"{run_dir}: no results.json (run `mrtanav eval ... --out {run_dir}` first)")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, OSError) as err:
        raise ValueError(f"{run_dir}: results.json cannot be read ({err})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{run_dir}: results.json does not hold an evaluation's results")
    for m in METRICS:
        if data.get(m) is None:
            data[m] = float("nan")
    return data


def compare_folders(run_dirs: Sequence[str | Path], settings: EvalSettings) -> tuple[str, list[dict]]:
    """Table 3 layout (markdown) of the evaluations in ``run_dirs`` and their rows; writes Fig. 5,
    the time-out figure, Fig. 7, ``table.md`` and ``report.html`` into ``settings.out`` when set."""
    results = [load_results(d) for d in run_dirs]
    table = markdown_table(results, with_paper=settings.with_paper)
    if settings.out is not None:
        out = settings.out
        out.mkdir(parents=True, exist_ok=True)
        logs = {r["method"]: read_episode_csv(Path(d) / "episodes.csv") for r, d in zip(results, run_dirs)}
        figures = {"Fig. 5: metrics": plots.fig5_metric_bars(results, out / "fig5_metrics.png"),
                   "Time-outs: episodes that timed out": plots.fig_timeouts(results, out / "timeouts.png"),
                   "Fig. 7: collision locations": plots.fig7_collision_map(logs, out / "fig7_collision_map.png")}
        write_text(out / "table.md", table + "\n")
        write_comparison_report(out / "report.html", f"{len(results)} evaluations", table, figures,
                                {"table.md": "table.md"})
    return table, results
