"""``mrtanav sweep``: train every setting x seed of a spec on Ray Tune."""

from __future__ import annotations

import argparse

from mrtanav.cli.common import SEEDS, add_common


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``sweep`` command and its options."""
    w = subparsers.add_parser("sweep", help="train every setting x seed of a spec on Ray Tune (pip install "
                              "'mrtanav[ray]')")
    w.add_argument("spec", help="the sweep spec (YAML: recipe or config, seeds, grid/search, score, final; "
                   "docs/sweeps.md)")
    w.add_argument("--out", required=True, help="the sweep folder: sweep.yaml, trials/<id>/ run folders, ray/")
    w.add_argument("--address", default=None, help="join this Ray cluster (e.g. ray://head:10001 or auto); "
                   "default: start Ray on this machine")
    w.add_argument("--resume", action="store_true", help="continue the sweep in --out: finished trials are kept, "
                   "the others continue from their checkpoints")
    w.add_argument("--seeds", type=SEEDS, nargs="+", default=None, metavar="SEED",
                   help="run only these of the spec's training seeds (e.g. the ones a lost sweep folder had not "
                   "finished; sweep-report --carry keeps the others)")
    add_common(w)
    w.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the sweep: 0 when every trial finished or was stopped by its scheduler, 130 when interrupted."""
    from mrtanav.sweep.runner import run_sweep
    from mrtanav.utils.files import check_out_path

    check_out_path(args.out, "--out", "folder")  # before Ray starts: a file in the way, a long name, no write access
    try:
        states = run_sweep(args.spec, args.out, address=args.address, resume=args.resume, quiet=args.quiet,
                           seeds=args.seeds)
    except KeyboardInterrupt:
        only = "" if args.seeds is None else " --seeds " + " ".join(map(str, args.seeds))
        print(f"sweep interrupted; continue with: mrtanav sweep {args.spec} --out {args.out}{only} --resume")
        return 130
    return 0 if all(v in ("finished", "stopped") for v in states.values()) else 1
