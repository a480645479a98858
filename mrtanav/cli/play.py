"""``mrtanav play``: a GIF or MP4 of a policy's episodes (the whole world, lidar optional)."""

from __future__ import annotations

import argparse

from mrtanav.cli.common import (
    POLICY_HELP,
    add_baseline_config,
    add_common,
    add_device,
    add_seed,
    int_in_range,
    nonempty,
    scenario_arg,
)


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``play`` command and its options."""
    v = subparsers.add_parser("play", help="write a GIF or MP4 of a policy's episodes (the whole world, lidar "
                              "optional)")
    v.add_argument("--policy", required=True, type=nonempty("--policy"), help="as for eval: " + POLICY_HELP)
    v.add_argument("--scenario", type=scenario_arg, default="paper-test", help="scenario (default paper-test)")
    v.add_argument("--out", required=True, help="the video file: NAME.gif (Pillow) or NAME.mp4 (imageio-ffmpeg)")
    v.add_argument("--episodes", type=int_in_range("--episodes", 1, 100), default=3,
                   help="episodes to play, 1..100 (default 3)")
    add_seed(v, "seed of the goals, starts and noise (default 0)")
    v.add_argument("--fps", type=int_in_range("--fps", 1, 60), default=10, help="frames per second (default 10: "
                   "the control rate of 5 Hz played twice as fast)")
    v.add_argument("--lidar", action="store_true", help="draw every robot's lidar returns")
    v.add_argument("--size", type=int_in_range("--size", 64, 4096), default=480,
                   help="frame size in pixels, 64..4096 (default 480)")
    add_device(v, "where the policy runs")
    add_baseline_config(v, "fan / orca / +shield settings")
    add_common(v)
    v.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Play the episodes and write the video."""
    from mrtanav.eval.play import FORMATS, play
    from mrtanav.policies.registry import load_baseline_config
    from mrtanav.utils.device import resolve_device
    from mrtanav.utils.files import check_out_file

    check_out_file(args.out, "--out", FORMATS)  # before any work: a folder, a long name, no write access
    res = play(args.policy, args.scenario, args.out, episodes=args.episodes, seed=args.seed, fps=args.fps,
               lidar=args.lidar, size_px=args.size, device=resolve_device(args.device),
               baselines=load_baseline_config(args.baseline_config), progress=not args.quiet)
    print(f"{res['policy']} on {res['scenario']}: {res['episodes']} episodes ({', '.join(res['outcomes'])}), "
          f"{res['frames']} frames at {res['fps']} fps in {res['out']}")
    return 0
