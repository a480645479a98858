"""The generated blocks of the complex-worlds results (``tools/worlds_card.py``): issue 13's
targets met or missed per world, which rows are finished, and the shipped policy's training.

Sources: the robustness table ``docs/results/worlds/family.json`` (``make worlds REFRESH=1``), or
while it runs the finished worlds' ``summary.json``, and the ``any-n-worlds`` training run copied
into ``docs/results/any-n-worlds/run`` (``tools/ship_run.py``).
"""

from __future__ import annotations

from pathlib import Path

import yaml

from mrtanav.results.markdown import solved_short, splice, table
from mrtanav.results.paths import PRETRAINED, RESULTS
from mrtanav.results.quick import quick_curve
from mrtanav.results.records import FamilyTable, read_json
from mrtanav.results.targets import PLAIN_WORLDS, WORLD_TARGETS, Target, verdict

TOOL = "tools/worlds_card.py"
FAMILY = RESULTS / "worlds" / "family.json"
README = RESULTS / "worlds" / "README.md"
RUN = RESULTS / "any-n-worlds" / "run"  # tools/ship_run.py copies the training run here
CARD = PRETRAINED / "any-n-worlds" / "MODEL_CARD.md"
SHIPPED = "any-n-worlds"
REFERENCE = "long-hungarian"  # the learned policy must at least match its success in every world
PRIVILEGED = "hungarian-orca"
REALISTIC_DROP = 0.02  # each -realistic row: success at most 2 points below its plain world
# every row of the table, in the Makefile's order (its WORLDS, each plain and -realistic; a test compares them)
PLAIN = PLAIN_WORLDS
WORLDS = tuple(w for p in PLAIN for w in (p, f"{p}-realistic"))
LABEL = {"success_rate": "success", "collision_pct": "collisions", "tai": "TAI", "timeout_pct": "timeouts",
         "realistic_drop": "success drop from the plain world"}
Rows = dict[tuple[str, str], dict]


def load_rows(path: Path = FAMILY) -> tuple[Rows, FamilyTable | None]:
    """(scenario, method) -> pooled row of the robustness table, and the table (None while no row
    has finished; ``partial`` with the worlds ``done`` before ``family.json`` is written)."""
    fam = FamilyTable.load_partial(path, WORLDS)
    return ({} if fam is None else fam.by_scenario_method()), fam


def _check(target: str, row: str, value: float | None, bound: str, ok: bool | None) -> dict:
    return {"target": target, "row": row, "value": value, "bound": bound, "ok": ok}


def _target_checks(rows: Rows, policy: str) -> list[dict]:
    out = []
    for scen, targets in WORLD_TARGETS.items():
        r = rows.get((scen, policy))
        for t in targets:
            v = None if r is None else float(r[t.metric])
            out.append(_check(t.metric, scen, v, t.bound(), None if v is None else t.meets(v)))
    return out


def checks(rows: Rows, policy: str = SHIPPED) -> list[dict]:
    """Every target of the issue as ``{target, row, value, bound, ok}`` (ok None: the row is missing)."""
    out = _target_checks(rows, policy)
    drop = Target("realistic_drop", "<=", REALISTIC_DROP + 1e-12)  # a difference of two rounded rates
    bound = f"<= {100 * REALISTIC_DROP:g} points"
    for scen in (w for w in WORLDS if w.endswith("-realistic")):
        plain, real = rows.get((scen.removesuffix("-realistic"), policy)), rows.get((scen, policy))
        if plain is None or real is None:
            out.append(_check("realistic_drop", scen, None, bound, None))
            continue
        d = float(plain["success_rate"]) - float(real["success_rate"])
        out.append(_check("realistic_drop", scen, d, bound, drop.meets(d)))
    match = Target(f"matches_{REFERENCE}", ">=", 0.0)
    for scen in (w for w in WORLDS if any(s == w for s, _ in rows)):
        ours, ref = rows.get((scen, policy)), rows.get((scen, REFERENCE))
        if ours is None or ref is None:
            continue
        gap = float(ours["success_rate"]) - float(ref["success_rate"])
        out.append(_check(match.metric, scen, gap, ">= 0 points", match.meets(gap)))
    return out


def orca_wins(rows: Rows, policy: str = SHIPPED) -> list[tuple[str, float, float]]:
    """(row, ORCA's success, ours) where the privileged ORCA baseline succeeds more often."""
    wins = []
    for (scen, m), r in sorted(rows.items()):
        ours = rows.get((scen, policy))
        if m == PRIVILEGED and ours is not None and r["success_rate"] > ours["success_rate"]:
            wins.append((scen, float(r["success_rate"]), float(ours["success_rate"])))
    return wins


def _shown(c: dict) -> str:
    v = c["value"]
    if v is None:
        return "not run yet"
    if c["target"] == "success_rate":
        return f"{100 * v:.1f}%"
    if c["target"] == "tai":
        return f"{v:.3f}"
    if c["target"] == "realistic_drop" or c["target"].startswith("matches_"):
        return f"{100 * v:+.1f} points"
    return f"{v:.2f}%"


def targets_block(path: Path = FAMILY) -> str:
    rows, fam = load_rows(path)
    if fam is None:
        return ("Pending: the robustness table (`make worlds REFRESH=1`) has not been run yet, so no target "
                "is reported as met or missed here.")
    cs = checks(rows)
    n_ok, n_run = sum(c["ok"] is True for c in cs), sum(c["ok"] is not None for c in cs)
    head = (f"`{SHIPPED}` on the robustness table, {fam['sim_hours_per_seed']:g} simulated h x {len(fam['seeds'])} "
            f"test seeds ({', '.join(map(str, fam['seeds']))}), pooled: {n_ok} of {len(cs)} checks met")
    if fam["partial"]:
        todo = [w for w in WORLDS if w not in fam["done"]]
        head += (f" ({n_run} judged so far). **Partial table: {len(fam['done'])} of {len(WORLDS)} rows finished**; "
                 f"not run yet: {', '.join(todo) or 'none'}")
    lines = table(["target", "row", "value", "bound", "result"], "llrll",
                  [[LABEL.get(c["target"], f"success minus `{REFERENCE}`'s"), c["row"], _shown(c), c["bound"],
                    verdict(c["ok"])] for c in cs])
    wins = orca_wins(rows)
    listed = "; ".join(f"{s} ({100 * a:.1f}% against {100 * b:.1f}%)" for s, a, b in wins) if wins else "none"
    return "\n".join([head + ".", "", *lines, "", f"Rows where the privileged `{PRIVILEGED}` (true poses of every "
                      f"robot and obstacle) succeeds more often than `{SHIPPED}`: {listed}."])


def rows_block(path: Path = FAMILY) -> str:
    """Which rows of the table are finished, each linked, with the shipped policy's success and the
    method with the highest success there."""
    rows, fam = load_rows(path)
    done = [w for w in WORLDS if any(s == w for s, _ in rows)]
    state = "finished" if fam is not None and not fam["partial"] else "in progress"
    cells = []
    for w in done:
        ours = rows.get((w, SHIPPED))
        best = max((r for (s, _), r in rows.items() if s == w), key=lambda r: r["success_rate"])
        mine = ["-", "-", "-", "-"] if ours is None else [
            f"{100 * ours['success_rate']:.1f}%", solved_short(ours), f"{ours['collision_pct']:.1f}%",
            f"{ours['timeout_pct']:.1f}%"]
        cells.append([f"[`{w}`]({w}/table.md)", *mine, f"{100 * best['success_rate']:.1f}% (`{best['method']}`)"])
    todo = f" (not run yet: {', '.join(w for w in WORLDS if w not in done)})." if len(done) < len(WORLDS) else "."
    return "\n".join([f"Status: **{state}, {len(done)} of {len(WORLDS)} rows**" + todo, "",
                      *table(["row", f"`{SHIPPED}` success", "solved", "collisions", "timeouts",
                              "highest success (method)"], "lrrrrl", cells)])


def _groups(cfg: dict) -> str:
    env = cfg["env"]
    groups = [(env["scenario"], env["num_envs"])] + [(g["scenario"], g["num_envs"]) for g in env.get("mix", [])]
    return ", ".join(f"`{s}` ({n})" for s, n in groups)


def recipe_block(run: Path = RUN) -> str:
    """The stages as trained (the run's ``recipe.yaml`` and ``stages.json``): groups of environments,
    learning rate, budget and what each stage took."""
    rec = yaml.safe_load((run / "recipe.yaml").read_text(encoding="utf-8"))
    done = {s["folder"]: s for s in read_json(run / "stages.json")["stages"]}
    rows = []
    for k, st in enumerate(rec["stages"], 1):
        cfg, d = st["config"], done[st["folder"]]
        lr = f"{cfg['ppo']['lr']:g}" + (f" -> {cfg['ppo']['lr_final']:g}" if cfg["ppo"].get("lr_schedule") != "constant"
                                         and cfg["ppo"].get("lr_final") is not None else "")
        rows.append([f"{k} `{st['name']}`", _groups(cfg), lr, d["iterations"], f"{d['robot_steps']:,}",
                     f"{d['wall_time_s'] / 60:.1f} min"])
    return "\n".join([f"`mrtanav train --recipe {rec['recipe']}` (training seed {rec['seed']}), every stage from the "
                      "previous stage's final weights, the first from `any-n-v1` (then shipped as `any-n`):", "",
                      *table(["stage", "groups of environments (envs each)", "learning rate", "iterations",
                              "robot-steps", "training wall time"], "lllrrr", rows)])


def _shipped(run: Path, rec: dict) -> str:
    """Which stage's final weights ship (``shipped.json``, written by tools/ship_run.py)."""
    folder = read_json(run / "shipped.json")["stage"]
    k = [s["folder"] for s in rec["stages"]].index(folder)
    last = k + 1 == len(rec["stages"])
    return (f"The shipped weights are stage {k + 1} `{rec['stages'][k]['name']}`'s final ones"
            + ("." if last else ", chosen over the later stages' on validation settings (the card says how)."))


def training_block(run: Path = RUN, every: int = 50) -> str:
    """The quick evaluations of every stage, end to end (robot-steps and wall time summed over stages)."""
    rec = yaml.safe_load((run / "recipe.yaml").read_text(encoding="utf-8"))
    e, rows = rec["eval"], quick_curve(run)
    cells = [[f"{int(r['stage']) + 1} `{rec['stages'][int(r['stage'])]['name']}`", int(r["iteration"]),
              f"{int(r['robot_steps']):,}", f"{r['wall_time_s'] / 60:.1f} min", int(r["episodes"]),
              f"{100 * r['success_rate']:.1f}%", solved_short(r), f"{r['collision_pct']:.1f}%", f"{r['tai']:.3f}"]
             for i, r in enumerate(rows)
             if int(r["iteration"]) % every == 0 or i + 1 == len(rows) or rows[i + 1]["stage"] != r["stage"]]
    return "\n".join([
        f"Quick evaluations while training (validation setting: `{e['scenario']}`, seed {int(rows[0]['seed'])}, "
        f"{float(e['sim_hours']):g} simulated h each; `docs/results/any-n-worlds/run/*/quick_eval.csv`), every "
        f"{every} iterations of a stage and each stage's last. {_shipped(run, rec)}", "",
        *table(["stage", "iteration", "robot-steps (all stages)", "training wall time", "episodes", "robot success",
                "episodes solved", "episodes with a collision", "TAI"], "lrrrrrrrr", cells)])


def documents() -> dict[Path, str]:
    """Each document with its generated blocks replaced (the card only once the policy is shipped)."""
    text = splice(README.read_text(encoding="utf-8"), "targets", targets_block(), TOOL, README)
    docs = {README: splice(text, "rows", rows_block(), TOOL, README)}
    if CARD.is_file():
        text = CARD.read_text(encoding="utf-8")
        for name, block in (("recipe", recipe_block()), ("training", training_block()), ("targets", targets_block())):
            text = splice(text, name, block, TOOL, CARD)
        docs[CARD] = text
    return docs
