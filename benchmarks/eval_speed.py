"""Wall time of ``mrtanav eval`` for the paper's 2 simulated hours (prints JSON).

    python benchmarks/eval_speed.py [--policy random] [--sim-hours 2] [--envs 32] [--repeats 3]

Times the protocol alone and the whole evaluation (protocol + metrics + files + figures + report);
medians over ``repeats`` runs. Target: <= 10 s for 2 simulated hours of the random policy.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time

import torch

from mrtanav.eval.run import evaluate
from mrtanav.utils.perf import tune_malloc


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", default="random")
    p.add_argument("--scenario", default="paper-test")
    p.add_argument("--sim-hours", type=float, default=2.0)
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    tune_malloc()
    total, protocol, episodes = [], [], []
    for r in range(args.repeats):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            res = evaluate(args.policy, args.scenario, args.sim_hours, out, num_envs=args.envs, seed=r)
            total.append(time.perf_counter() - t0)
        protocol.append(res["wall_s"])
        episodes.append(res["episodes"])
    print(json.dumps({"benchmark": "eval_speed", "policy": args.policy, "scenario": args.scenario,
                      "sim_hours": args.sim_hours, "envs": args.envs, "threads": torch.get_num_threads(),
                      "repeats": args.repeats, "median_total_s": round(statistics.median(total), 2),
                      "median_protocol_s": round(statistics.median(protocol), 2),
                      "total_s": [round(t, 2) for t in total], "episodes": episodes,
                      "target_s": 10.0, "meets_target": statistics.median(total) <= 10.0}, indent=2))


if __name__ == "__main__":
    main()
