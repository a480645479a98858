"""Scenario families (``scale``: scale-2 ... scale-32; ``dense``; or a comma-separated list) and
the family table (``family.md``): per scenario and method, success, solved, collisions, Category B,
timeouts, TAI and makespan with 95% bootstrap CIs, and the makespan against a reference method.
"""

from __future__ import annotations

import re
from importlib import resources

import numpy as np

from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.eval.settings import EvalSettings
from mrtanav.eval.tables import tai_warning
from mrtanav.policies.registry import make_policy
from mrtanav.utils.markdown import table

COLUMNS = (("success_rate", "success", 100.0, "%"), ("solved_rate", "solved", 100.0, "%"),
           ("collision_pct", "collisions", 1.0, "%"),
           ("category_b_pct", "Cat. B", 1.0, "%"), ("timeout_pct", "timeouts", 1.0, "%"), ("tai", "TAI", 1.0, ""),
           ("makespan_s", "makespan", 1.0, " s"))



def family_scenarios(family: str) -> list[str]:
    """The scenarios of ``family``: bundled ``<family>-<N>`` sorted by N, or a comma-separated list."""
    if "," in family:
        return scenario_list([s.strip() for s in family.split(",") if s.strip()], family)
    pat = re.compile(rf"{re.escape(family)}-(\d+)\.yaml")
    found = sorted((int(m.group(1)), m.group(0)[:-5]) for p in resources.files("mrtanav.scenarios").iterdir()
                   if (m := pat.fullmatch(p.name)))
    if not found:
        raise ValueError(f"{family!r} is neither a scenario family (bundled <family>-<N>: scale, dense) nor a "
                         "comma-separated list of scenarios")
    return [name for _, name in found]


def scenario_list(names: list[str], label: str | None = None) -> list[str]:
    """``names`` checked: not empty, no name twice, every one a scenario (``label`` names the list)."""
    label = ",".join(names) if label is None else label
    if not names:
        raise ValueError(f"{label!r}: an empty list of scenarios")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"{label!r} names {', '.join(twice)} more than once (each scenario runs once)")
    for name in names:
        load_scenario(name)  # refuse unknown names before anything runs
    return list(names)


def is_family(name: str) -> bool:
    """Whether ``name`` is a family or a list of scenarios (not one bundled scenario or a YAML file)."""
    try:
        family_scenarios(name)
    except ValueError:
        return False
    return "," in name or not (resources.files("mrtanav.scenarios") / f"{name}.yaml").is_file()


def method_fits(spec: str, scenario: ScenarioConfig, settings: EvalSettings) -> str | None:
    """None if ``spec`` can run ``scenario``, else the reason (the paper's network exists for one N)."""
    try:
        make_policy(spec, scenario, seed=0, device=settings.device, baselines=settings.baselines)
    except ValueError as err:
        if "different setting" in str(err):
            return str(err).split(": ", 1)[-1]
        raise
    return None


def table_cell(r: dict, key: str, scale: float, unit: str) -> str:
    """One cell of a family table: the value with its CI, a TAI warning, or why it is missing."""
    v = r.get(key)
    v = np.nan if v is None else float(v)
    if not np.isfinite(v):
        return r.get(f"{key}_na") or "-"  # why it is missing, e.g. "n/a: episodes not kept"
    ci = r.get(f"{key}_ci95")
    digits = 3 if key == "tai" else (1 if scale == 100.0 or key == "makespan_s" else 2)
    txt = f"{v * scale:.{digits}f}{unit}"
    if ci and all(c is not None and np.isfinite(c) for c in ci):
        txt += f" [{ci[0] * scale:.{digits}f}, {ci[1] * scale:.{digits}f}]"
    why = tai_warning(r) if key == "tai" else None
    if why:
        txt += f" ({why}: misleads)"
    return txt


def render_family_table(rows: list[dict], scenarios: list[str], sim_hours: float, seeds: tuple[int, ...],
                        reference: str, skipped: dict[str, dict[str, str | None]],
                        columns: tuple[tuple[str, str, float, str], ...] = COLUMNS) -> str:
    """``family.md``: per scenario and method, the ``columns`` with CIs and the makespan ratio."""
    head = ["scenario", "N", "method", "episodes", *(h for _, h, _, _ in columns), f"makespan / {reference}"]
    lines = [f"## {len(scenarios)} scenarios: {sim_hours:g} simulated h x {len(seeds)} seeds "
             f"({', '.join(map(str, seeds))}) per method and scenario", "",
             "95% bootstrap CIs over the pooled episodes in brackets. TAI (Eq. 14) counts only Category B: "
             "read it with the success rate next to it.", ""]
    body = []
    for scen in scenarios:
        for r in (x for x in rows if x["scenario"] == scen):
            ratio = r.get(f"makespan_vs_{reference}", float("nan"))
            body.append([scen, str(r["N"]), f"`{r['method']}`", str(r["episodes"]),
                         *(table_cell(r, k, s, u) for k, _, s, u in columns),
                         "-" if not np.isfinite(ratio) else f"{ratio:.2f}x"])
    lines += table(head, "lll" + "r" * (len(head) - 3), body)
    notes = [f"* `{m}` not run on {s}: {why}" for s, d in skipped.items() for m, why in d.items()]
    return "\n".join(lines + ([""] + notes if notes else [])) + "\n"
