"""Command line: ``mrtanav train`` and ``mrtanav demo``."""

from __future__ import annotations

import argparse
import sys
import time


def _demo(args: argparse.Namespace) -> int:
    import mrtanav
    from mrtanav.env.episode import OUTCOME_NAMES
    from mrtanav.env.rules import CATEGORY_NAMES
    from mrtanav.policies import NearestGoalPolicy
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    env = mrtanav.make_vec_env(args.scenario, num_envs=args.envs, seed=args.seed)
    policy = NearestGoalPolicy(env.K)
    obs, _ = env.reset()
    outcomes: dict[str, int] = {}
    cats: dict[str, int] = {}
    episodes, t0 = 0, time.perf_counter()
    for _ in range(args.steps):
        obs, _, _, _, info = env.step(policy.act(obs).actions)
        if "episode" in info:
            ep = info["episode"]
            episodes += len(ep["env"])
            for o, c in zip(ep["outcome"].tolist(), ep["category"].tolist()):
                outcomes[OUTCOME_NAMES[o]] = outcomes.get(OUTCOME_NAMES[o], 0) + 1
                if c:
                    cats[CATEGORY_NAMES[c]] = cats.get(CATEGORY_NAMES[c], 0) + 1
    wall = time.perf_counter() - t0
    sim_s = args.steps * env.dt * args.envs
    print(f"scenario {args.scenario}: scripted nearest-goal controller, {args.envs} envs x {env.N} robots")
    print(f"{args.steps * args.envs * env.N:,} robot-steps ({sim_s / 3600:.2f} simulated h) in {wall:.1f} s")
    print(f"| episodes | {episodes} |")
    for k in ("success", "collision", "timeout"):
        print(f"| {k} | {100 * outcomes.get(k, 0) / max(episodes, 1):.1f}% |")
    for k in ("A", "B", "C"):
        print(f"| Category {k} | {100 * cats.get(k, 0) / max(episodes, 1):.1f}% |")
    print("(this controller allocates nothing: Category B/C collisions are expected; the learned "
          "policy arrives with the trainer)")
    return 0


def _train(args: argparse.Namespace) -> int:
    from mrtanav.train.run import train
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    try:
        trainer = train(args.config, args.out, steps=args.steps, seed=args.seed, device=args.device,
                        resume=args.resume, quiet=args.quiet)
    except KeyboardInterrupt:
        return 130
    c = trainer.counters
    print(f"trained {c.iteration} iterations, {c.robot_steps:,} robot-steps in {c.wall_time_s:.0f} s; "
          f"checkpoint and policy in {args.out}")
    return 0


def _positive(name: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{name} must be >= 1, got {value}")
        return value
    return parse


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed must be an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"--seed must be >= 0, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mrtanav", description="Multi-robot task allocation and navigation")
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="run a scripted controller on a scenario and print episode outcomes")
    d.add_argument("--scenario", default="paper-test")
    d.add_argument("--envs", type=_positive("--envs"), default=64)
    d.add_argument("--steps", type=_positive("--steps"), default=1500)
    d.add_argument("--seed", type=_seed, default=0)
    d.set_defaults(func=_demo)
    t = sub.add_parser("train", help="train the paper's policy with PPO (Algorithm 1)")
    t.add_argument("config", help="training config: a YAML path or a bundled name (paper, fast)")
    t.add_argument("--out", required=True, help="run folder: checkpoint, policy, progress.csv, tb/")
    t.add_argument("--steps", type=_positive("--steps"), default=None,
                   help="robot-steps to train in total (default: the config's run.total_steps)")
    t.add_argument("--seed", type=_seed, default=None, help="seed (default: the config's run.seed)")
    t.add_argument("--device", choices=("cpu", "cuda", "auto"), default=None)
    t.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.set_defaults(func=_train)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, KeyError) as err:
        print(f"mrtanav: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
