"""The recipe from scratch over training seeds (``docs/results/seeds/report.json``, ``make seeds``):
the block of the README and the model card (``tools/results_tables.py``)."""

from __future__ import annotations

from typing import Any

from mrtanav.results.markdown import NA, table
from mrtanav.results.paths import RESULTS
from mrtanav.results.records import read_json

SEEDS = RESULTS / "seeds" / "report.json"
COLUMN_NAMES = {"success_rate": "success", "solved_rate": "solved", "collision_pct": "collisions",
                "category_b_pct": "Cat. B", "timeout_pct": "timeouts", "tai": "TAI",
                "episodes_per_2h": "episodes / 2 h"}


def _cell(k: str, a: dict | None) -> str:
    if a is None:  # a column the report was written without
        return NA
    f = {"success_rate": lambda v: f"{100 * v:.1f}%", "solved_rate": lambda v: f"{100 * v:.1f}%",
         "tai": lambda v: f"{v:.3f}", "episodes_per_2h": lambda v: f"{v:.0f}"}.get(k, lambda v: f"{v:.2f}%")
    return f(a["iqm"]) + ("" if a["ci95"] is None else f" [{f(a['ci95'][0])}, {f(a['ci95'][1])}]")


def _time_lines(s: dict[str, Any]) -> list[str]:
    out = []
    for key, what in (("time_to_paper_level", "the paper's level"), ("time_to_targets", "all our targets")):
        t = s["time_to_quality"][key]
        med = "" if t["median_wall_time_s"] is None else (
            f": median {t['median_wall_time_s'] / 60:.1f} min of training ({t['median_robot_steps'] / 1e6:.2f}M "
            "robot-steps)")
        each = ", ".join(f"{p['seed']}: " + ("-" if p[key] is None else f"{p[key]['wall_time_s'] / 60:.1f}")
                         for p in s["per_seed"])
        out.append(f"* Time to {what} (quick evaluations, validation seed 12345): reached by {t['reached']} of "
                   f"{t['of']} seeds{med}; per seed, min: {each}.")
    return out


def across_seeds(up: str = "../../") -> str:
    """The block; ``up``: the way from the document to the repository root, for its links."""
    if not SEEDS.is_file():
        return ("*Pending*: `make seeds` (the recipe from scratch, 5 training seeds) has not written "
                "`docs/results/seeds/report.json` yet.")
    rep = read_json(SEEDS)
    s = rep["settings"][0]
    n, total = len(s["per_seed"]), s["trials"]
    out = [f"`sweeps/pretrained-seeds.yaml` via `make seeds`: the `pretrained` recipe from scratch, {n} of {total} "
           f"training seeds finished (seeds {', '.join(map(str, s['seeds'])) or 'none'}). Each seed: "
           f"{rep['final_sim_hours']:g} simulated h x test seeds {rep['final_seeds']} per scenario. Interquartile "
           f"mean across seeds with its 95% stratified-bootstrap CI ([docs/sweeps.md]({up}docs/sweeps.md); "
           f"per-seed rows in [docs/results/seeds/report.md]({up}docs/results/seeds/report.md)).", ""]
    if not n:
        return "\n".join(out).rstrip()
    cols = list(COLUMN_NAMES)
    rows = [[f"`{sc}`", *(_cell(k, s["across_seeds"].get(k, {}).get(sc)) for k in cols),
             f"{s['meeting_targets'][sc]} of {n}"] for sc in rep["final_scenarios"]]
    out += table(["scenario", *(COLUMN_NAMES[k] for k in cols), "seeds meeting every target"],
                 "l" + "r" * (len(cols) + 1), rows)
    out += ["", *_time_lines(s)]
    placed = ", ".join(f"{p['seed']}: {p['threads']} thread(s), "
                       f"{p['max_concurrent'] or 'as many as resources allow'} trial(s) at once"
                       if "threads" in p else f"{p['seed']}: not recorded" for p in s["per_seed"])
    out.append(f"* Placement of each seed's training (wall times depend on it, robot-steps do not): {placed}. "
               f"Legs and load: [docs/results/seeds/legs.md]({up}docs/results/seeds/legs.md).")
    return "\n".join(out)
