"""CLI handlers for staged and repeated training: ``train --recipe``, ``sweep``, ``sweep-report``."""

from __future__ import annotations

import argparse


def train_recipe(args: argparse.Namespace) -> int:
    from mrtanav.eval.periodic import QuickEval
    from mrtanav.train.config import parse_set
    from mrtanav.train.recipe import train_recipe

    if args.recipe is None or args.config is not None:
        raise ValueError("give a training config or --recipe NAME, not both" if args.recipe else
                         "give a training config (e.g. fast) or --recipe NAME (`mrtanav list recipes`)")
    given = [o for o, v in (("--steps", args.steps), ("--init-from", args.init_from),
                            ("--eval-every", args.eval_every or None)) if v is not None]
    if given:
        raise ValueError(f"{given[0]} does not go with --recipe: each stage's budget, weights and quick evaluations "
                         "are in the recipe")
    try:
        rec = train_recipe(args.recipe, args.out, seed=args.seed, resume=args.resume,
                           changes=dict(parse_set(x) for x in args.set), quiet=args.quiet, threads=args.threads,
                           device=args.device, make_hook=lambda folder, e: QuickEval(folder, e.every, e.scenario,
                                                                                     e.sim_hours, num_envs=e.num_envs))
    except KeyboardInterrupt:
        return 130
    print(f"trained recipe {rec['recipe']} ({len(rec['stages'])} stages, {rec['robot_steps']:,} robot-steps in "
          f"{rec['wall_time_s']:.0f} s); policy in {args.out}/policy.safetensors")
    return 0


def sweep(args: argparse.Namespace) -> int:
    from mrtanav.sweep.runner import run_sweep

    try:
        states = run_sweep(args.spec, args.out, address=args.address, resume=args.resume, quiet=args.quiet,
                           seeds=args.seeds)
    except KeyboardInterrupt:
        only = "" if args.seeds is None else " --seeds " + " ".join(map(str, args.seeds))
        print(f"sweep interrupted; continue with: mrtanav sweep {args.spec} --out {args.out}{only} --resume")
        return 130
    return 0 if all(v in ("finished", "stopped") for v in states.values()) else 1


def sweep_report(args: argparse.Namespace) -> int:
    from mrtanav.sweep.report import write_report

    rep = write_report(args.dir, args.out, metric=args.metric, carry=args.carry)
    dest = args.out or f"{args.dir}/report"
    for s in rep["settings"]:
        sc = rep["final_scenarios"]
        print(f"setting {s['index']} ({s['label']}): {len(s['per_seed'])} of {s['trials']} seeds finished; "
              + "; ".join(f"{x}: {s['meeting_targets'][x]} meet the targets" for x in sc) if s["per_seed"] else
              f"setting {s['index']} ({s['label']}): no seed finished yet")
    print(f"report in {dest}/report.md (report.json, curves.png, profiles.png)")
    return 0


def add_parsers(sub: argparse._SubParsersAction, common) -> None:  # noqa: ANN001
    """The ``sweep`` and ``sweep-report`` commands."""
    w = sub.add_parser("sweep", help="train every setting x seed of a spec on Ray Tune (pip install 'mrtanav[ray]')")
    w.add_argument("spec", help="the sweep spec (YAML: recipe or config, seeds, grid/search, score, final; "
                   "docs/sweeps.md)")
    w.add_argument("--out", required=True, help="the sweep folder: sweep.yaml, trials/<id>/ run folders, ray/")
    w.add_argument("--address", default=None, help="join this Ray cluster (e.g. ray://head:10001 or auto); "
                   "default: start Ray on this machine")
    w.add_argument("--resume", action="store_true", help="continue the sweep in --out: finished trials are kept, "
                   "the others continue from their checkpoints")
    w.add_argument("--seeds", type=int, nargs="+", default=None, metavar="SEED",
                   help="run only these of the spec's training seeds (e.g. the ones a lost sweep folder had not "
                   "finished; sweep-report --carry keeps the others)")
    common(w)
    w.set_defaults(func=sweep)
    r = sub.add_parser("sweep-report", help="a sweep's results across seeds: IQM with bootstrap CIs, time to quality, "
                       "probability of improvement, figures")
    r.add_argument("dir", help="a sweep folder (mrtanav sweep --out)")
    r.add_argument("--out", default=None, help="where to write the report (default DIR/report)")
    r.add_argument("--metric", default="success_rate", help="metric of the probability of improvement and the "
                   "performance profiles (default success_rate)")
    r.add_argument("--carry", default=None, metavar="REPORT_JSON",
                   help="keep the finished seeds of this earlier report.json of the same sweep whose trial folders "
                   "are not in DIR (e.g. docs/results/seeds/report.json)")
    r.set_defaults(func=sweep_report)
