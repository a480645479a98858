"""The generated block of the action shield's results (``tools/shield_card.py``): issue 34's targets,
each shielded policy judged against the same policy unshielded, row by row.

Sources: the protocol tables ``docs/results/scale/`` (the any-N rows) and ``docs/results/worlds/``
(every complex world, plain and ``-realistic``), to which ``make shield-tables`` adds each policy
of :data:`PAIRS` behind the shield (``compare --add``: the unshielded rows are the tables' own, the
same protocol, 2 simulated h x test seeds 0-2, pooled). While it runs the finished rows are read
(``summary.json`` of each); a row counts once a pair has both its rows. A solved share the table
did not keep (episodes not kept) is 100% - collisions - time-outs
(:func:`~mrtanav.results.records.solved_share`).

The targets (issue 34), judged by :func:`checks`:

* ``zero A+B``: no episode of a shielded policy ends in a Category A or B collision (static
  geometry, a parked robot) on a static row (:data:`STATIC_ROWS`: the empty arenas, clutter,
  warehouse and ``stage2``, plain and ``-realistic``);
* ``C down 80%``: the Category C share of ``any-n-v1`` (the any-N policy of issue 34's day, PPO alone)
  on ``dense-8`` and ``scale-16`` at most a fifth of the unshielded one;
* ``success`` and ``solved`` not lower than unshielded on any row (point estimates); the time-outs
  (where freezing shows) are printed beside them.
"""

from __future__ import annotations

from pathlib import Path

from mrtanav.results.markdown import rate, splice, table
from mrtanav.results.paths import RESULTS
from mrtanav.results.records import FamilyTable, solved_share
from mrtanav.results.targets import SCALE_ROWS, WORLD_ROWS, verdict

TOOL = "tools/shield_card.py"
HERE = RESULTS  # the protocol tables docs/results/scale and docs/results/worlds
README = RESULTS / "shield" / "README.md"
# the policies run with and without the shield: the learned ones of each table and the classical one that collides
PAIRS = {"scale": ("any-n-v1", "any-n", "fan-hungarian"), "worlds": ("any-n-worlds", "fan-hungarian")}
STATIC_ROWS = SCALE_ROWS + tuple(s for s in WORLD_ROWS if not s.startswith(("movers", "dynamic")))
C_ROWS, C_POLICY, C_CUT = ("dense-8", "scale-16"), "any-n-v1", 0.8
Rows = dict[tuple[str, str], dict]


def load_rows(here: Path = HERE) -> tuple[Rows, list[str]]:
    """(scenario, method) -> pooled row of both tables, and the rows where a pair has both its rows."""
    rows: Rows = {}
    done: list[str] = []
    for sub, scenarios in (("scale", SCALE_ROWS), ("worlds", WORLD_ROWS)):
        fam = FamilyTable.load_partial(here / sub / "family.json", scenarios)
        if fam is None:
            continue
        for r in fam["rows"]:
            d = dict(r.data)
            rows[(d["scenario"], d["method"])] = d
        done += [s for s in scenarios if s in fam["done"]]
    paired = [s for s in done if any((s, p) in rows and (s, f"{p}+shield") in rows for p in _pairs(s))]
    return rows, paired


def _pairs(scen: str) -> tuple[str, ...]:
    return PAIRS["scale" if scen in SCALE_ROWS else "worlds"]


def checks(rows: Rows) -> list[dict]:
    """Every target of the issue as ``{row, policy, target, value, bound, ok}`` (ok None: not run)."""
    out = []
    for scen in SCALE_ROWS + WORLD_ROWS:
        for p in _pairs(scen):
            off, on = rows.get((scen, p)), rows.get((scen, f"{p}+shield"))
            run = off is not None and on is not None
            found = []  # (target, value, bound, ok)
            if scen in STATIC_ROWS:
                ab = None if on is None else float(on["category_a_pct"]) + float(on["category_b_pct"])
                found.append(("category_ab_pct", ab, "0%", run and ab == 0.0))
            if p == C_POLICY and scen in C_ROWS:
                c_on = None if on is None else float(on["category_c_pct"])
                bound = None if off is None else (1 - C_CUT) * float(off["category_c_pct"])
                found.append(("category_c_pct", c_on, "-" if bound is None else f"<= {rate(bound)}",
                              run and c_on <= bound + 1e-12))
            for metric in ("success_rate", "solved_rate"):
                v = None if on is None else _share(on, metric)
                ref = None if off is None else _share(off, metric)
                found.append((metric, v, "-" if ref is None else f">= {100 * ref:.1f}%", run and v >= ref - 1e-12))
            out += [{"row": scen, "policy": p, "target": t, "value": v, "bound": bd, "ok": ok if run else None}
                    for t, v, bd, ok in found]
    return out


def _share(row: dict, metric: str) -> float:
    return solved_share(row) if metric == "solved_rate" else float(row[metric])


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.1f}%"


def targets_block(here: Path = HERE) -> str:
    rows, done = load_rows(here)
    if not done:
        return "Pending: `make shield-tables` has not added a shielded row yet, so no target is judged here."
    cs = checks(rows)
    cells = []
    for scen in (s for s in SCALE_ROWS + WORLD_ROWS if s in done):
        for p in _pairs(scen):
            off, on = rows.get((scen, p)), rows.get((scen, f"{p}+shield"))
            if off is None or on is None:
                continue
            mine = [c for c in cs if c["row"] == scen and c["policy"] == p]
            ab = float(on["category_a_pct"]) + float(on["category_b_pct"])
            cells.append([f"`{scen}`", f"`{p}`", f"{_pct(solved_share(off))} -> {_pct(solved_share(on))}",
                          f"{_pct(off['success_rate'])} -> {_pct(on['success_rate'])}",
                          f"{rate(float(off['category_a_pct']) + float(off['category_b_pct']))} -> {rate(ab)}",
                          f"{rate(off['category_c_pct'])} -> {rate(on['category_c_pct'])}",
                          f"{rate(off['timeout_pct'])} -> {rate(on['timeout_pct'])}",
                          verdict(all(c["ok"] for c in mine)) + _missed(mine)])
    n_ok, n_run = sum(c["ok"] is True for c in cs), sum(c["ok"] is not None for c in cs)
    todo = [s for s in SCALE_ROWS + WORLD_ROWS if s not in done]
    head = (f"Issue 34's targets, each policy unshielded -> behind the shield, 2 simulated h x test seeds 0-2 "
            f"pooled per row: {n_ok} of {n_run} checks met on the {len(done)} rows finished")
    head += f" (not run yet: {', '.join(todo)})." if todo else "."
    return "\n".join([head, "", *table(
        ["row", "policy", "solved", "robot success", "collisions A+B", "collisions C", "time-outs", "targets"],
        "llrrrrrl", cells), "",
        "Targets: no Category A or B collision behind the shield on the static rows (empty arenas, clutter, "
        "warehouse, `stage2`); `any-n-v1`'s Category C share on `dense-8` and `scale-16` down by at least 80%; "
        "solved and robot success not lower than unshielded on any row. A freezing policy shows up as "
        "time-outs (the column beside)."])


def _missed(mine: list[dict]) -> str:
    names = {"category_ab_pct": "A+B", "category_c_pct": "C", "success_rate": "success", "solved_rate": "solved"}
    bad = [names[c["target"]] for c in mine if c["ok"] is False]
    return f" ({', '.join(bad)})" if bad else ""


def documents() -> dict[Path, str]:
    return {README: splice(README.read_text(encoding="utf-8"), "shield", targets_block(), TOOL, README)}
