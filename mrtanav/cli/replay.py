"""``mrtanav replay``: the deployment core on a ROS 2 bag (scan, odom, goals), its commands to a CSV."""

from __future__ import annotations

import argparse
from pathlib import Path

from mrtanav.cli.common import add_common, nonempty, scenario_arg, seconds_for


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``replay`` command and its options."""
    r = subparsers.add_parser("replay", help="run the deployment core on a ROS 2 bag (scan, odom, goals); write its "
                              "commands")
    r.add_argument("bag", help="a ROS 2 bag folder (sensor_msgs/LaserScan on /tb3_<i>/scan, nav_msgs/Odometry on "
                   "/tb3_<i>/odom, geometry_msgs/PoseArray on /goals; database files at most 1 GiB)")
    r.add_argument("--policy", required=True, type=nonempty("--policy"),
                   help="the exported graph, FILE.onnx (mrtanav export; at most 256 MiB), of the scenario's "
                   "sizes (N, G, q, beams)")
    r.add_argument("--scenario", type=scenario_arg, default="paper-test", help="team size, goals and sensor model")
    r.add_argument("--out", required=True, help="CSV of every robot's command at every scan")
    r.add_argument("--timeout", type=seconds_for("--timeout"), default=0.5,
                   help="inputs older than this (s) stop the robot")
    r.add_argument("--shield", action="store_true",
                   help="apply the action shield (docs/shield.md) as the simulator's <policy>+shield does, from "
                   "each robot's own observation and the graph's logits (MRTA graphs only); the CSV's shielded "
                   "column says where it replaced the policy's choice")
    add_common(r)
    r.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Replay the bag through the exported graph and write every command."""
    import csv

    from mrtanav.deploy.bagfile import check_bag_folder
    from mrtanav.deploy.bags import replay_bag
    from mrtanav.deploy.controller import onnx_actor
    from mrtanav.env.config import load_scenario
    from mrtanav.utils.files import atomic_write, check_out_file, check_out_folder

    check_out_file(args.out, "--out")  # before any work: a folder, a long name, no write access
    if not str(args.policy).endswith(".onnx") or not Path(args.policy).is_file():
        raise ValueError(f"--policy must be an exported graph FILE.onnx (mrtanav export), got {args.policy!r}")
    check_bag_folder(args.bag)  # a file, an empty folder, a bad metadata.yaml, missing or oversized databases
    scen = load_scenario(args.scenario)
    actor = onnx_actor(args.policy, scen)  # a garbage, truncated or oversized graph, or one of another model
    check_out_folder(Path(args.out).absolute().parent, "--out")  # a missing folder is created
    rows = replay_bag(args.bag, scen, actor, timeout_s=args.timeout, shield=args.shield)

    def write(fh) -> None:  # noqa: ANN001
        w = csv.writer(fh)
        w.writerow(["stamp_ns", "robot", "v", "w", "claimed_goal", "stale", "recorded_v", "recorded_w", "shielded"])
        for r in rows:
            rec = r.get("recorded", ("", ""))
            shielded = int(r["shielded"]) if args.shield else ""  # empty: no shield ran
            w.writerow([r["stamp_ns"], r["robot"], r["v"], r["w"], r["claimed"], r["stale"], *rec, shielded])
    atomic_write(Path(args.out), write, newline="")
    rec = [r for r in rows if "recorded" in r]
    same = sum(abs(r["v"] - r["recorded"][0]) < 1e-9 and abs(r["w"] - r["recorded"][1]) < 1e-9 for r in rec)
    note = f"; equal to the bag's cmd_vel: {same} of {len(rec)}" if rec else ""
    if args.shield:
        note += f"; the shield replaced the policy's choice in {sum(r['shielded'] for r in rows)}"
    print(f"{len(rows)} commands{note}; written to {args.out}")
    return 0
