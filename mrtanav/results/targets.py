"""Targets: a metric, a comparison and a bound, judged by one rule (:meth:`Target.meets`).

Every target set of the project is defined here, once:

* :data:`PAPER_LEVEL`: "the paper's level", its Table 3 row of its own method
  (``mrtanav.eval.paper_table``): TAI >= 0.926, collisions <= 8.955% **and** time-outs <= 0.746%.
  The time-outs are part of it because a policy that only waits has no collisions and a TAI of 1:
  without them, doing nothing would reach the paper's level. Until issue 32 the model card's
  ``time_to_paper_level`` (``tools/ship_policy.py``) left the time-outs out while the sweep report
  included them; both now read this definition (the shipped policy's first quick evaluation at
  this level is the same, iteration 310, either way).
* :data:`ACCEPTANCE_TARGETS`: the project's targets for the shipped policy on ``paper-test``
  (model card), including a throughput strictly above Fan et al.'s 425 episodes / 2 h (the best
  published throughput: equalling it is not beating it, so ``>`` is strict).
* :data:`SWEEP_TARGETS`: the sweep report's default ``quality.targets``, the acceptance targets
  without the throughput one (the committed sweep reports were made with these rules, and
  ``mrtanav sweep-report --carry`` only carries a report made with the same rules).
* :data:`ANY_N_TARGETS` (issue 12) and :data:`WORLD_TARGETS` (issue 13): per scenario.

``meets`` is strict for ``>`` and ``<`` and inclusive for ``>=`` and ``<=``; a missing or
non-finite value meets nothing.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from mrtanav.eval.paper_table import PAPER_TABLE3

OPS = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt}


@dataclass(frozen=True)
class Target:
    """``metric op value``, e.g. ``Target("tai", ">=", 0.99)``."""

    metric: str
    op: str
    value: float

    def __post_init__(self) -> None:
        if self.op not in OPS:
            raise ValueError(f"target {self.metric}: op {self.op!r} is not one of {list(OPS)}")

    def meets(self, value: float | None) -> bool:
        """``value op bound``; None or NaN meets nothing."""
        if value is None:
            return False
        x = float(value)
        return math.isfinite(x) and bool(OPS[self.op](x, self.value))

    @property
    def higher_is_better(self) -> bool:
        return self.op in (">=", ">")

    def worst(self, values: Iterable[float]) -> float:
        """The value furthest from meeting the target (the lowest for ``>=``/``>``)."""
        return min(values) if self.higher_is_better else max(values)

    def bound(self) -> str:
        """The requirement as the tables print it: ``>= 97%`` (rates), ``<= 2%`` (percentages),
        ``<= 1.2x`` (ratios), ``>= 0.99``."""
        if self.metric in ("success_rate", "solved_rate"):
            return f"{self.op} {100 * self.value:g}%"
        unit = "%" if self.metric.endswith("_pct") else "x" if self.metric.startswith("makespan_vs_") else ""
        return f"{self.op} {self.value:g}{unit}"

    def pair(self) -> list[Any]:
        """``[op, value]``: the form sweep specs and reports store."""
        return [self.op, self.value]


Targets = tuple[Target, ...]


def targets_from_rules(rules: Mapping[str, Any]) -> Targets:
    """Targets from ``{metric: (op, value)}`` (a sweep spec's ``quality`` entry)."""
    return tuple(Target(k, str(v[0]), float(v[1])) for k, v in rules.items())


def rules_of(targets: Iterable[Target]) -> dict[str, tuple[str, float]]:
    """``{metric: (op, value)}``: the inverse of :func:`targets_from_rules`."""
    return {t.metric: (t.op, t.value) for t in targets}


def meets_all(row: Mapping[str, Any], targets: Iterable[Target]) -> bool:
    """Every target holds on ``row``; a metric the row lacks (a quick_eval.csv row written before
    that metric existed) or leaves empty does not."""
    return all(t.metric in row and row[t.metric] not in (None, "") and t.meets(float(row[t.metric]))
               for t in targets)


def first_met(rows: Iterable[Mapping[str, Any]], targets: Iterable[Target]) -> Mapping[str, Any] | None:
    """The first row (in order) that meets every target, or None."""
    targets = tuple(targets)
    return next((r for r in rows if meets_all(r, targets)), None)


def verdict(ok: bool | None, emphasis: bool = True) -> str:
    """``met``, ``missed`` (bold with ``emphasis``) or, for None (nothing to judge), ``not run yet``."""
    if ok is None:
        return "not run yet"
    return "met" if ok else ("**missed**" if emphasis else "missed")


_PAPER = PAPER_TABLE3["paper: ours (Elfakharany & Ismail)"]
PAPER_LEVEL: Targets = (Target("tai", ">=", _PAPER["tai"]), Target("collision_pct", "<=", _PAPER["collision_pct"]),
                        Target("timeout_pct", "<=", _PAPER["timeout_pct"]))
ACCEPTANCE_TARGETS: Targets = (
    Target("collision_pct", "<=", 2.0), Target("category_b_pct", "<=", 1.0), Target("timeout_pct", "<=", 0.5),
    Target("tai", ">=", 0.99), Target("success_rate", ">=", 0.97),
    Target("episodes_per_2h", ">", float(PAPER_TABLE3["paper: Fan et al."]["episodes_per_2h"])))
SWEEP_TARGETS: Targets = tuple(t for t in ACCEPTANCE_TARGETS if t.metric != "episodes_per_2h")


def _scenario_targets(success: float, collisions: float | None, tai: float | None, last: Target | None) -> Targets:
    out = [Target("success_rate", ">=", success)]
    if collisions is not None:
        out.append(Target("collision_pct", "<=", collisions))
    if tai is not None:
        out.append(Target("tai", ">=", tai))
    return tuple(out + ([last] if last is not None else []))


def _any_n(success: float, collisions: float, tai: float, makespan: float) -> Targets:
    return _scenario_targets(success, collisions, tai, Target("makespan_vs_hungarian-orca", "<=", makespan))


# the complex worlds of the robustness table, in the Makefile's order (each also run as <world>-realistic)
PLAIN_WORLDS = tuple(f"{w}-{n}" for w in ("clutter", "movers", "warehouse") for n in (2, 4, 8)) + ("stage2", "dynamic")
# the protocol tables' rows (the Makefile's SCALE_ROWS and WORLD_ROWS): the any-N rows, then every world and its
# -realistic variant
SCALE_ROWS = ("paper-test", "scale-4", "scale-8", "dense-4", "dense-8", "scale-16", "scale-32")
WORLD_ROWS = tuple(f"{w}{r}" for w in PLAIN_WORLDS for r in ("", "-realistic"))
# issue 12: the any-n policy on the scale benchmark (makespan relative to hungarian-orca's)
ANY_N_TARGETS: dict[str, Targets] = {
    "paper-test": _any_n(0.995, 0.5, 0.99, 1.2), "scale-4": _any_n(0.98, 1.5, 0.98, 1.2),
    "scale-8": _any_n(0.98, 1.5, 0.98, 1.2), "dense-4": _any_n(0.95, 3.0, 0.97, 1.3),
    "dense-8": _any_n(0.95, 3.0, 0.97, 1.3), "scale-16": _any_n(0.95, 3.0, 0.97, 1.3),
    "scale-32": _any_n(0.90, 5.0, 0.95, 1.3)}
# issue 13: the shipped worlds policy on the robustness table
WORLD_TARGETS: dict[str, Targets] = {
    "clutter-4": _scenario_targets(0.95, 3.0, 0.97, None), "movers-4": _scenario_targets(0.95, 3.0, 0.97, None),
    "warehouse-4": _scenario_targets(0.90, None, None, Target("timeout_pct", "<=", 5.0))}


def _expert(solved: float, makespan: float, movers: bool = False) -> Targets:
    crash = Target("collision_pct", "<=", 1.0) if movers else Target("category_ab_pct", "<=", 0.0)
    return (Target("solved_rate", ">=", solved), crash, Target("makespan_vs_hungarian-orca", "<=", makespan))


# issue 33: the privileged planner ``expert`` (category_ab_pct: episodes whose collision is with static
# geometry or a parked robot, categories A and B; rows with movers: every collision, <= 1% of episodes)
EXPERT_TARGETS: dict[str, Targets] = {
    **{s: _expert(0.99, 1.1) for s in ("paper-test", "scale-4", "scale-8", "dense-4")},
    **{s: _expert(0.97, 1.2) for s in ("scale-16", "scale-32", "dense-8")},
    **{s: _expert(0.95, 1.2, movers=s.startswith(("movers", "dynamic"))) for s in WORLD_ROWS}}



def _distil(plain: float, shielded: float, success: float, makespan: float) -> dict[str, Targets]:
    """Issue 36's row: episodes solved unshielded / behind the shield, robot success and makespan
    against ``hungarian-orca``'s, each judged on the pooled test evaluations of the shipped seed."""
    rest = (Target("success_rate", ">=", success), Target("makespan_vs_hungarian-orca", "<=", makespan))
    return {"plain": (Target("solved_rate", ">=", plain), *rest),
            "shield": (Target("solved_rate", ">=", shielded), *rest)}


# issue 36: the distilled any-n, unshielded ("plain") and behind the action shield ("shield"); every row also asks
# for at least the best baseline's solved share (judged where the card is made)
DISTIL_TARGETS: dict[str, dict[str, Targets]] = {
    "paper-test": _distil(0.995, 0.995, 0.995, 1.2),
    **{s: _distil(0.95, 0.97, 0.99, 1.2) for s in ("scale-4", "scale-8", "dense-4")},
    **{s: _distil(0.90, 0.95, 0.98, 1.3) for s in ("dense-8", "scale-16", "scale-32")},
    **{s: _distil(0.80, 0.90, 0.95, 1.3) for s in ("scale-64", "scale-128")},
    **{s: _distil(0.90, 0.95, 0.97, 1.3) for s in WORLD_ROWS}}
