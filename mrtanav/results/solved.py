"""Add ``solved_rate`` (docs/metrics.md) to every committed result, from the episodes kept
(``tools/solved_rerender.py``). Nothing is evaluated again:

* ``docs/results/eval-*/results.json``: ``solved_rate`` and its CI are computed from the folder's
  ``episodes.csv`` with the evaluation's own settings (seed, 2,000 resamples, v_max, N_i, the goal
  radius of its ``world.json``). The count metrics computed from the same file must equal those stored
  (same log, same bootstrap draws), or it stops. ``docs/results/summary.json`` (means over seeds, as
  :mod:`mrtanav.results.shipped_eval` writes them) and ``docs/results/table.md`` follow from them.
* the comparisons (``comparison``, ``scale``, ``worlds``): their ``summary.json`` keeps pooled rows
  only (the ``runs/`` folders with the episode logs are not committed), so ``solved_rate`` is null
  with ``solved_rate_na`` = "n/a: episodes not kept", and ``table.md`` / ``family.md`` are
  re-rendered from ``summary.json`` / ``family.json``. Rendered without the new column, each must
  equal the committed file, or it stops.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from mrtanav.eval import family, metrics
from mrtanav.eval.comparison import table_page
from mrtanav.eval.log import read_episode_csv
from mrtanav.eval.run import markdown_table
from mrtanav.results.markdown import NA
from mrtanav.results.paths import RESULTS, ROOT
from mrtanav.results.shipped_eval import KEYS, SETTINGS, aggregate, tables_md
from mrtanav.utils.files import json_safe, write_json, write_text

KEY = "solved_rate"
CHECKED = ("success_rate", "collision_pct", "category_a_pct", "category_b_pct", "category_c_pct",
           "timeout_pct", "tai")  # counts: exact from episodes.csv (its path lengths and durations are rounded)
NOT_OURS = ("expert", "shield")  # other work's folders


def insert_after(d: dict, after: str, items: dict) -> dict:
    """``d`` with ``items`` placed right after key ``after`` (replacing any earlier value)."""
    out = {}
    for k, v in d.items():
        if k in items:
            continue
        out[k] = v
        if k == after:
            out.update(items)
    if after not in d:
        out.update(items)
    return out


def _same(a: object, b: object) -> bool:
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if a is None or b is None:
        return a is None and b is None or all(x is None or (isinstance(x, float) and math.isnan(x)) for x in (a, b))
    return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)


def eval_result(folder: Path) -> dict:
    """results.json of ``folder`` with ``solved_rate`` computed from its episodes.csv."""
    r = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    log = read_episode_csv(folder / "episodes.csv")
    radius = r.get("scenario_config", {}).get("task", {}).get("goal_radius", log.world.get("goal_radius", 0.2))
    m = metrics.compute_metrics(log, r["v_max"], r["n_goals_input"], seed=r["seed"], goal_radius=radius)
    for k in CHECKED:
        for key in (k, f"{k}_ci95"):
            if key in r and not _same(r[key], m[key]):
                raise SystemExit(f"{folder}: {key} from episodes.csv is {m[key]}, results.json says {r[key]}")
    if not math.isclose(m["episodes_per_2h"], r["episodes_per_2h"], rel_tol=1e-6):  # durations kept to 0.1 s
        raise SystemExit(f"{folder}: episodes_per_2h {m['episodes_per_2h']} from episodes.csv, {r['episodes_per_2h']}")
    return insert_after(r, "success_rate_ci95", {KEY: m[KEY], f"{KEY}_ci95": m[f"{KEY}_ci95"]})


def not_kept(row: dict) -> dict:
    """A pooled or per-seed row whose episodes were not kept: solved is null, with the reason."""
    if row.get(KEY) is not None:
        return row
    return insert_after(row, "success_rate_ci95", {KEY: None, f"{KEY}_ci95": None, f"{KEY}_na": NA})


@contextmanager
def without_solved() -> Iterator[None]:
    """Render as before solved_rate existed (the check that nothing else changed)."""
    saved, cols = dict(metrics.METRICS), family.COLUMNS
    try:
        del metrics.METRICS[KEY]
        family.COLUMNS = tuple(c for c in cols if c[0] != KEY)
        yield
    finally:
        metrics.METRICS.clear()
        metrics.METRICS.update(saved)
        family.COLUMNS = cols


def _checked(path: Path, render: Callable[[], str]) -> str:
    """``render()`` now, after checking that it is the committed ``path``, or that without the new
    column it is (a file written before solved_rate existed)."""
    new, committed = render(), path.read_text(encoding="utf-8")
    if new == committed:
        return new
    with without_solved():
        old = render()
    if old != committed:
        raise SystemExit(f"{path}: re-rendered from its JSON it differs beyond the solved column; not rewritten")
    return new


def comparison_page(folder: Path, s: dict) -> str:
    old = (folder / "table.md").read_text(encoding="utf-8")
    pooled = s["methods"]
    # the methods without a collision, as the committed page names them (older pages name none)
    line = next((x for x in old.splitlines() if x.startswith("Figs. 6-7: none for ")), "")
    clean = re.findall(r"`([^`]+)`", line.split(" (no episode")[0])
    return table_page(s["scenario"], s["sim_hours_per_seed"], s["seeds"], pooled,
                      markdown_table(pooled, with_paper="| paper: ours" in old), clean)


def comparison_folders() -> list[Path]:
    return sorted(p.parent for p in RESULTS.rglob("summary.json")
                  if p.parent != RESULTS and p.relative_to(RESULTS).parts[0] not in NOT_OURS)


def plan() -> dict[Path, str]:
    """Every file to write -> its new text."""
    out: dict[Path, str] = {}
    evals: dict[str, list[dict]] = {}
    summary = json.loads((RESULTS / "summary.json").read_text(encoding="utf-8"))
    for key, scen in SETTINGS.items():
        runs = []
        for seed in summary[key]["seeds"]:
            folder = RESULTS / f"eval-{scen}-seed{seed}"
            runs.append(eval_result(folder))
            out[folder / "results.json"] = _json(runs[-1])
        agg = aggregate(runs)
        for k in KEYS:
            if k != KEY and not _same(agg[k], summary[key][k]):
                raise SystemExit(f"summary.json {key}.{k}: {summary[key][k]} stored, {agg[k]} from results.json")
        summary[key] = insert_after(summary[key], "success_rate_per_seed",
                                    {KEY: agg[KEY], f"{KEY}_per_seed": agg[f"{KEY}_per_seed"]})
        evals[scen] = runs
    out[RESULTS / "summary.json"] = _json(summary)
    out[RESULTS / "table.md"] = _checked(RESULTS / "table.md", lambda: tables_md(evals, summary))
    for folder in comparison_folders():
        path = folder / "summary.json"
        s = json.loads(path.read_text(encoding="utf-8"))
        if "methods" in s:  # one comparison
            s["methods"] = [not_kept(r) for r in s["methods"]]
            s["per_seed"] = {m: [not_kept(r) for r in rows] for m, rows in s["per_seed"].items()}
            if KEY not in s["metrics"]:
                s["metrics"].insert(s["metrics"].index("success_rate") + 1, KEY)
            out[path] = _json(s)
            out[folder / "table.md"] = _checked(folder / "table.md", lambda f=folder, s=s: comparison_page(f, s))
    for path in sorted(RESULTS.rglob("family.json")):
        f = json.loads(path.read_text(encoding="utf-8"))
        f["rows"] = [not_kept(r) for r in f["rows"]]
        out[path] = _json(f)
        out[path.with_name("family.md")] = _checked(path.with_name("family.md"), lambda f=f: family.family_table(
            f["rows"], f["scenarios"], f["sim_hours_per_seed"], tuple(f["seeds"]), f["reference"], f["skipped"]))
    return out


def _json(data: dict) -> str:
    return json.dumps(json_safe(data), indent=2)


def stale(todo: dict[Path, str]) -> list[Path]:
    """The files of ``todo`` (:func:`plan`) whose committed text differs (trailing newlines aside)."""
    return [path for path, text in todo.items() if path.read_text(encoding="utf-8").rstrip("\n") != text.rstrip("\n")]


def write(todo: dict[Path, str], paths: list[Path]) -> None:
    """Write ``paths`` of ``todo`` (JSON through ``write_json``), each named as it is written."""
    for path in paths:
        if path.suffix == ".json":
            write_json(path, json.loads(todo[path]))
        else:
            write_text(path, todo[path])
        print(f"rewrote {path.relative_to(ROOT)}")
