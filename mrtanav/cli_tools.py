"""Handlers of ``mrtanav play``, ``export`` and ``replay`` (the parser is in :mod:`mrtanav.cli`)."""

from __future__ import annotations

import argparse
from pathlib import Path


def play(args: argparse.Namespace) -> int:
    from mrtanav.eval.play import play
    from mrtanav.policies.registry import load_baseline_config
    from mrtanav.train.trainer import resolve_device

    res = play(args.policy, args.scenario, args.out, episodes=args.episodes, seed=args.seed, fps=args.fps,
               lidar=args.lidar, size_px=args.size, device=resolve_device(args.device),
               baselines=load_baseline_config(args.baseline_config), progress=not args.quiet)
    print(f"{res['policy']} on {res['scenario']}: {res['episodes']} episodes ({', '.join(res['outcomes'])}), "
          f"{res['frames']} frames at {res['fps']} fps in {res['out']}")
    return 0


def export(args: argparse.Namespace) -> int:
    from mrtanav.deploy.export import export, main_record

    print(main_record(export(args.policy, args.scenario, args.out, check=args.check, seed=args.seed)))
    print(f"graph in {args.out}; inputs, outputs and parity in {args.out}.json")
    return 0


def replay(args: argparse.Namespace) -> int:
    import csv

    from mrtanav.deploy.bags import replay_bag
    from mrtanav.deploy.controller import onnx_actor
    from mrtanav.utils.files import atomic_write

    if not str(args.policy).endswith(".onnx") or not Path(args.policy).is_file():
        raise ValueError(f"--policy must be an exported graph FILE.onnx (mrtanav export), got {args.policy!r}")
    if not Path(args.bag).exists():
        raise ValueError(f"no such bag {args.bag!r}")
    rows = replay_bag(args.bag, args.scenario, onnx_actor(args.policy), timeout_s=args.timeout)

    def write(fh) -> None:  # noqa: ANN001
        w = csv.writer(fh)
        w.writerow(["stamp_ns", "robot", "v", "w", "claimed_goal", "stale", "recorded_v", "recorded_w"])
        for r in rows:
            rec = r.get("recorded", ("", ""))
            w.writerow([r["stamp_ns"], r["robot"], r["v"], r["w"], r["claimed"], r["stale"], *rec])
    atomic_write(Path(args.out), write, newline="")
    rec = [r for r in rows if "recorded" in r]
    same = sum(abs(r["v"] - r["recorded"][0]) < 1e-9 and abs(r["w"] - r["recorded"][1]) < 1e-9 for r in rec)
    note = f"; equal to the bag's cmd_vel: {same} of {len(rec)}" if rec else ""
    print(f"{len(rows)} commands{note}; written to {args.out}")
    return 0
