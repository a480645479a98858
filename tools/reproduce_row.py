"""Check that a plain ``mrtanav eval`` reproduces a row of the scale benchmark (prints JSON).

    python tools/reproduce_row.py [--policy any-n] [--scenario scale-16] [--seed 0] [--write]

Runs ``mrtanav eval --policy P --scenario S --sim-hours H --seed K`` (H and the number of
environments are the benchmark's, read from ``docs/results/scale/<S>/summary.json``) and
compares it with P's row in that summary, the row the any-n model card shows:

* the card's columns (success, collisions, TAI, makespan) against the row's pooled 95% CIs: the
  check. One seed's point estimate is expected inside the pooled three-seed interval, not
  guaranteed: the spread between seeds is part of that interval;
* extra time and distance against their CIs too, reported but not part of the check (they are
  not in the card's row);
* every metric against the comparison's own run of that seed (``per_seed`` in the summary): a
  plain eval should give exactly the same numbers.

``--write`` keeps the record as ``docs/results/scale/reproduce-<S>-seed<K>.json`` (the model card
quotes it; ``tools/any_n_card.py``). Exit status 1 when a metric falls outside its interval.
Takes about 5 min for ``scale-16`` on the 2-core CPU (``make reproduce-scale``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCALE = ROOT / "docs" / "results" / "scale"
METRICS = ("success_rate", "collision_pct", "tai", "makespan_s")  # the card's columns: the check
EXTRA = ("extra_time_s", "extra_distance_m")  # compared and reported, not checked


def card_row(policy: str, scenario: str) -> tuple[dict, dict]:
    """P's pooled row on ``scenario`` and the summary's settings; a clear error when missing."""
    path = SCALE / scenario / "summary.json"
    if not path.is_file():
        raise SystemExit(f"error: {path.relative_to(ROOT)} not found: run `make scale REFRESH=1` first")
    summary = json.loads(path.read_text(encoding="utf-8"))
    row = next((r for r in summary["methods"] if r["method"] == policy), None)
    if row is None:
        names = ", ".join(r["method"] for r in summary["methods"])
        raise SystemExit(f"error: no row for {policy!r} in {path.relative_to(ROOT)} (methods: {names})")
    return row, summary


def compare(result: dict, row: dict, keys: tuple[str, ...] = METRICS) -> dict[str, dict]:
    """Per metric: the eval's value, the row's pooled value and 95% CI, and whether it lies inside."""
    out = {}
    for k in keys:
        lo, hi = row[f"{k}_ci95"]
        v = result[k]
        out[k] = {"eval": v, "card": row[k], "card_ci95": [lo, hi], "inside": bool(lo <= v <= hi)}
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", default="any-n")
    p.add_argument("--scenario", default="scale-16")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--write", action="store_true", help="keep the record in docs/results/scale/")
    args = p.parse_args(argv)
    row, summary = card_row(args.policy, args.scenario)
    from mrtanav.eval.run import evaluate

    result = evaluate(args.policy, args.scenario, summary["sim_hours_per_seed"], None,
                      num_envs=summary["num_envs"], seed=args.seed)
    checks = compare(result, row)
    own = next((r for r in summary.get("per_seed", {}).get(args.policy, []) if r.get("seed") == args.seed), None)
    keys = METRICS + EXTRA + ("episodes",)
    record = {"command": f"mrtanav eval --policy {args.policy} --scenario {args.scenario} "
                         f"--sim-hours {summary['sim_hours_per_seed']:g} --seed {args.seed}",
              "policy": args.policy, "scenario": args.scenario, "seed": args.seed,
              "episodes": result["episodes"], "card_seeds": summary["seeds"], "metrics": checks,
              "all_inside": all(c["inside"] for c in checks.values()),
              "not_checked": compare(result, row, EXTRA),
              "same_as_comparison_run": None if own is None else all(result[k] == own[k] for k in keys)}
    print(json.dumps(record, indent=2))
    if args.write:
        from mrtanav.utils.files import write_json

        write_json(SCALE / f"reproduce-{args.scenario}-seed{args.seed}.json", record)
    return 0 if record["all_inside"] else 1


if __name__ == "__main__":
    sys.exit(main())
