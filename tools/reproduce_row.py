"""Check that a plain ``mrtanav eval`` reproduces a row of the scale benchmark (prints JSON).

    python tools/reproduce_row.py [--policy any-n-v1] [--scenario scale-16] [--seed 0] [--write]

Runs ``mrtanav eval --policy P --scenario S --sim-hours H --seed K`` (H and the number of
environments are the benchmark's, read from ``docs/results/scale/<S>/summary.json``) and
compares it with P's row in that summary, the row the any-n-v1 model card shows:

* the card's columns (success, collisions, TAI, makespan) against the row's pooled 95% CIs: the
  check. One seed's point estimate is expected inside the pooled three-seed interval, not
  guaranteed: the spread between seeds is part of that interval;
* extra time and distance against their CIs too, reported but not part of the check (they are
  not in the card's row);
* every metric against the comparison's own run of that seed (``per_seed`` in the summary): a
  plain eval should give exactly the same numbers.

``--write`` keeps the record as ``docs/results/scale/reproduce-<S>-seed<K>.json`` (the model card
quotes it; ``tools/any_n_v1_card.py``). Exit status 1 when a metric falls outside its interval.
Takes about 5 min for ``scale-16`` on the 2-core CPU (``make reproduce-scale``). The work is
``mrtanav.results.reproduce``.
"""

from __future__ import annotations

import argparse
import json
import sys

from mrtanav.results import reproduce


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", default="any-n-v1")
    p.add_argument("--scenario", default="scale-16")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--write", action="store_true", help="keep the record in docs/results/scale/")
    args = p.parse_args(argv)
    try:
        row, summary = reproduce.card_row(args.policy, args.scenario)
    except ValueError as err:
        raise SystemExit(f"error: {err}") from None
    from mrtanav.eval.run import evaluate

    result = evaluate(args.policy, args.scenario, summary["sim_hours_per_seed"], None,
                      num_envs=summary["num_envs"], seed=args.seed)
    rec = reproduce.record(args.policy, args.scenario, args.seed, result, row, summary)
    print(json.dumps(rec, indent=2))
    if args.write:
        from mrtanav.utils.files import write_json

        write_json(reproduce.SCALE / f"reproduce-{args.scenario}-seed{args.seed}.json", rec)
    return 0 if rec["all_inside"] else 1


if __name__ == "__main__":
    sys.exit(main())
