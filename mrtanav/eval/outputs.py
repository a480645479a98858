"""The files of a comparison: one scenario's (``table.md``, ``summary.json``, ``report.html``,
Figures 5-7 and ``timeouts.png``) and a family's (``family.md``, ``family.json``, ``report.html``,
``family_metrics.png``, ``family_timeouts.png``); and a finished scenario's
``summary.json`` read back (what ``--resume`` reuses of a family run).
"""

from __future__ import annotations

import json
from pathlib import Path

from mrtanav.env.episode import COLLISION
from mrtanav.eval import plots
from mrtanav.eval.aggregate import ScenarioTable
from mrtanav.eval.evaluated import scenario_folders
from mrtanav.eval.families import COLUMNS
from mrtanav.eval.metrics import METRICS
from mrtanav.eval.report import write_comparison_report
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.single import safe_name
from mrtanav.utils.files import write_json, write_text
from mrtanav.utils.progress import phase


def table_header(scenario: str, hours: float, seeds: tuple[int, ...]) -> str:
    """The lines above a scenario's table: the budget, the seeds and how to read the CIs."""
    return (f"## {scenario}: {hours:g} simulated h x {len(seeds)} seeds ({', '.join(map(str, seeds))}) per method, "
            f"pooled ({hours * len(seeds):g} h)\n\n"
            "95% bootstrap CIs (resampling goal sequences) in brackets; `episodes` is the pooled count. "
            "Navigation-only methods see one pre-assigned goal, so their TAI is 0 by Eq. 14; compare their "
            "Category B rate and makespan instead.\n\n")


def table_page(scenario: str, sim_hours: float, seeds: tuple[int, ...] | list[int], pooled: list[dict], table: str,
               clean: list[str]) -> str:
    """``table.md``: the header, the table, the methods and the methods without collisions (``clean``)."""
    methods_md = "\n".join(f"* `{r['method']}`: {r['description']}" for r in pooled)
    none = (f"\n\nFigs. 6-7: none for {', '.join(f'`{m}`' for m in clean)} (no episode ended in a collision)."
            if clean else "")
    return table_header(scenario, sim_hours, tuple(seeds)) + table + "\n\nMethods:\n\n" + methods_md + none + "\n"


def write_scenario(out: Path, table: ScenarioTable, text: str, settings: EvalSettings) -> None:
    """Figures 5-7 and the time-out figure, ``summary.json``, ``table.md`` (holding ``text``, the
    markdown table) and ``report.html`` (the table and the figures) in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    pooled, logs = table.rows, table.logs
    crashed = {spec: lg for spec, lg in logs.items() if bool((lg.outcome == COLLISION).any())}
    figures: dict[str, Path] = {}
    with phase("comparison figures", total=len(crashed) + 3, unit="fig", quiet=settings.bar_quiet) as bar:
        figures["Fig. 5: metrics"] = plots.fig5_metric_bars(pooled, out / "fig5_metrics.png")
        bar.update()
        figures["Time-outs: episodes that timed out"] = plots.fig_timeouts(pooled, out / "timeouts.png")
        bar.update()
        for spec, lg in crashed.items():  # no blank charts: methods without collisions are named below
            figures[f"Fig. 6: {spec}, episodes ending in collisions"] = plots.fig6_collision_trajectories(
                lg, out / f"fig6_collisions_{safe_name(spec)}.png")
            bar.update()
        if crashed:
            partial = any(r["method"] not in logs for r in pooled)  # rows kept without their logs (compare --add)
            title = "Fig. 7: collision locations" + (f" of {', '.join(crashed)} (the rows kept from the earlier "
                                                     "comparison have no episode logs here)" if partial else "")
            figures[title] = plots.fig7_collision_map(crashed, out / "fig7_collision_map.png")
        bar.update()
    clean = [spec for spec in logs if spec not in crashed]  # and the rows kept without logs (compare --add)
    clean += [r["method"] for r in pooled if r["method"] not in logs and r.get("collision_pct") == 0]
    name = table.scenario.name
    write_json(out / "summary.json", {"scenario": name, "sim_hours_per_seed": settings.sim_hours,
                                      "seeds": list(settings.seeds), "num_envs": settings.num_envs,
                                      "methods": pooled, "per_seed": table.per_seed, "metrics": list(METRICS)})
    page = table_page(name, settings.sim_hours, settings.seeds, pooled, text, clean)
    write_text(out / "table.md", page)
    write_comparison_report(out / "report.html", f"{len(pooled)} methods on {name}", page, figures,
                            {"table.md": "table.md", "summary.json": "summary.json", "runs/": "runs"})


def finished_scenario(sub: Path, methods: list[str], settings: EvalSettings) -> list[dict] | None:
    """The pooled rows of a finished comparison in ``sub`` (its ``summary.json``) of exactly these
    methods, seeds, hours and envs, else None."""
    path = sub / "summary.json"
    try:
        s = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(s, dict) or s.get("seeds") != list(settings.seeds) \
            or s.get("sim_hours_per_seed") != settings.sim_hours or s.get("num_envs") != settings.num_envs:
        return None
    rows = s.get("methods")
    if not isinstance(rows, list) or [r.get("method") for r in rows if isinstance(r, dict)] != list(methods):
        return None
    return rows


def write_family(out: Path, family: str, scenarios: list[str], rows: list[dict],
                 skipped: dict[str, dict[str, str | None]], text: str, settings: EvalSettings) -> None:
    """``family_metrics.png``, ``family_timeouts.png``, ``family.json``, ``family.md`` (holding
    ``text``) and ``report.html`` (the table, the figures, links to each scenario's report) in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    figures = {
        "metrics against the number of robots": plots.family_metric_lines(
            rows, out / "family_metrics.png", [(k, h, s) for k, h, s, _ in COLUMNS]),
        "time-outs against the number of robots": plots.family_metric_lines(
            rows, out / "family_timeouts.png", [("timeout_pct", "time-outs", 1.0)],
            ylabels=["episodes timed out [%]"])}
    write_json(out / "family.json", {"family": family, "scenarios": scenarios,
                                     "sim_hours_per_seed": settings.sim_hours, "seeds": list(settings.seeds),
                                     "num_envs": settings.num_envs, "reference": settings.reference,
                                     "skipped": skipped, "rows": rows})
    write_text(out / "family.md", text)
    links = {"family.md": "family.md", "family.json": "family.json",
             **{f"{s}/report.html": f"{s}/report.html" for s in scenario_folders(scenarios).values()}}
    write_comparison_report(out / "report.html", f"family {family}", text, figures, links)
