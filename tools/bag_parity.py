"""Bag replay parity (issue 14's target): record simulator episodes as ROS 2 bags, replay them through
the deployment core with the exported ONNX graph, count commands equal to the simulator's.

    python tools/bag_parity.py [--episodes 20] [--seed 7]     # prints JSON
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import torch

from mrtanav.deploy.bags import record_bag, replay_bag
from mrtanav.deploy.controller import onnx_actor
from mrtanav.deploy.export import export

CASES = (("pretrained", "paper-test"), ("any-n-v1", "scale-4"))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=7)
    args = p.parse_args()
    torch.set_num_threads(1)
    rows = []
    with tempfile.TemporaryDirectory() as td:
        for spec, scen in CASES:
            onnx, bag = Path(td) / f"{spec}.onnx", Path(td) / f"{spec}-bag"
            export(spec, scen, onnx, check=0)
            rec = record_bag(spec, scen, bag, episodes=args.episodes, seed=args.seed)
            cmds = [r for r in replay_bag(bag, scen, onnx_actor(str(onnx))) if "recorded" in r]
            same = sum(abs(r["v"] - r["recorded"][0]) < 1e-9 and abs(r["w"] - r["recorded"][1]) < 1e-9 for r in cmds)
            rows.append({"policy": spec, "scenario": scen, "robots": rec["robots"], "episodes": rec["episodes"],
                         "commands": len(cmds), "identical": same})
    print(json.dumps({"tool": "bag_parity", "seed": args.seed, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
