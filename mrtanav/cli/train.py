"""``mrtanav train``: PPO on a training config (Algorithm 1), or a staged recipe run start to end."""

from __future__ import annotations

import argparse

from mrtanav.cli.common import (
    add_common,
    add_device,
    add_seed,
    add_set,
    hours_for,
    int_at_least,
    nonempty,
    positive,
    scenario_arg,
)


def _bundled(folder: str) -> list[str]:
    """The bundled YAML names in ``folder`` of mrtanav.configs, without importing the trainer (help stays fast)."""
    from importlib import resources

    files = resources.files("mrtanav.configs")
    if folder:
        files = files / folder
    return sorted(f.name[:-5] for f in files.iterdir() if f.name.endswith(".yaml"))


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``train`` command and its options."""
    t = subparsers.add_parser("train", help="train the paper's policy with PPO (Algorithm 1)")
    t.add_argument("config", nargs="?", default=None, help="training config: a YAML path or a bundled name ("
                   + ", ".join(_bundled("")) + "; `mrtanav list configs`)")
    t.add_argument("--recipe", default=None, help="instead of a config: a staged recipe, run start to end (a YAML "
                   "path or a bundled name: " + ", ".join(_bundled("recipes")) + "; each stage a run folder in --out)")
    t.add_argument("--out", required=True, help="run folder: checkpoint, policy, progress.csv, tb/")
    t.add_argument("--steps", type=positive("--steps"), default=None,
                   help="robot-steps to train in total (default: the config's run.total_steps)")
    add_seed(t, "seed (default: the config's run.seed)", default=None)
    add_device(t, "where to train (default: the config's run.device; auto = cuda if available)", default=None)
    t.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    t.add_argument("--init-from", default=None, type=nonempty("--init-from"),
                   help="start from these weights (policy or checkpoint file; fresh optimizer), e.g. to fine-tune")
    add_common(t)
    add_set(t, "change one config value, e.g. --set ppo.lr=3e-4 --set env.num_envs=16 (repeatable; validated like "
            "the YAML)")
    t.add_argument("--eval-every", type=int_at_least("--eval-every", 0), default=0,
                   help="quick evaluation every K iterations into quick_eval.csv (0 = off)")
    t.add_argument("--eval-scenario", type=scenario_arg, default="paper-random-goals",
                   help="validation scenario of the quick evaluations (test-only scenarios are refused; "
                        "docs/splits.md)")
    t.add_argument("--eval-hours", type=hours_for("--eval-hours"), default=0.25,
                   help="simulated hours per quick evaluation")
    t.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Train on the config (``--set`` changes applied), or hand over to :func:`train_recipe`."""
    from mrtanav.train.run import train
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    if args.recipe is not None or args.config is None:
        return train_recipe(args)
    hook = None
    if args.eval_every:
        from mrtanav.eval.periodic import QuickEval

        # quick_eval.csv is touched only once train() has checked and locked the folder (QuickEval.begin)
        hook = QuickEval(args.out, args.eval_every, scenario=args.eval_scenario, sim_hours=args.eval_hours)
    config = args.config
    if args.set:
        from mrtanav.train.config import apply_sets, read_train_config_data

        config = apply_sets(read_train_config_data(args.config), args.set)
    try:
        trainer = train(config, args.out, steps=args.steps, seed=args.seed, device=args.device,
                        resume=args.resume, quiet=args.quiet, on_iteration=hook, init_from=args.init_from,
                        threads=args.threads)
    except KeyboardInterrupt:
        return 130
    c = trainer.counters
    print(f"trained {c.iteration} iterations, {c.robot_steps:,} robot-steps in {c.wall_time_s:.0f} s; "
          f"checkpoint and policy in {args.out}")
    return 0


def train_recipe(args: argparse.Namespace) -> int:
    """``train --recipe NAME``: every stage of a recipe, refused with a config or a per-run option."""
    from mrtanav.eval.periodic import QuickEval
    from mrtanav.train.config import parse_set
    from mrtanav.train.recipe import train_recipe as run_recipe

    if args.recipe is None or args.config is not None:
        raise ValueError("give a training config or --recipe NAME, not both" if args.recipe else
                         "give a training config (e.g. fast) or --recipe NAME (`mrtanav list recipes`)")
    given = [o for o, v in (("--steps", args.steps), ("--init-from", args.init_from),
                            ("--eval-every", args.eval_every or None)) if v is not None]
    if given:
        raise ValueError(f"{given[0]} does not go with --recipe: each stage's budget, weights and quick evaluations "
                         "are in the recipe")
    try:
        rec = run_recipe(args.recipe, args.out, seed=args.seed, resume=args.resume,
                         changes=dict(parse_set(x) for x in args.set), quiet=args.quiet, threads=args.threads,
                         device=args.device, make_hook=lambda folder, e: QuickEval(folder, e.every, e.scenario,
                                                                                   e.sim_hours, num_envs=e.num_envs))
    except KeyboardInterrupt:
        return 130
    print(f"trained recipe {rec['recipe']} ({len(rec['stages'])} stages, {rec['robot_steps']:,} robot-steps in "
          f"{rec['wall_time_s']:.0f} s); policy in {args.out}/policy.safetensors")
    return 0
