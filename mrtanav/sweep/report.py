"""``mrtanav sweep-report DIR``: a sweep's results across training seeds, with proper statistics.

For each setting of the sweep in ``DIR`` (``mrtanav.sweep.runner``), written to ``DIR/report``
(or ``--out``): ``report.json``, ``report.md`` and two figures.

* The final evaluation of every seed: each metric per evaluation scenario, as the mean over the
  evaluation seeds of that scenario (``final.seeds``), one row per training seed.
* Across seeds: the interquartile mean with a 95% stratified-bootstrap CI (``mrtanav.sweep.stats``),
  per scenario and over all final scenarios (the runs x scenarios matrix, stratified by scenario).
* How many seeds meet the targets (``quality.targets`` of the spec) on every column, per scenario.
* Time to quality: for each seed, the first quick evaluation at the paper's level and at our
  targets (``quality``), in training wall time and robot-steps (stages counted end to end), and
  their median over the seeds that got there.
* The probability of improvement of every setting over every other (``--metric``, default
  ``success_rate``), with its CI.
* ``--carry REPORT.json``: the finished seeds of an earlier report of the same sweep are kept where
  their trial folders are not in ``DIR`` (a sweep folder lost between sittings, or the remaining
  seeds run into a new folder with ``mrtanav sweep --seeds``); each such row says ``carried_from``.
  A report therefore keeps everything it needs to be rebuilt: per-seed finals (also per evaluation
  seed), time to quality, placement (threads, trials at once) and quick-evaluation curves.
* ``curves.png``: the quick-evaluation score of every seed against robot-steps, with the IQM
  across seeds and its band; ``profiles.png``: performance profiles of ``--metric`` (the
  fraction of runs x scenarios above each threshold), with bands.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mrtanav.eval.metrics import METRICS
from mrtanav.results.markdown import row as md_row
from mrtanav.results.markdown import rule, table
from mrtanav.results.quick import quick_curve
from mrtanav.results.targets import first_met as first_row
from mrtanav.results.targets import meets_all, targets_from_rules, verdict
from mrtanav.sweep import stats
from mrtanav.sweep.spec import SweepConfig
from mrtanav.utils.config import from_dict
from mrtanav.utils.files import write_json, write_text

COLUMNS = ("success_rate", "collision_pct", "category_b_pct", "timeout_pct", "tai", "episodes_per_2h")
LOWER_IS_BETTER = {"collision_pct", "category_a_pct", "category_b_pct", "category_c_pct", "timeout_pct"}


def meets(row: dict, rules: dict[str, tuple[str, float]]) -> bool:
    """Every rule (``{metric: (op, value)}``) holds (:meth:`mrtanav.results.targets.Target.meets`:
    ``>`` and ``<`` strict); a metric the row lacks (a quick_eval.csv row written before that metric
    existed, e.g. solved_rate) does not."""
    return meets_all(row, targets_from_rules(rules))


def first_met(curve: list[dict], rules: dict) -> dict | None:
    """Robot-steps and wall time of the first quick evaluation meeting every rule, or None."""
    r = first_row(curve, targets_from_rules(rules))
    return None if r is None else {"robot_steps": int(r["robot_steps"]), "wall_time_s": round(r["wall_time_s"], 1)}


def _ci(scores: np.ndarray, seed: int) -> dict:
    if scores.shape[0] < 2:
        return {"iqm": stats.iqm(scores), "ci95": None}
    return {"iqm": stats.iqm(scores), "ci95": list(stats.stratified_bootstrap_ci(scores, seed=seed))}


def _quality(rules: dict) -> dict:
    """The quality rules as the report stores them (JSON lists)."""
    return {k: {m: list(v) for m, v in r.items()} for k, r in rules.items()}


def _trial_rows(d: Path, record: dict, sw: SweepConfig, rules: dict, scen_names: list[str]) -> list[dict]:
    """Per setting of the sweep in ``d``: its trials' seeds, quick curves and finished seeds' rows."""
    placement = {"threads": sw.threads, "max_concurrent": sw.max_concurrent}
    settings = []
    for s in record["settings"]:
        trials = [t for t in record["trials"] if t["setting"] == s["index"]]
        curves, per_seed = {}, []
        for t in trials:
            tdir = d / "trials" / t["id"]
            if (tdir / "recipe.yaml").is_file():
                curves[t["seed"]] = quick_curve(tdir)
            if not (tdir / "trial.json").is_file():
                continue
            tj = json.loads((tdir / "trial.json").read_text(encoding="utf-8"))
            final = {sc: {k: float(np.mean([tj["final"][sc][e][k] for e in tj["final"][sc]]))
                          for k in COLUMNS} for sc in scen_names}
            per_seed.append({"seed": t["seed"], "final": final,
                             "final_by_eval_seed": {sc: {e: {k: float(v[k]) for k in COLUMNS}
                                                         for e, v in tj["final"][sc].items()} for sc in scen_names},
                             "meets_targets": {sc: meets(final[sc], {k: v for k, v in rules["targets"].items()
                                                                     if k in final[sc]}) for sc in scen_names},
                             "training_wall_time_s": tj["training"]["wall_time_s"],
                             "robot_steps": tj["training"]["robot_steps"], **placement,
                             "time_to_paper_level": first_met(curves.get(t["seed"], []), rules["paper"]),
                             "time_to_targets": first_met(curves.get(t["seed"], []), rules["targets"])})
        settings.append({"index": s["index"], "label": s["label"], "changes": s["changes"],
                         "trial_seeds": [t["seed"] for t in trials], "per_seed": per_seed, "curves": curves})
    return settings


def _check_carried(carried: object, path: str) -> None:
    """An earlier ``report.json`` has the shape :func:`_carry` reads, or ``ValueError`` naming what is off."""
    def bad(what: str) -> ValueError:
        return ValueError(f"--carry {path}: not a sweep report.json ({what})")

    if not isinstance(carried, dict):
        raise bad(f"the top level is a {type(carried).__name__}, not an object")
    if not isinstance(carried.get("settings"), list):
        raise bad("no 'settings' list")
    for i, cs in enumerate(carried["settings"]):
        if not (isinstance(cs, dict) and isinstance(cs.get("label"), str) and "changes" in cs
                and isinstance(cs.get("per_seed"), list)):
            raise bad(f"settings[{i}] lacks a 'label', 'changes' or 'per_seed' list")
        if not all(isinstance(p, dict) and isinstance(p.get("seed"), int) for p in cs["per_seed"]):
            raise bad(f"settings[{i}].per_seed holds an entry without an integer 'seed'")
        if not isinstance(cs.get("curves", {}), dict):
            raise bad(f"settings[{i}].curves is not an object")


def _carry(settings: list[dict], carried: dict, path: str, sw: SweepConfig, rules: dict, scen_names: list[str]) -> None:
    """Add to ``settings`` the finished seeds of an earlier report (``carried``, read from ``path``) whose
    trial folders are not in the sweep folder: same sweep, final evaluation and quality rules, or refused."""
    mine = {"sweep": sw.name, "final_scenarios": scen_names, "final_seeds": list(sw.final.seeds),
            "final_sim_hours": sw.final.sim_hours,
            "quality": _quality(rules)}
    for k, v in mine.items():
        if carried.get(k) != v:
            raise ValueError(f"--carry {path}: its {k} is {carried.get(k)!r}, this sweep's is {v!r}; only a "
                             "report of the same sweep can be carried")
    by_label = {s["label"]: s for s in settings}
    for cs in carried["settings"]:
        s = by_label.get(cs["label"])
        if s is None:
            s = {"index": len(settings), "label": cs["label"], "changes": cs["changes"], "trial_seeds": [],
                 "per_seed": [], "curves": {}}
            settings.append(s)
            by_label[cs["label"]] = s
        elif s["changes"] != cs["changes"]:
            raise ValueError(f"--carry {path}: setting {cs['label']!r} changes {cs['changes']}, here {s['changes']}")
        have = {p["seed"] for p in s["per_seed"]}
        for p in cs["per_seed"]:
            if p["seed"] in have:
                continue
            s["per_seed"].append({**p, "carried_from": p.get("carried_from", path)})
            curve = cs.get("curves", {}).get(str(p["seed"]))
            if curve is not None:
                s["curves"][p["seed"]] = curve
        s["trial_seeds"] = sorted(set(s["trial_seeds"]) | {p["seed"] for p in s["per_seed"]})
        s["per_seed"].sort(key=lambda p: p["seed"])


def build(sweep_dir: str | Path, metric: str = "success_rate", carry: str | Path | None = None) -> dict:
    """The report's content (``report.json``). ``carry``: an earlier ``report.json`` of the same sweep whose
    finished seeds are kept where their trial folders are gone (a sweep folder lost between sittings, or
    seeds run into another folder); each such row says ``carried_from``."""
    d = Path(sweep_dir)
    record = yaml.safe_load((d / "sweep.yaml").read_text(encoding="utf-8"))
    sw = from_dict(SweepConfig, record["spec"])
    rules = sw.quality_rules()
    scen_names = [c for c, _, _ in sw.final.columns()]
    rows = _trial_rows(d, record, sw, rules, scen_names)
    if carry is not None:
        try:
            carried = json.loads(Path(carry).read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as err:
            raise ValueError(f"--carry {carry}: not a readable report.json ({err})") from None
        _check_carried(carried, str(carry))
        _carry(rows, carried, str(carry), sw, rules, scen_names)
    settings = []
    for s in rows:
        per_seed, curves = s["per_seed"], s["curves"]
        across: dict[str, Any] = {}
        if per_seed:
            for k in COLUMNS:
                m = np.array([[p["final"][sc][k] for sc in scen_names] for p in per_seed])
                across[k] = {"all": _ci(m, 0), **{sc: _ci(m[:, [j]], 0) for j, sc in enumerate(scen_names)}}
        ttq = {}
        for key in ("time_to_paper_level", "time_to_targets"):
            got = [p[key] for p in per_seed if p[key] is not None]
            ttq[key] = {"reached": len(got), "of": len(per_seed),
                        "median_wall_time_s": float(np.median([g["wall_time_s"] for g in got])) if got else None,
                        "median_robot_steps": float(np.median([g["robot_steps"] for g in got])) if got else None}
        settings.append({"index": s["index"], "label": s["label"], "changes": s["changes"],
                         "seeds": [p["seed"] for p in per_seed], "trials": len(s["trial_seeds"]),
                         "per_seed": per_seed, "across_seeds": across,
                         "meeting_targets": {sc: sum(p["meets_targets"][sc] for p in per_seed) for sc in scen_names},
                         "time_to_quality": ttq, "curves": {str(k): v for k, v in sorted(curves.items(),
                                                                                          key=lambda kv: int(kv[0]))}})
    poi = []
    hib = metric not in LOWER_IS_BETTER
    for a in settings:
        for b in settings:
            if a is b or not a["per_seed"] or not b["per_seed"]:
                continue
            x = np.array([[p["final"][sc][metric] for sc in scen_names] for p in a["per_seed"]])
            y = np.array([[p["final"][sc][metric] for sc in scen_names] for p in b["per_seed"]])
            poi.append({"x": a["label"], "y": b["label"], "metric": metric,
                        "p": stats.probability_of_improvement(x, y, hib),
                        "ci95": list(stats.probability_of_improvement_ci(x, y, hib))})
    return {"sweep": sw.name, "final_scenarios": scen_names, "final_seeds": list(sw.final.seeds),
            "final_sim_hours": sw.final.sim_hours, "score": {"scenario": sw.score.scenario, "metric": sw.score.metric},
            "quality": _quality(rules), "metric": metric,
            "settings": settings, "probability_of_improvement": poi,
            "carried_from": None if carry is None else str(carry)}


def _fmt(k: str, v: float) -> str:
    return f"{100 * v:.1f}%" if k == "success_rate" else (f"{v:.3f}" if k == "tai" else
                                                          (f"{v:.0f}" if k == "episodes_per_2h" else f"{v:.2f}%"))


def markdown(rep: dict) -> str:
    out = [f"# Sweep `{rep['sweep']}` across training seeds", "",
           f"Final evaluation: {', '.join(f'`{s}`' for s in rep['final_scenarios'])}, {rep['final_sim_hours']:g} "
           f"simulated h x evaluation seeds {rep['final_seeds']} each (argmax); a seed's value is the mean over its "
           "evaluation seeds. Across seeds: interquartile mean (IQM) with a 95% stratified-bootstrap CI.", ""]
    targets = ", ".join(f"{k} {op} {v:g}" for k, (op, v) in rep["quality"]["targets"].items())
    for s in rep["settings"]:
        out += [f"## Setting {s['index']}: {s['label']}", "",
                f"{len(s['per_seed'])} of {s['trials']} seeds finished.", ""]
        if not s["per_seed"]:
            continue
        for sc in rep["final_scenarios"]:
            head = ["seed", *(METRICS[k].label if k in METRICS else k for k in COLUMNS), "targets"]
            out += [f"`{sc}`:", "", md_row(head), rule("l" * len(head))]
            for p in s["per_seed"]:
                mark = " (c)" if p.get("carried_from") else ""
                out.append(md_row([f"{p['seed']}{mark}", *(_fmt(k, p["final"][sc][k]) for k in COLUMNS),
                                verdict(p["meets_targets"][sc], emphasis=False)]))
            cells = []
            for k in COLUMNS:
                a = s["across_seeds"][k][sc]
                ci = "" if a["ci95"] is None else f" [{_fmt(k, a['ci95'][0])}, {_fmt(k, a['ci95'][1])}]"
                cells.append(_fmt(k, a["iqm"]) + ci)
            out += [md_row(["**IQM**", *cells, f"{s['meeting_targets'][sc]} of {len(s['per_seed'])}"]), ""]
        out.append(f"Targets: {targets}.")
        froms = sorted({p["carried_from"] for p in s["per_seed"] if p.get("carried_from")})
        if froms:
            out.append(f"Seeds marked (c) are carried from an earlier report ({', '.join(froms)}): their trial folders "
                       "are not in this sweep folder.")
        placed = [f"{p['seed']}: " + (f"{p['threads']} / {p['max_concurrent'] or 'as resources allow'}"
                                      if "threads" in p else "not recorded") for p in s["per_seed"]]
        out.append("Training placement per seed (torch threads / trials at once): " + ", ".join(placed) + ".")
        for key, what in (("time_to_paper_level", "the paper's level"), ("time_to_targets", "our targets")):
            t = s["time_to_quality"][key]
            med = "" if t["median_wall_time_s"] is None else (
                f"; median {t['median_wall_time_s'] / 60:.1f} min of training, {t['median_robot_steps'] / 1e6:.2f}M "
                "robot-steps")
            each = ", ".join("-" if p[key] is None else f"{p[key]['wall_time_s'] / 60:.1f}" for p in s["per_seed"])
            out.append(f"* Time to {what} (quick evaluations): {t['reached']} of {t['of']} seeds{med} (per seed, min: "
                       f"{each}).")
        out.append("")
    if rep["probability_of_improvement"]:
        out += [f"## Probability of improvement ({rep['metric']})", "",
                *table(["X", "Y", "P(X > Y)", "95% CI"], "llrl",
                       [[p["x"], p["y"], f"{p['p']:.2f}", f"[{p['ci95'][0]:.2f}, {p['ci95'][1]:.2f}]"]
                        for p in rep["probability_of_improvement"]])]
        out.append("")
    return "\n".join(out)


def write_report(sweep_dir: str | Path, out: str | Path | None = None, metric: str = "success_rate",
                 carry: str | Path | None = None) -> dict:
    from mrtanav.sweep.figures import curves_figure, profiles_figure

    if metric not in COLUMNS:
        raise ValueError(f"--metric {metric!r}: choose one of {list(COLUMNS)}")
    if not (Path(sweep_dir) / "sweep.yaml").is_file():
        raise ValueError(f"{sweep_dir}: no sweep here (no sweep.yaml); run mrtanav sweep SPEC --out {sweep_dir}")
    rep = build(sweep_dir, metric, carry)
    dest = Path(out) if out is not None else Path(sweep_dir) / "report"
    dest.mkdir(parents=True, exist_ok=True)
    write_json(dest / "report.json", rep)
    write_text(dest / "report.md", markdown(rep))
    curves_figure(rep, dest / "curves.png")
    profiles_figure(rep, dest / "profiles.png")
    return rep
