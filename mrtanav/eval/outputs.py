"""The files of a comparison: one scenario's (``table.md``, ``summary.json``, Figures 5-7) and a
family's (``family.md``, ``family.json``, ``family_metrics.png``); and a finished scenario's
``summary.json`` read back (what ``--resume`` reuses of a family run).
"""

from __future__ import annotations

import json
from pathlib import Path

from mrtanav.env.episode import COLLISION
from mrtanav.eval import plots
from mrtanav.eval.aggregate import ScenarioTable
from mrtanav.eval.families import COLUMNS
from mrtanav.eval.metrics import METRICS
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
    """Figures 5-7, ``summary.json`` and ``table.md`` (holding ``text``, the markdown table) in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    pooled, logs = table.rows, table.logs
    crashed = {spec: lg for spec, lg in logs.items() if bool((lg.outcome == COLLISION).any())}
    with phase("comparison figures", total=len(crashed) + 2, unit="fig", quiet=settings.bar_quiet) as bar:
        plots.fig5_metric_bars(pooled, out / "fig5_metrics.png")
        bar.update()
        for spec, lg in crashed.items():  # no blank charts: methods without collisions are named below
            plots.fig6_collision_trajectories(lg, out / f"fig6_collisions_{safe_name(spec)}.png")
            bar.update()
        if crashed:
            plots.fig7_collision_map(crashed, out / "fig7_collision_map.png")
        bar.update()
    clean = [spec for spec in logs if spec not in crashed]
    name = table.scenario.name
    write_json(out / "summary.json", {"scenario": name, "sim_hours_per_seed": settings.sim_hours,
                                      "seeds": list(settings.seeds), "num_envs": settings.num_envs,
                                      "methods": pooled, "per_seed": table.per_seed, "metrics": list(METRICS)})
    write_text(out / "table.md", table_page(name, settings.sim_hours, settings.seeds, pooled, text, clean))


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
    """``family_metrics.png``, ``family.json`` and ``family.md`` (holding ``text``) in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    plots.family_metric_lines(rows, out / "family_metrics.png", [(k, h, s) for k, h, s, _ in COLUMNS])
    write_json(out / "family.json", {"family": family, "scenarios": scenarios,
                                     "sim_hours_per_seed": settings.sim_hours, "seeds": list(settings.seeds),
                                     "num_envs": settings.num_envs, "reference": settings.reference,
                                     "skipped": skipped, "rows": rows})
    write_text(out / "family.md", text)
