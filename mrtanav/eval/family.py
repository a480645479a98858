"""``mrtanav compare --methods ... --scenario FAMILY``: every method on every team size of a family.

A family is the bundled scenarios named ``<family>-<N>`` (``scale``: scale-2 ... scale-32;
``dense``: dense-3 ... dense-8), or a comma-separated list of scenarios. Each scenario gets the
ordinary comparison (:func:`~mrtanav.eval.comparison.run_comparison`: same seeds, same goals for
every method) in ``out/<scenario>/``; a method that cannot run a scenario (the paper's network
exists for one N) is left out of that scenario and says why. On top, in ``out``:

* ``family.md``: per scenario and method, success, solved, collisions, Category B, timeouts, TAI and
  makespan (95% bootstrap CIs) and the makespan against the reference method on the same
  scenario (default ``hungarian-orca``);
* ``family_metrics.png``: each metric against N, one line per method, CI whiskers;
* ``family.json``: the pooled rows of every scenario.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import numpy as np
import torch

from mrtanav.env.config import load_scenario
from mrtanav.eval import plots
from mrtanav.eval.comparison import run_comparison
from mrtanav.eval.run import tai_warning
from mrtanav.policies.registry import BaselineConfig, make_policy
from mrtanav.utils.files import write_json, write_text

REFERENCE = "hungarian-orca"
COLUMNS = (("success_rate", "success", 100.0, "%"), ("solved_rate", "solved", 100.0, "%"),
           ("collision_pct", "collisions", 1.0, "%"),
           ("category_b_pct", "Cat. B", 1.0, "%"), ("timeout_pct", "timeouts", 1.0, "%"), ("tai", "TAI", 1.0, ""),
           ("makespan_s", "makespan", 1.0, " s"))


def family_scenarios(family: str) -> list[str]:
    """The scenarios of ``family``: bundled ``<family>-<N>`` sorted by N, or a comma-separated list."""
    if "," in family:
        names = [s.strip() for s in family.split(",") if s.strip()]
        if not names:
            raise ValueError(f"{family!r}: an empty list of scenarios")
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"{family!r} names {', '.join(twice)} more than once (each scenario runs once)")
        for name in names:
            load_scenario(name)  # refuse unknown names before anything runs
        return names
    pat = re.compile(rf"{re.escape(family)}-(\d+)\.yaml")
    found = sorted((int(m.group(1)), m.group(0)[:-5]) for p in resources.files("mrtanav.scenarios").iterdir()
                   if (m := pat.fullmatch(p.name)))
    if not found:
        raise ValueError(f"{family!r} is neither a scenario family (bundled <family>-<N>: scale, dense) nor a "
                         "comma-separated list of scenarios")
    return [name for _, name in found]


def is_family(name: str) -> bool:
    try:
        family_scenarios(name)
    except ValueError:
        return False
    return "," in name or not (resources.files("mrtanav.scenarios") / f"{name}.yaml").is_file()


def _fits(spec: str, scenario: str, device: str | torch.device, baselines: BaselineConfig | None) -> str | None:
    """None if ``spec`` can run ``scenario``, else the reason."""
    try:
        make_policy(spec, load_scenario(scenario), seed=0, device=device, baselines=baselines)
    except ValueError as err:
        if "different setting" in str(err):
            return str(err).split(": ", 1)[-1]
        raise
    return None


def run_family(methods: list[str], family: str, sim_hours: float = 2.0, seeds: tuple[int, ...] = (0, 1, 2),
               out: str | Path | None = None, num_envs: int = 32, device: str | torch.device = "cpu",
               log: Callable[[str], None] = print, baselines: BaselineConfig | None = None,
               reference: str = REFERENCE, resume: bool = False, jobs: int = 1) -> str:
    """Compare ``methods`` on every scenario of ``family``; returns the markdown of ``family.md``.

    With ``resume``, a scenario whose folder in ``out`` already holds a finished comparison of the
    same methods, seeds, hours and envs (its ``summary.json``) is read back instead of run again,
    so a long family run that was stopped continues with the scenarios it had not finished; in the
    scenario that was running, every (method, seed) evaluation it had finished is read back too.
    With ``jobs`` > 1 each scenario's evaluations run in that many processes
    (:mod:`mrtanav.eval.parallel`), one scenario after another, so that each finished scenario's
    table and ``summary.json`` are written before the next one starts (a long family run keeps
    every finished scenario even if its ``runs/`` folders are lost)."""
    scenarios = family_scenarios(family)
    plan = {s: [m for m in methods if _fits(m, s, device, baselines) is None] for s in scenarios}
    skipped = {s: {m: _fits(m, s, device, baselines) for m in methods if m not in plan[s]} for s in scenarios}
    out_dir = Path(out) if out is not None else None
    rows: list[dict] = []
    if jobs > 1 and out_dir is None:
        raise ValueError("--jobs needs --out: each process writes its evaluations there")
    for scen in scenarios:
        if not plan[scen]:
            continue
        sub = out_dir / scen if out_dir is not None else None
        done = _finished(sub, plan[scen], seeds, sim_hours, num_envs) if resume and sub is not None else None
        if done is not None:
            log(f"== {scen}: reusing the finished comparison in {sub}")
            rows.extend(done)
            continue
        log(f"== {scen}: {', '.join(plan[scen])}")
        run_comparison(plan[scen], scen, sim_hours, seeds, sub, num_envs=num_envs, device=device,
                       with_paper=scen == "paper-test", log=log, baselines=baselines, rows_out=rows, resume=resume,
                       jobs=jobs)
    for r in rows:
        r["N"] = load_scenario(r["scenario"]).n_robots
        ref = next((x for x in rows if x["scenario"] == r["scenario"] and x["method"] == reference), None)
        r[f"makespan_vs_{reference}"] = (r["makespan_s"] / ref["makespan_s"]) if ref and ref["makespan_s"] > 0 \
            else float("nan")
    text = family_table(rows, scenarios, sim_hours, seeds, reference, skipped)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        plots.family_metric_lines(rows, out_dir / "family_metrics.png", [(k, h, s) for k, h, s, _ in COLUMNS])
        write_json(out_dir / "family.json", {"family": family, "scenarios": scenarios, "sim_hours_per_seed": sim_hours,
                                             "seeds": list(seeds), "num_envs": num_envs, "reference": reference,
                                             "skipped": skipped, "rows": rows})
        write_text(out_dir / "family.md", text)
    return text


def _finished(sub: Path, methods: list[str], seeds: tuple[int, ...], sim_hours: float, num_envs: int
              ) -> list[dict] | None:
    """The pooled rows of a finished comparison in ``sub`` with exactly these settings, else None."""
    path = sub / "summary.json"
    try:
        s = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(s, dict) or s.get("seeds") != list(seeds) or s.get("sim_hours_per_seed") != sim_hours \
            or s.get("num_envs") != num_envs:
        return None
    rows = s.get("methods")
    if not isinstance(rows, list) or [r.get("method") for r in rows if isinstance(r, dict)] != list(methods):
        return None
    return rows


def _cell(r: dict, key: str, scale: float, unit: str) -> str:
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


def family_table(rows: list[dict], scenarios: list[str], sim_hours: float, seeds: tuple[int, ...], reference: str,
                 skipped: dict[str, dict[str, str | None]]) -> str:
    head = ["scenario", "N", "method", "episodes", *(h for _, h, _, _ in COLUMNS), f"makespan / {reference}"]
    lines = [f"## {len(scenarios)} scenarios: {sim_hours:g} simulated h x {len(seeds)} seeds "
             f"({', '.join(map(str, seeds))}) per method and scenario", "",
             "95% bootstrap CIs over the pooled episodes in brackets. TAI (Eq. 14) counts only Category B: "
             "read it with the success rate next to it.", "",
             "| " + " | ".join(head) + " |", "|" + "|".join("---" if i < 3 else "---:" for i in range(len(head))) + "|"]
    for scen in scenarios:
        for r in (x for x in rows if x["scenario"] == scen):
            ratio = r.get(f"makespan_vs_{reference}", float("nan"))
            cells = [scen, str(r["N"]), f"`{r['method']}`", str(r["episodes"]),
                     *(_cell(r, k, s, u) for k, _, s, u in COLUMNS), "-" if not np.isfinite(ratio) else f"{ratio:.2f}x"]
            lines.append("| " + " | ".join(cells) + " |")
    notes = [f"* `{m}` not run on {s}: {why}" for s, d in skipped.items() for m, why in d.items()]
    return "\n".join(lines + ([""] + notes if notes else [])) + "\n"
