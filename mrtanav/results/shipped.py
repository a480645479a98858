"""The results tables of the README, docs/results.md, the model cards and the comparison page
(``tools/results_tables.py``). The README holds one short headline table; the full tables are in
``docs/results.md``.

Sources: ``docs/results/summary.json`` (``tools/eval_shipped.py``: the shipped policy on each
setting, test seeds), the evaluations' ``results.json`` and ``docs/results/comparison{,/random-goals}/
summary.json`` (``make comparison``). Every row names its split and what the policy saw there
(``docs/splits.md``), so a development number cannot pass for a held-out one.
"""

from __future__ import annotations

from pathlib import Path

from mrtanav.eval.paper_table import PAPER_TABLE3
from mrtanav.eval.splits import split_label
from mrtanav.results.across_seeds import across_seeds
from mrtanav.results.markdown import pct, rate, solved_with_ci, splice_all, table
from mrtanav.results.paths import PRETRAINED, README, RESULTS, ROOT
from mrtanav.results.records import ComparisonSummary, EvalResult, ShippedSummary
from mrtanav.results.targets import ACCEPTANCE_TARGETS, PAPER_LEVEL, verdict

TOOL = "tools/results_tables.py"
CARD, LONG_CARD = PRETRAINED / "MODEL_CARD.md", PRETRAINED / "long" / "MODEL_CARD.md"
COMPARISON = RESULTS / "comparison" / "README.md"
RESULTS_PAGE = ROOT / "docs" / "results.md"  # every full table of the README moved here
SETTINGS = (("paper_test", "`paper-test` (the paper's 43 goal pairs, E_g 5)"),
            ("random_goals", "`paper-random-goals` (paper starts, goals anywhere free)"),
            ("scale_2", "`scale-2` (random starts and goals)"),
            ("stage2", "`stage2` (ROBOTIS stage 2: four static cylinders)"))
LONG_METHODS = {"long", "long-hungarian", "fan", "fan-hungarian"}
_LABEL = {"tai": "TAI", "collision_pct": "collisions", "timeout_pct": "timeouts", "success_rate": "success",
          "category_b_pct": "Category B", "episodes_per_2h": "episodes / 2 h"}


def summary() -> ShippedSummary:
    return ShippedSummary.load(RESULTS / "summary.json")


def saw(split: dict) -> str:
    """What the policy saw on a row's setting (``docs/splits.md``)."""
    return {"development": "**used in its development** (not held out)", "training": "its training distribution",
            "nothing": "**held out**"}.get(split.get("policy_saw"), "unknown")


def shipped_table(up: str = "") -> str:
    """The shipped policy on every setting, means over the test seeds; ``up``: the way from the
    document to the repository root, for its links."""
    s = summary()
    rows = []
    for key, label in SETTINGS:
        r = s[key]
        rows.append([label, saw(r["split"]), f"{r['episodes_per_2h']:.0f}", pct(r["success_rate"]), solved_with_ci(r),
                     rate(r["collision_pct"]), rate(r["category_b_pct"]), rate(r["timeout_pct"]), f"{r['tai']:.3f}"])
    for name, p in PAPER_TABLE3.items():
        rows.append([f"{name}, its Gazebo run", "-", f"{p['episodes_per_2h']:.0f}", "-", "-", rate(p["collision_pct"]),
                     rate(p["category_b_pct"]), rate(p["timeout_pct"]), f"{p['tai']:.3f}"])
    seeds = ", ".join(map(str, s["paper_test"]["seeds"]))
    lines = table(["setting", "what the policy saw there", "episodes / 2 h", "success", "solved", "collisions",
                   "Category B", "timeouts", "TAI"], "llrrrrrrr", rows)
    return (f"Means over the test seeds ({seeds}), 2 simulated hours each, argmax actions (per-seed values with 95% "
            f"bootstrap CIs: [model card]({up}mrtanav/pretrained/MODEL_CARD.md)). TAI counts Category B only: read it "
            "with the success rate.\n\n" + "\n".join(lines))


def _seed_row(seed: int, e: EvalResult) -> list[str]:
    return [str(seed), str(e["episodes"]), f"{e['episodes_per_2h']:.0f}",
            pct(e["success_rate"], e["success_rate_ci95"]), solved_with_ci(e),
            rate(e["collision_pct"], e["collision_pct_ci95"]), rate(e["category_a_pct"]),
            rate(e["category_b_pct"], e["category_b_pct_ci95"]), rate(e["category_c_pct"]), rate(e["timeout_pct"]),
            f"{e['tai']:.3f}"]


def _shown(metric: str, v: float) -> str:
    return pct(v) if metric == "success_rate" else f"{v:.3f}" if metric == "tai" else \
        f"{v:.0f}" if metric == "episodes_per_2h" else rate(v)


def card_tables() -> str:
    """Model card: every setting, one row per seed with CIs, then the acceptance targets on paper-test."""
    s = summary()
    out = []
    for key, label in SETTINGS:
        r = s[key]
        rows = [_seed_row(seed, EvalResult.load(RESULTS / f"eval-{r['scenario']}-seed{seed}" / "results.json"))
                for seed in r["seeds"]]
        out += [f"**{label}**: {split_label(r['split'])}.", "",
                *table(["seed", "episodes", "episodes / 2 h", "success", "solved", "collisions", "Cat. A", "Cat. B",
                        "Cat. C", "timeouts", "TAI"], "lrrrrrrrrrr", rows), ""]
    p = s["paper_test"]
    rows = []
    for t in ACCEPTANCE_TARGETS:
        worst = t.worst(p[f"{t.metric}_per_seed"])
        rows.append([t.metric, t.bound(), _shown(t.metric, worst), verdict(t.meets(worst))])
    out += ["Our acceptance targets on `paper-test` (development numbers: this setting steered the policy):", "",
            *table(["target", "required", "worst seed", "met"], "llrl", rows)]
    return "\n".join(out)


def training_table() -> str:
    """Model card: the two stages' iterations, robot-steps and training wall time."""
    t = summary()["training"]
    s1 = t["stage1"]
    stages = [("1", "`docs/results/stage1-config.yaml`: `fast.yaml` as first tuned (the paper's reward, uniform "
               "random goals, lr 1e-3 decaying)", s1["iteration"], s1["robot_steps"], s1["wall_time_s"]),
              ("2", "`fast.yaml` (r_o capped at 0, goals biased toward walls/corners, lr 5e-4 decaying), from stage "
               "1's weights", t["iterations"] - s1["iteration"], t["robot_steps"] - s1["robot_steps"],
               t["wall_time_s"] - s1["wall_time_s"]),
              ("total", "", t["iterations"], t["robot_steps"], t["wall_time_s"])]
    rows = []
    for stage, cfg, it, steps, wall in stages:
        w = f"{wall / 60:.1f} min"
        rows.append([stage, cfg, f"{it:,}", f"{steps:,}", f"**{w}**" if stage == "total" else w])
    return "\n".join(table(["stage", "config", "iterations", "robot-steps", "training wall time"], "llrrr", rows))


def level_text(targets: tuple) -> str:
    """``TAI >= 0.926, collisions <= 8.955% and timeouts <= 0.746%``."""
    parts = [f"{_LABEL.get(t.metric, t.metric)} {t.bound()}" for t in targets]
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def time_to_quality() -> str:
    """Model card: when the quick evaluations first met the paper's level and our targets."""
    s = summary()
    out = []
    for key, what in (("time_to_paper_level", f"**The paper's level** ({level_text(PAPER_LEVEL)})"),
                      ("time_to_targets", "**All our targets**")):
        t = s[key]
        out.append(f"* {what}: " + ("never met" if t is None else
                                    f"first met at iteration {t['iteration']} ({t['robot_steps'] / 1e6:.2f}M "
                                    f"robot-steps, {t['wall_time_s'] / 60:.1f} min of training)") + ".")
    return "\n".join(out)


def headline_table() -> str:
    """README: the one short table, the shipped policy on every setting (full tables: docs/results.md)."""
    s = summary()
    rows = [[label.split(" (")[0], saw(s[key]["split"]), pct(s[key]["success_rate"]), rate(s[key]["collision_pct"]),
             f"{s[key]['tai']:.3f}"] for key, label in SETTINGS]
    paper = PAPER_TABLE3["paper: ours (Elfakharany & Ismail)"]
    rows.append(["the paper's own policy, its Gazebo run", "-", "-", rate(paper["collision_pct"]),
                 f"{paper['tai']:.3f}"])
    seeds = ", ".join(map(str, s["paper_test"]["seeds"]))
    return (f"The shipped policy (`--policy pretrained`), 2 simulated h x test seeds {seeds}, means:\n\n"
            + "\n".join(table(["setting", "what the policy saw there", "success", "collisions", "TAI"], "llrrr", rows)))


def comparison_rows(methods: set[str] | None = None) -> str:
    """The comparison on paper-test and on paper-random-goals, pooled over seeds, with the split."""
    out = []
    for sub, title in (("", "`paper-test`"), ("random-goals", "`paper-random-goals`")):
        d = ComparisonSummary.load(RESULTS / "comparison" / sub / "summary.json")
        rows = [[f"`{m['method']}`", saw(m["split"]), f"{m['episodes_per_2h']:.0f}",
                 pct(m["success_rate"], m["success_rate_ci95"]), solved_with_ci(m),
                 rate(m["collision_pct"], m["collision_pct_ci95"]), rate(m["category_b_pct"]),
                 rate(m["category_c_pct"]), rate(m["timeout_pct"]), f"{m['extra_time_s']:.2f}",
                 f"{m['makespan_s']:.2f}"]
                for m in d["methods"] if methods is None or m["method"] in methods]
        out += [f"{title}, {d['sim_hours_per_seed']:g} simulated h x seeds {', '.join(map(str, d['seeds']))}, pooled:",
                "", *table(["method", "what it saw there", "episodes / 2 h", "success", "solved", "collisions",
                            "Cat. B", "Cat. C", "timeouts", "extra time s", "makespan s"], "llrrrrrrrrr", rows), ""]
    return "\n".join(out).rstrip()


def blocks() -> dict[Path, dict[str, str]]:
    """Document -> marker name -> its generated block."""
    return {README: {"headline": headline_table()},
            RESULTS_PAGE: {"results": shipped_table("../"), "across-seeds": across_seeds("../"),
                           "comparison": comparison_rows()},
            CARD: {"training": training_table(), "results": card_tables(), "time-to-quality": time_to_quality(),
                   "across-seeds": across_seeds()},
            LONG_CARD: {"results": comparison_rows(LONG_METHODS)},
            COMPARISON: {"tables": comparison_rows()}}


def rendered(path: Path, parts: dict[str, str]) -> str:
    """``path`` with its blocks replaced by ``parts``."""
    return splice_all(path, parts, TOOL)


def documents() -> dict[Path, str]:
    return {path: rendered(path, parts) for path, parts in blocks().items()}


def preview() -> str:
    return "\n".join(f"## {path.relative_to(ROOT)}\n\n" + "\n\n".join(parts.values()) + "\n"
                     for path, parts in blocks().items())
