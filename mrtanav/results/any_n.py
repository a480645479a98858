"""The generated blocks of the any-n model card (``mrtanav/pretrained/any-n/MODEL_CARD.md``,
``tools/any_n_card.py``): the student distilled from the privileged planner (issue 36).

Sources, all committed:

* ``docs/results/any-n/run/``: the shipped training run's record (``tools/ship_run.py``):
  ``recipe.yaml``, ``stages.json`` and each stage's ``progress.csv`` (a DAgger stage's rounds: the
  expert-labelled samples and the student's agreement with the expert on its own new states);
* ``docs/results/any-n/validation/<row>.json``: ``mrtanav eval`` results on validation seed 12345,
  1 simulated h: the evaluations that chose the recipe (``docs/results/distil/legs.md``);
* ``docs/results/any-n/test/<row>-seed<k>.json``: the shipped seed's final evaluations in the
  three-seed sweep (``sweeps/any-n-v6-seeds.yaml``: 2 simulated h x test seeds 0-2, argmax, plain
  and behind the shield), copied by :func:`collect`;
* ``docs/results/scale/family.json``: the baselines' rows of the same protocol (``make scale``);
* ``docs/results/seeds-v6/report.json``: the three-seed sweep's report (``mrtanav sweep-report``):
  each training seed's final evaluations and the across-seed IQM;
* ``docs/results/any-n/reproduce.json``: a plain ``mrtanav eval --policy any-n[+shield]`` of one test
  column and seed against the sweep's own evaluation of it (:func:`reproduce`: the same numbers
  expected, the policy file and the protocol being the same).

The test rows pool the three evaluation seeds by their episodes (exact for the per-episode and
per-robot shares, and for the makespan, a mean over each seed's solved episodes, weighted by them). Targets are issue
36's (:data:`~mrtanav.results.targets.DISTIL_TARGETS`), and on every row at least the best
baseline's solved share.
"""

from __future__ import annotations

import csv
import json
import shutil
import tempfile
from pathlib import Path

from mrtanav.results.markdown import pct, rate, splice_all, table
from mrtanav.results.paths import PRETRAINED, RESULTS
from mrtanav.results.records import read_json, solved_share
from mrtanav.results.targets import DISTIL_TARGETS, SCALE_ROWS, meets_all, verdict
from mrtanav.utils.files import atomic_path

TOOL = "tools/any_n_card.py"
HERE = RESULTS / "any-n"
RUN = HERE / "run"
CARD = PRETRAINED / "any-n" / "MODEL_CARD.md"
FAMILY = RESULTS / "scale" / "family.json"
BASELINES = ("fan-hungarian", "hungarian-orca")
REFERENCE = "hungarian-orca"
SEEDS = (0, 1, 2)
ROWS = (*SCALE_ROWS, "scale-64", "scale-128")  # issue 36's empty-arena rows, each shown (not run yet: said so)
REPRO = HERE / "reproduce.json"
SEEDS_REPORT = RESULTS / "seeds-v6" / "report.json"
REPRO_KEYS = ("episodes", "success_rate", "solved_rate", "collision_pct", "timeout_pct", "makespan_s", "tai")
KEEP = ("episodes", "success_rate", "solved_rate", "solved_rate_ci95", "collision_pct", "category_b_pct",
        "timeout_pct", "makespan_s", "tai", "scenario", "seed", "sim_hours_budget", "num_envs", "method")


def collect(trial: Path, out: Path = HERE / "test") -> list[Path]:
    """Copy the metrics of each final evaluation of a sweep trial (``TRIAL/final/<column>-seed<k>/
    results.json``) to ``out/<column>-seed<k>.json`` (the :data:`KEEP` keys only: no trajectories)."""
    written = []
    for res in sorted((trial / "final").glob("*/results.json")):
        data = json.loads(res.read_text(encoding="utf-8"))
        dst = out / f"{res.parent.name}.json"
        dst.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(dst) as tmp:
            tmp.write_text(json.dumps({k: data[k] for k in KEEP if k in data}, indent=1) + "\n", encoding="utf-8")
        written.append(dst)
    return written


def copy_validation(folder: Path, name: str, out: Path = HERE / "validation") -> Path:
    """``folder/results.json`` (one validation ``mrtanav eval``) as ``out/<name>.json``, whole."""
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / f"{name}.json") as tmp:
        shutil.copyfile(folder / "results.json", tmp)
    return out / f"{name}.json"


def _progress(stage: Path) -> list[dict]:
    with open(stage / "progress.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def recipe_block(run: Path = RUN) -> str:
    """Each stage of the shipped run: what it trained on, its budget and its wall time (compute used)."""
    import yaml

    rec = yaml.safe_load((run / "recipe.yaml").read_text(encoding="utf-8"))
    done = {s["folder"]: s for s in read_json(run / "stages.json")["stages"]}
    rows = []
    for st in rec["stages"]:
        env = st["config"]["env"]
        parked = (env.get("overrides") or {}).get("starts_parked")
        groups = [f"`{env['scenario']}`" + (f" ({parked} parked)" if parked else "")]
        groups += [f"`{g['scenario']}`" + (f" ({g['overrides']['starts_parked']} parked)"
                                           if (g.get("overrides") or {}).get("starts_parked") else "")
                   for g in env.get("mix") or []]
        prog = _progress(run / st["folder"])
        kind = "DAgger" if prog and "agreement_on_new_states" in prog[0] else "PPO"
        extra = (f"{len(prog)} rounds, agreement with the expert on new states "
                 f"{float(prog[0]['agreement_on_new_states']):.2f} -> {float(prog[-1]['agreement_on_new_states']):.2f}"
                 if kind == "DAgger" else f"{len(prog)} iterations")
        d = done[st["folder"]]
        rows.append([f"{st['folder']}", kind, ", ".join(groups), f"{d['robot_steps']:,}", extra,
                     f"{d['wall_time_s'] / 3600:.2f}"])
    total = sum(d["robot_steps"] for d in done.values()), sum(d["wall_time_s"] for d in done.values())
    return "\n".join([f"Recipe `{rec['recipe']}`, training seed {rec['seed']}; every stage starts from the previous "
                      "one's weights. The stages as run (`docs/results/any-n/run/`):", "",
                      *table(["stage", "kind", "trained on", "robot-steps", "what it did", "wall h"], "lllrlr", rows),
                      "", f"In all {total[0]:,} robot-steps and {total[1] / 3600:.2f} h of training on one core of "
                      "the 2-core CPU (the expert's labels included)."])


def _row_cells(r: dict) -> list[str]:
    return [str(r["episodes"]), pct(r["success_rate"]), pct(r["solved_rate"], r.get("solved_rate_ci95")),
            rate(r["collision_pct"]), rate(r["timeout_pct"]), f"{r['makespan_s']:.1f}"]


def validation_block(folder: Path = HERE / "validation") -> str:
    """The validation evaluations (seed 12345, 1 simulated h) that chose the recipe."""
    rows = []
    for p in sorted(folder.glob("*.json")):
        r = read_json(p)
        shielded = p.stem.endswith("+shield")
        rows.append([f"`{r['scenario']}`", "behind the shield" if shielded else "alone", *_row_cells(r)])
    return "\n".join(["Validation seed 12345, 1 simulated h each (`mrtanav eval --policy any-n[+shield] --scenario S "
                      "--seed 12345 --sim-hours 1`), as leg 21 of `docs/results/distil/legs.md` measured them; the "
                      "empty-arena rows chose the recipe, `clutter-4` was only measured:", "",
                      *table(["row", "policy", "episodes", "robot success", "solved [95% CI]", "collisions",
                              "time-outs", "makespan s"], "llrrrrrr", rows)])


def pooled(folder: Path, column: str) -> dict | None:
    """The test rows of ``column`` (a scenario, or ``<scenario>+shield``) pooled over :data:`SEEDS`;
    None until every seed is there."""
    runs = [folder / f"{column}-seed{s}.json" for s in SEEDS]
    if not all(p.is_file() for p in runs):
        return None
    rs = [read_json(p) for p in runs]
    n = sum(r["episodes"] for r in rs)
    mean = {k: sum(r[k] * r["episodes"] for r in rs) / n for k in
            ("success_rate", "solved_rate", "collision_pct", "timeout_pct", "category_b_pct")}
    solved = [r["episodes"] * solved_share(r) for r in rs]  # the makespan is a mean over solved episodes
    mean["makespan_s"] = sum(r["makespan_s"] * w for r, w in zip(rs, solved)) / sum(solved) if sum(solved) else \
        float("nan")
    return {"episodes": n, **mean, "per_seed_solved": [r["solved_rate"] for r in rs]}


def _baselines(family: Path = FAMILY) -> dict[tuple[str, str], dict]:
    return {(r["scenario"], r["method"]): r for r in read_json(family)["rows"]} if family.is_file() else {}


def test_block(folder: Path = HERE / "test", family: Path = FAMILY) -> str:
    """The issue's protocol on the shipped seed, against the best baseline and issue 36's targets."""
    base = _baselines(family)
    found = {p.stem.rsplit("-seed", 1)[0].removesuffix("+shield") for p in folder.glob("*.json")}
    scenarios = [*ROWS, *sorted(found - set(ROWS))]
    rows = []
    for scen in scenarios:
        others = {m: base.get((scen, m)) for m in BASELINES}
        best = max((solved_share(r) for r in others.values() if r), default=None)
        ref = base.get((scen, REFERENCE))
        for kind, column in (("plain", scen), ("shield", f"{scen}+shield")):
            r = pooled(folder, column)
            if r is None:
                rows.append([f"`{scen}`", "alone" if kind == "plain" else "behind the shield", *["-"] * 6,
                             "-" if best is None else f"{100 * best:.1f}%", verdict(None), verdict(None)])
                continue
            ok_ref = ref is not None and ref["makespan_s"] > 0
            r["makespan_vs_hungarian-orca"] = r["makespan_s"] / ref["makespan_s"] if ok_ref else None
            targets = DISTIL_TARGETS.get(scen, {}).get(kind)
            seeds = ", ".join(f"{100 * x:.1f}" for x in r["per_seed_solved"])
            rows.append([f"`{scen}`", "alone" if kind == "plain" else "behind the shield", str(r["episodes"]),
                         pct(r["success_rate"]), f"{100 * r['solved_rate']:.1f}% ({seeds})",
                         rate(r["collision_pct"]), rate(r["timeout_pct"]),
                         "-" if r["makespan_vs_hungarian-orca"] is None else f"{r['makespan_vs_hungarian-orca']:.2f}x",
                         "-" if best is None else f"{100 * best:.1f}%",
                         verdict(None if targets is None else meets_all(r, targets)),
                         verdict(None if best is None else r["solved_rate"] >= best)])
    return "\n".join(["The issue's protocol on the shipped seed: 2 simulated h x test seeds 0-2 per row, argmax, "
                      "pooled by episodes (the three seeds' solved shares in parentheses); the best baseline is the "
                      f"higher of {' and '.join(f'`{m}`' for m in BASELINES)} on the same protocol "
                      "(`docs/results/scale/family.json`; 100% - collisions - time-outs where its episodes were not "
                      "kept, the same share when a collision ends the episode); makespan relative to "
                      "`hungarian-orca`'s; a row not evaluated yet says so.", "",
                      *table(["row", "policy", "episodes", "robot success", "solved (per seed)", "collisions",
                              "time-outs", "makespan vs hungarian-orca", "best baseline solved",
                              "issue 36 targets", "solved >= best baseline"], "llrrrrrrrll", rows)])


def reproduce(column: str, seed: int = 0, folder: Path = HERE / "test") -> dict:
    """A plain evaluation of ``--policy any-n`` (``+shield`` for a ``<scenario>+shield`` column) on
    the test record's protocol (hours, worlds, seed), compared metric by metric with that record."""
    from mrtanav.eval.run import evaluate

    path = folder / f"{column}-seed{seed}.json"
    if not path.is_file():
        raise ValueError(f"{path}: no test record of {column} seed {seed} (python tools/any_n_card.py --collect TRIAL)")
    rec = read_json(path)
    scenario, shield = column.removesuffix("+shield"), column.endswith("+shield")
    spec = "any-n+shield" if shield else "any-n"
    with tempfile.TemporaryDirectory() as tmp:
        res = evaluate(spec, scenario, rec["sim_hours_budget"], tmp, num_envs=rec["num_envs"], seed=seed)
    lo, hi = rec["solved_rate_ci95"]
    return {"command": f"mrtanav eval --policy {spec} --scenario {scenario} --sim-hours {rec['sim_hours_budget']:g} "
                       f"--seed {seed} --envs {rec['num_envs']}",
            "column": column, "seed": seed, "metrics": {k: {"eval": res[k], "card": rec[k]} for k in REPRO_KEYS},
            "identical": all(res[k] == rec[k] for k in REPRO_KEYS),
            "solved_inside_ci95": bool(lo <= res["solved_rate"] <= hi), "card_solved_ci95": [lo, hi]}


def reproduce_block(path: Path = REPRO) -> str:
    if not path.is_file():
        return "Reproduction by a plain eval: not checked yet (`python tools/any_n_card.py --reproduce COLUMN`)."
    r = read_json(path)
    m = r["metrics"]
    same = "the same numbers as" if r["identical"] else "**numbers that differ from**"
    lo, hi = r["card_solved_ci95"]
    return (f"Reproduction by a plain eval: `{r['command']}` gave {m['episodes']['eval']} episodes, solved "
            f"{100 * m['solved_rate']['eval']:.1f}% ({'inside' if r['solved_inside_ci95'] else '**outside**'} the "
            f"record's 95% CI [{100 * lo:.1f}, {100 * hi:.1f}]): {same} the sweep's own evaluation of "
            f"`{r['column']}`, seed {r['seed']} (`docs/results/any-n/reproduce.json`).")


def seeds_block(report: Path = SEEDS_REPORT) -> str:
    """Every training seed's solved share per final column, and the report's across-seed IQMs."""
    if not report.is_file():
        return ("Not reported yet: the sweep `sweeps/any-n-v6-seeds.yaml` (three training seeds of the recipe) is "
                "running; its report will be `mrtanav sweep-report runs/seeds-v6 --out docs/results/seeds-v6`.")
    rep = read_json(report)
    s = rep["settings"][0]
    seeds = [p["seed"] for p in s["per_seed"]]
    rows = []
    for col in rep["final_scenarios"]:
        solved = [1.0 - (p["final"][col]["collision_pct"] + p["final"][col]["timeout_pct"]) / 100.0
                  for p in s["per_seed"]]
        a = s["across_seeds"]
        rows.append([f"`{col}`", *(f"{100 * x:.1f}%" for x in solved),
                     pct(a["success_rate"][col]["iqm"], a["success_rate"][col]["ci95"]),
                     rate(a["collision_pct"][col]["iqm"], a["collision_pct"][col]["ci95"]),
                     rate(a["timeout_pct"][col]["iqm"], a["timeout_pct"][col]["ci95"])])
    return "\n".join([f"{len(seeds)} of {s['trials']} training seeds finished (`docs/results/seeds-v6/report.md`); "
                      f"each seed's value is the mean over the final evaluation seeds {rep['final_seeds']} of "
                      f"{rep['final_sim_hours']:g} simulated h. Solved = 100% - collisions - time-outs (a collision "
                      "ends the episode); across seeds, the interquartile mean with its 95% bootstrap CI. Seed 0 is "
                      "the shipped policy and the seed whose validation rows chose the recipe: a figure over the "
                      "seeds leans its way.", "",
                      *table(["column", *(f"seed {k} solved" for k in seeds), "robot success IQM", "collisions IQM",
                              "time-outs IQM"], "l" + "r" * (len(seeds) + 3), rows)])


def blocks() -> dict[str, str]:
    return {"recipe": recipe_block(), "validation": validation_block(), "test": test_block(),
            "reproduce": reproduce_block(), "seeds": seeds_block()}


def rendered() -> str:
    return splice_all(CARD, blocks(), TOOL)


def documents() -> dict[Path, str]:
    return {CARD: rendered()}


def preview() -> str:
    return "\n\n".join(blocks().values())
