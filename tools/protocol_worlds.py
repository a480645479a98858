"""Does the evaluation protocol depend on the number of parallel worlds B? (prints JSON)

    python tools/protocol_worlds.py [--policy nearest-goal] [--scenario paper-test] [--sim-hours 2]
                                         [--worlds 8 64] [--seeds 0 1 ... 15] [--threads 1] [--out FILE]

Runs the protocol for every seed with each B and reports, per B, the success rate of every seed,
their mean and its standard error: with the one-world timeline (``eval.sequences``) the means
agree within sampling noise. ``nearest-goal`` on ``paper-test`` is the sensitive case: its Category
B crashes repeat a goal pair up to E_g = 5 times, and the earlier rule (each world counts its share
of the budget) cut those repeats short when B was large. The work is ``mrtanav.results.protocol_worlds``.
"""

from __future__ import annotations

import argparse
import json

import torch

from mrtanav.results.protocol_worlds import worlds_study
from mrtanav.utils.files import write_json


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", default="nearest-goal")
    p.add_argument("--scenario", default="paper-test")
    p.add_argument("--sim-hours", type=float, default=2.0)
    p.add_argument("--worlds", type=int, nargs="+", default=[8, 64])
    p.add_argument("--seeds", type=int, nargs="+", default=list(range(16)))
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default=None)
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    result = worlds_study(args.policy, args.scenario, args.sim_hours, args.worlds, args.seeds)
    print(json.dumps(result, indent=2))
    if args.out:
        write_json(args.out, result)


if __name__ == "__main__":
    main()
