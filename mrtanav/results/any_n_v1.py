"""The generated blocks of the any-n-v1 model card (``mrtanav/pretrained/any-n-v1/MODEL_CARD.md``,
``tools/any_n_v1_card.py``): the first any-N policy, shipped as ``any-n`` until 2026-12-22.

Sources: the training run's ``progress.csv`` and ``quick_eval.csv`` (copied into
``docs/results/any-n-v1/``) and the scale benchmark ``docs/results/scale/family.json`` (``make scale
REFRESH=1``). The targets are issue 12's (:data:`~mrtanav.results.targets.ANY_N_TARGETS`); each is
printed met or missed against the pooled test result (3 seeds x 2 simulated h).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import yaml

from mrtanav.results.markdown import solved_short, splice_all, table
from mrtanav.results.paths import PRETRAINED, RESULTS, ROOT
from mrtanav.results.records import FamilyTable, read_json
from mrtanav.results.targets import ANY_N_TARGETS, verdict

TOOL = "tools/any_n_v1_card.py"
RUN = RESULTS / "any-n-v1"
FAMILY = RESULTS / "scale" / "family.json"
CARD = PRETRAINED / "any-n-v1" / "MODEL_CARD.md"
METHOD = "any-n-v1"
REFERENCE = "hungarian-orca"


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def recipe_block(card: Path = CARD) -> str:
    """The groups and sizes of the recipe as shipped (the policy's own ``config.yaml``, next to ``card``)."""
    cfg = yaml.safe_load((card.parent / "config.yaml").read_text(encoding="utf-8"))
    env, ppo, net = cfg["env"], cfg["ppo"], cfg["set_network"]
    groups = [(env["scenario"], env["num_envs"])] + [(g["scenario"], g["num_envs"]) for g in env.get("mix", [])]
    listed = ", ".join(f"`{s}` ({n} envs)" for s, n in groups)
    return (f"Network width d = {net['width']}, lidar features {net['laser_width']}. Every iteration collects "
            f"{ppo['rollout_steps']} steps from {len(groups)} groups of environments at once: {listed}; "
            f"{ppo['epochs']} epochs of minibatches of {ppo['minibatch_size']} samples, each minibatch from one "
            f"group (one team size); budget {cfg['run']['total_steps']:,} robot-steps.")


def training_block(run: Path = RUN, every: int = 100) -> str:
    """The training run's length and its quick evaluations (``run``: the copied run files, with legs.md)."""
    prog, quick = _rows(run / "progress.csv"), _rows(run / "quick_eval.csv")
    last = prog[-1]
    legs = (run / "legs.md").relative_to(ROOT).as_posix()
    rows = [[r["iteration"], f"{int(r['robot_steps']):,}", r["episodes"], f"{100 * float(r['success_rate']):.1f}%",
             solved_short(r), f"{float(r['collision_pct']):.1f}%", f"{float(r['tai']):.3f}"]
            for r in quick if int(r["iteration"]) % every == 0 or r is quick[-1]]
    return "\n".join([
        f"{int(last['iteration'])} PPO iterations, {int(last['robot_steps']):,} robot-steps, "
        f"{float(last['wall_time_s']) / 3600:.2f} h of training wall time on the 2-core CPU (legs: "
        f"[{legs}](../../../{legs})). The shipped weights are the final ones; no checkpoint was selected.", "",
        "Quick evaluations during training (validation setting: "
        f"`{quick[-1]['scenario']}`, seed {quick[-1]['seed']}, {float(quick[-1]['sim_hours']):g} simulated h "
        f"each; `quick_eval.csv`), every {every} iterations and the last:", "",
        *table(["iteration", "robot-steps", "episodes", "robot success", "episodes solved",
                "episodes with a collision", "TAI"], "rrrrrrr", rows)])


def _cells(r: dict, scen: str) -> list[str]:
    """A scenario's row: each value with its target and verdict."""
    success, coll, tai, ratio = ANY_N_TARGETS[scen]
    value = r.get(ratio.metric, math.nan)
    return [scen, str(r["episodes"]),
            f"{100 * r['success_rate']:.1f}% ({success.bound()}: {verdict(success.meets(r['success_rate']))})",
            solved_short(r), f"{r['collision_pct']:.2f}% ({coll.bound()}: {verdict(coll.meets(r['collision_pct']))})",
            f"{r['tai']:.3f} ({tai.bound()}: {verdict(tai.meets(r['tai']))})",
            f"{value:.2f}x ({ratio.bound()}: {verdict(ratio.meets(value))})"]


def targets_block(family: Path = FAMILY) -> str:
    fam = FamilyTable.load_partial(family, ANY_N_TARGETS, REFERENCE)
    if fam is None:
        return ("Pending: the scale benchmark (`make scale REFRESH=1`, docs/results/scale/) has not been run "
                "with this policy yet, so no test-seed figure is reported here.")
    rows = fam.by_scenario_method()
    partial = "" if not fam["partial"] else (" **Partial**: `make scale` is still running; rows marked \"not run "
                                             "yet\" have no finished comparison in docs/results/scale/ yet.")
    cells = [[scen, "-", *[verdict(None)] * 5] if (scen, METHOD) not in rows else _cells(rows[(scen, METHOD)], scen)
             for scen in ANY_N_TARGETS]
    return "\n".join([
        f"`{METHOD}` on every row of the scale benchmark, {fam['sim_hours_per_seed']:g} simulated h x "
        f"{len(fam['seeds'])} test seeds ({', '.join(map(str, fam['seeds']))}), pooled; targets from "
        "the issue that asked for this policy; makespan relative to `hungarian-orca` on the same scenario."
        + partial, "",
        *table(["scenario", "episodes", "success (target)", "solved", "collisions (target)", "TAI (target)",
                "makespan ratio (target)"], "lrlrlll", cells), "", reproduce_line(family.parent)])


def reproduce_line(scale: Path = FAMILY.parent) -> str:
    """What ``make reproduce-scale`` found (docs/results/scale/reproduce-scale-16-seed0.json)."""
    path = scale / "reproduce-scale-16-seed0.json"
    if not path.is_file():
        return "Reproduction by a plain eval: not checked yet (`make reproduce-scale`)."
    rec = read_json(path)
    m, extra = rec["metrics"], rec.get("not_checked", {})
    inside = [k for k, c in m.items() if c["inside"]]
    judged = "all inside" if rec["all_inside"] else f"{len(inside)} of {len(m)} inside"

    def shown(cs: dict) -> str:
        return ", ".join(f"{k} {c['eval']:.3g} {'in' if c['inside'] else '**outside**'} "
                         f"[{c['card_ci95'][0]:.3g}, {c['card_ci95'][1]:.3g}]" for k, c in cs.items())

    same = {True: "exactly the numbers of the comparison's own seed-{s} run",
            False: "numbers that differ from the comparison's own seed-{s} run",
            None: "(no per-seed record to compare with)"}[rec["same_as_comparison_run"]]
    tail = f"; not in the card's row, also compared: {shown(extra)}" if extra else ""
    return (f"Reproduction by a plain eval (`make reproduce-scale`): `{rec['command']}` gave {rec['episodes']} "
            f"episodes, {same.format(s=rec['seed'])}. Against the `{rec['scenario']}` row's pooled 95% CIs, "
            f"{judged}: {shown(m)}{tail} (docs/results/scale/{path.name}).")


def blocks() -> dict[str, str]:
    return {"recipe": recipe_block(), "training": training_block(), "targets": targets_block()}


def rendered() -> str:
    return splice_all(CARD, blocks(), TOOL)


def documents() -> dict[Path, str]:
    return {CARD: rendered()}


def preview() -> str:
    return "\n\n".join(blocks().values())
