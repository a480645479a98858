"""Wall time of ``mrtanav eval`` for the paper's 2 simulated hours, per policy (prints JSON).

    python benchmarks/eval_speed.py [--policies random pretrained long-hungarian hungarian-orca]
                                    [--sim-hours 2] [--envs 32] [--repeats 3] [--threads 2] [--out FILE]

Times the protocol alone and the whole evaluation (protocol + metrics + files + figures + report)
for each policy; the policies are interleaved within each repeat (so that a slow moment of the
machine hits all of them) and each figure is the median over ``repeats`` runs with seeds 0, 1, ...
Targets (issue "speed where users wait"): ``pretrained`` <= 6 s of protocol and <= 10 s in all.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time

import torch

from mrtanav.eval.run import evaluate
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc

TARGETS = {"pretrained": {"protocol_s": 6.0, "total_s": 10.0}}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policies", nargs="+", default=["random", "pretrained", "long-hungarian", "hungarian-orca"])
    p.add_argument("--scenario", default="paper-test")
    p.add_argument("--sim-hours", type=float, default=2.0)
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", help="also write the JSON here")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    tune_malloc()
    runs = {spec: {"total_s": [], "protocol_s": [], "episodes": []} for spec in args.policies}
    for r in range(args.repeats):
        for spec in args.policies:
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                res = evaluate(spec, args.scenario, args.sim_hours, out, num_envs=args.envs, seed=r)
                runs[spec]["total_s"].append(round(time.perf_counter() - t0, 2))
            runs[spec]["protocol_s"].append(round(res["wall_s"], 2))
            runs[spec]["episodes"].append(res["episodes"])
    results = []
    for spec, v in runs.items():
        row = {"policy": spec, "median_protocol_s": round(statistics.median(v["protocol_s"]), 2),
               "median_total_s": round(statistics.median(v["total_s"]), 2),
               "median_outputs_s": round(statistics.median(t - q for t, q in zip(v["total_s"], v["protocol_s"])), 2),
               **{f"runs_{k}": x for k, x in v.items()}}
        if spec in TARGETS:
            row["targets_s"] = TARGETS[spec]
            row["meets_targets"] = (row["median_protocol_s"] <= TARGETS[spec]["protocol_s"]
                                    and row["median_total_s"] <= TARGETS[spec]["total_s"])
        results.append(row)
    report = {"benchmark": "eval_speed", "scenario": args.scenario, "sim_hours": args.sim_hours, "envs": args.envs,
              "threads": torch.get_num_threads(), "torch": torch.__version__,
              "cpu": cpu_name(), "repeats": args.repeats, "results": results}
    print(json.dumps(report, indent=1))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
