"""Success against actuation latency and lidar noise, for learned policies and ORCA (prints JSON).

    python tools/sensitivity.py [--world clutter-4] [--policies any-n-v1 hungarian-orca]
                                [--sim-hours 0.5] [--seeds 0] [--out docs/results/worlds] [--jobs 2]

Each point is an evaluation of the world with one real-robot effect changed from the plain world:
``realism.latency_steps`` in 0..3 control periods, or ``lidar.noise_std`` in 0.01..0.05 m (test
seeds, argmax). Writes ``sensitivity.json`` (every point: success, collisions, episodes) and
``sensitivity.png`` (two panels) into ``--out``. ORCA reads privileged state, not the lidar, so
the lidar noise changes nothing for it: the flat line says so.

Each finished point is kept in ``--out/sensitivity-points/`` (one JSON file per point, named by
its policy, effect, value, seed and budget): a stopped run started again reads those back and
runs only the rest. ``--jobs J`` runs the points in J processes (one torch thread each; with one
job the points run in this process at its thread count, as before). The work is
``mrtanav.results.sensitivity``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mrtanav.results import sensitivity
from mrtanav.results.paths import RESULTS
from mrtanav.utils.files import write_json


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="clutter-4")
    p.add_argument("--policies", nargs="+", default=["any-n-v1", "hungarian-orca"])
    p.add_argument("--sim-hours", type=float, default=0.5)
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--out", default=str(RESULTS / "worlds"))
    p.add_argument("--jobs", type=int, default=1, help="points run in this many processes")
    args = p.parse_args()
    out = Path(args.out)
    points = sensitivity.run_points([(pol, args.world, key, v, args.sim_hours, s) for pol in args.policies
                                     for key, values in sensitivity.SWEEPS.items() for v in values
                                     for s in args.seeds], out, args.jobs)
    write_json(out / "sensitivity.json", {"world": args.world, "sim_hours_per_point": args.sim_hours,
                                          "seeds": args.seeds, "points": points})
    sensitivity.figure(points, out / "sensitivity.png")
    print(json.dumps({"points": len(points), "out": str(out)}))


if __name__ == "__main__":
    main()
