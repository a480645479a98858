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
                                                                                     e.sim_hours))
    except KeyboardInterrupt:
        return 130
    print(f"trained recipe {rec['recipe']} ({len(rec['stages'])} stages, {rec['robot_steps']:,} robot-steps in "
          f"{rec['wall_time_s']:.0f} s); policy in {args.out}/policy.safetensors")
    return 0
