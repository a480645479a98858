"""Command line: ``mrtanav train | eval | compare | play | export | replay | demo | list``."""

from __future__ import annotations

import argparse
import errno
import os
import re
import sys
from pathlib import Path

from mrtanav import cli_runs as runs
from mrtanav import cli_tools as handlers

# every built-in of mrtanav.policies.registry.BUILTIN (tests/cli/test_eval_cli.py keeps the two in step)
POLICY_HELP = ("a policy or checkpoint file (.safetensors), sb3:FILE.zip (a Stable-Baselines3 model), or a built-in "
               "(`mrtanav list`): pretrained, any-n, any-n-worlds, expert, random, nearest-goal, long[-MODE], "
               "fan[-MODE], MODE-orca (MODE: index, hungarian, minmax, greedy); any of them +shield behind the action "
               "shield (docs/shield.md)")
DEMO_MARK = ".mrtanav-demo"  # marks a folder the demo wrote, the only kind it replaces


def _demo(args: argparse.Namespace) -> int:
    """The shipped policy on the paper's test protocol: Table 3 next to the paper, and a report."""
    from mrtanav.eval.run import budget_line, evaluate, markdown_table
    from mrtanav.pretrained import POLICY_FILE
    from mrtanav.utils.files import check_out_folder
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    spec = args.policy
    if spec == "pretrained" and not POLICY_FILE.exists():
        print("no shipped policy in this checkout; showing the scripted nearest-goal controller instead")
        spec = "nearest-goal"
    out = Path(args.out)
    if out.is_dir() and any(out.iterdir()) and not (out / DEMO_MARK).exists():
        raise ValueError(f"--out {out} holds files that are not an earlier demo's; the demo replaces only its own "
                         "folder: choose another --out (or remove that folder)")
    print(f"mrtanav demo: policy {spec!r} on {args.scenario}, {args.sim_hours} simulated h over {args.envs} envs")
    check_out_folder(out, "--out")
    (out / DEMO_MARK).write_text("written by mrtanav demo: this folder is replaced by the next demo\n")
    results = evaluate(spec, args.scenario, args.sim_hours, out, num_envs=args.envs, seed=args.seed,
                       progress=not args.quiet, overwrite=True)  # the demo's own folder is replaced
    print(markdown_table([results], with_paper=True))
    print(f"{budget_line(results)} (95% bootstrap CIs in brackets; the paper's rows are its Table 3)")
    print(f"report: {Path(args.out).resolve() / 'report.html'}")
    return 0


def _train(args: argparse.Namespace) -> int:
    from mrtanav.train.run import train
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    if args.recipe is not None or args.config is None:
        return runs.train_recipe(args)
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


def _eval(args: argparse.Namespace) -> int:
    from mrtanav.eval.run import budget_line, evaluate, markdown_table, tai_warning
    from mrtanav.train.trainer import resolve_device
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    from mrtanav.policies.registry import load_baseline_config

    device = resolve_device(args.device)
    baselines = load_baseline_config(args.baseline_config)
    scenario = args.scenario
    if args.set:
        scenario = _scenario_with_sets(args.scenario, args.set)
    results = evaluate(args.policy, scenario, args.sim_hours, args.out, num_envs=args.envs, seed=args.seed,
                       device=device, progress=not args.quiet, baselines=baselines, overwrite=args.overwrite)
    print(markdown_table([results], with_paper=results["scenario"] == "paper-test"))
    why = tai_warning(results) if results.get("tai") is not None else None
    if why:
        print(f"mrtanav: warning: {why} (success {100 * results['success_rate']:.1f}%, time-outs "
              f"{results['timeout_pct']:.1f}%); TAI (Eq. 14) counts only Category B and must be read with them",
              file=sys.stderr)
    note = " (interrupted: partial results)" if results["interrupted"] else ""
    print(f"{budget_line(results)}{note}; results, episode log, figures and report.html in {args.out}")
    return 130 if results["interrupted"] else 0


def _no_duplicates(option: str, values: list | None) -> None:
    twice = sorted({str(v) for v in values or [] if values.count(v) > 1})
    if twice:
        raise ValueError(f"{option} names {', '.join(twice)} more than once (each would run twice and be pooled)")


def _compare(args: argparse.Namespace) -> int:
    if bool(args.runs) == bool(args.methods):
        raise ValueError("give either evaluation folders or --methods NAME ... (not both)")
    _no_duplicates("--methods", args.methods)
    _no_duplicates("--seeds", args.seeds)
    _no_duplicates("evaluation folders", args.runs)
    if args.resume and not (args.methods and args.out):
        raise ValueError("--resume continues a stopped comparison: give --methods and --out")
    if args.jobs > 1 and not (args.methods and args.out):
        raise ValueError("--jobs runs evaluations in processes that write into --out: give --methods and --out")
    if args.methods and args.out and Path(args.out).is_dir() and any(
            p.name != ".mrtanav.lock" for p in Path(args.out).iterdir()) and not (args.overwrite or args.resume):
        raise ValueError(f"--out {args.out} is not empty; pass --overwrite to refresh the results in it, or choose a "
                         "new folder")
    if args.methods and args.out:  # one writer per comparison folder (docs/reliability.md)
        from mrtanav.utils.files import check_out_folder
        from mrtanav.utils.lock import FolderLock

        with FolderLock(check_out_folder(args.out, "--out"), "compare"):
            return _compare_methods(args)
    if args.methods:
        return _compare_methods(args)
    from mrtanav.eval.run import compare

    print(compare(args.runs, out=args.out, with_paper=not args.no_paper))
    if args.out:
        print(f"table.md, fig5_metrics.png and fig7_collision_map.png in {args.out}")
    return 0


def _compare_methods(args: argparse.Namespace) -> int:
    """``compare --methods``: run every method on a scenario, a list or a family."""
    from mrtanav.eval.comparison import run_comparison
    from mrtanav.eval.family import is_family, run_family
    from mrtanav.policies.registry import load_baseline_config
    from mrtanav.train.trainer import resolve_device

    device, baselines = resolve_device(args.device), load_baseline_config(args.baseline_config)
    if is_family(args.scenario):
        print(run_family(args.methods, args.scenario, args.sim_hours, tuple(args.seeds), args.out,
                         num_envs=args.envs, device=device, baselines=baselines, resume=args.resume,
                         jobs=args.jobs))
        if args.out:
            print(f"family.md, family.json, family_metrics.png and one comparison per scenario in {args.out}")
        return 0
    from mrtanav.env.config import load_scenario

    on_paper_test = load_scenario(args.scenario).name == "paper-test"  # the paper's Table 3 is of that setting
    print(run_comparison(args.methods, args.scenario, args.sim_hours, tuple(args.seeds), args.out,
                         num_envs=args.envs, device=device, with_paper=on_paper_test and not args.no_paper,
                         baselines=baselines, resume=args.resume, jobs=args.jobs))
    if args.out:
        print(f"table.md, summary.json and Figures 5-7 in {args.out}")
    return 0


def _hours_for(name: str):
    """An argparse type: simulated hours in (0, 1e5), refused with a message naming ``name``."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not (0 < value < 1e5):
            raise argparse.ArgumentTypeError(f"{name} must be in (0, 1e5), got {value}")
        return value
    return parse


_hours = _hours_for("--sim-hours")


def _list(args: argparse.Namespace) -> int:
    """Bundled scenarios, training configs, recipes and built-in policies, one line each."""
    for what in (args.what,) if args.what else ("scenarios", "configs", "recipes", "policies"):
        print(f"{what}:")
        for name, text in _catalogue(what):
            print(f"  {name:<20} {text}")
    return 0


def _catalogue(what: str) -> list[tuple[str, str]]:
    if what == "policies":
        from mrtanav.policies.registry import BUILTIN

        return [*sorted(BUILTIN.items()), ("long-MODE, fan-MODE", "with goals pre-assigned by MODE: index, "
                                           "hungarian, minmax or greedy"), ("FILE.safetensors", "a policy or "
                                                                            "checkpoint file written by train")]
    if what == "scenarios":
        from importlib import resources

        from mrtanav.env.config import scenario_names
        from mrtanav.utils.yamlio import parse_yaml

        files = resources.files("mrtanav.scenarios")
        return [(name, str(parse_yaml((files / f"{name}.yaml").read_text(encoding="utf-8"), name)
                           .get("description", ""))) for name in scenario_names()]
    if what == "recipes":
        from mrtanav.train.recipe import load_recipe, recipe_names

        return [(name, load_recipe(name).description) for name in recipe_names()]
    from mrtanav.train.config import CONFIG_DIR, config_names

    out = []
    for name in config_names():  # a config's opening comment says what it is for: its first sentence
        head = []
        for ln in (CONFIG_DIR / f"{name}.yaml").read_text(encoding="utf-8").splitlines():
            if not ln.startswith("#"):
                break
            head.append(ln.lstrip("#").strip())
        out.append((name, re.split(r"(?<! al)(?<! Sec)\. (?=[A-Z`(])", " ".join(head))[0].rstrip(".") + "."))
    return out


def _scenario_with_sets(name: str, items: list[str]):  # noqa: ANN202
    """``eval --set key=value``: flat scenario overrides (``T_max=60``, ``lidar_noise_std=0``), validated
    like the YAML's. The scenario is renamed ``name[key=value,...]``: a changed setting is not the
    bundled one, so its results are not labelled with the bundled scenario's split."""
    from dataclasses import replace

    from mrtanav.env.config import load_scenario
    from mrtanav.train.config import parse_set

    overrides = dict(parse_set(item) for item in items)
    scen = load_scenario(name, **overrides)
    return replace(scen, name=f"{scen.name}[{','.join(f'{k}={v}' for k, v in overrides.items())}]")


def _scenario_arg(text: str) -> str:
    """``--scenario``: a bundled name, a YAML path, or (compare) a family / comma-separated list;
    refused up front with a message naming the option."""
    from mrtanav.env.config import load_scenario
    from mrtanav.eval.family import family_scenarios, is_family

    if "," in text:  # a list: refused naming what is wrong with it (empty, a name twice, an unknown name)
        try:
            family_scenarios(text)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
        return text
    if is_family(text):
        return text
    try:
        load_scenario(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    return text


def _int_at_least(name: str, lo: int):
    """An argparse type: an integer >= ``lo``, refused with a message naming the option."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lo}, got {value}")
        return value
    return parse


def _positive(name: str):
    return _int_at_least(name, 1)


_seed = _int_at_least("--seed", 0)


def _common(p: argparse.ArgumentParser) -> None:
    """``--threads`` and ``--quiet``, on every command that computes."""
    p.add_argument("--threads", type=_int_at_least("--threads", 1), default=None, metavar="N",
                   help="torch CPU threads (default 1, or $MRTANAV_THREADS; for train also the config's run.threads: "
                        "one thread is fastest on small shared machines, docs/threads.md)")
    p.add_argument("--quiet", action="store_true", help="no progress bars or status lines")


def build_parser() -> argparse.ArgumentParser:
    from importlib import resources

    from mrtanav import __version__

    # the bundled config names without importing the trainer (help and --version stay fast)
    configs = sorted(f.name[:-5] for f in resources.files("mrtanav.configs").iterdir() if f.name.endswith(".yaml"))
    recipes = sorted(f.name[:-5] for f in (resources.files("mrtanav.configs") / "recipes").iterdir()
                     if f.name.endswith(".yaml"))

    p = argparse.ArgumentParser(prog="mrtanav", description="Multi-robot task allocation and navigation")
    p.add_argument("--version", action="version", version=f"mrtanav {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    ls = sub.add_parser("list", help="bundled scenarios, training configs, recipes and built-in policies, one each")
    ls.add_argument("what", nargs="?", choices=("scenarios", "configs", "recipes", "policies"), default=None,
                    help="only this kind (default: all four)")
    ls.set_defaults(func=_list)
    d = sub.add_parser("demo", help="evaluate the shipped policy on the paper's test protocol and write a report")
    d.add_argument("--policy", default="pretrained", help="policy to show (default: the shipped one; "
                   "`mrtanav list policies`)")
    d.add_argument("--scenario", type=_scenario_arg, default="paper-test", help="scenario (default paper-test)")
    d.add_argument("--sim-hours", type=_hours, default=0.6,
                   help="simulated hours in which episodes start (default 0.6; the paper's protocol: 2)")
    d.add_argument("--envs", type=_positive("--envs"), default=32, help="parallel environments (default 32)")
    d.add_argument("--seed", type=_seed, default=0, help="evaluation seed (0-2 are the test seeds)")
    d.add_argument("--out", default="demo-output",
                   help="folder for the report (default demo-output; an earlier demo's folder is replaced, any other "
                        "non-empty one refused)")
    _common(d)
    d.set_defaults(func=_demo)
    t = sub.add_parser("train", help="train the paper's policy with PPO (Algorithm 1)")
    t.add_argument("config", nargs="?", default=None, help="training config: a YAML path or a bundled name ("
                   + ", ".join(configs) + "; `mrtanav list configs`)")
    t.add_argument("--recipe", default=None, help="instead of a config: a staged recipe, run start to end (a YAML "
                   "path or a bundled name: " + ", ".join(recipes) + "; each stage a run folder in --out)")
    t.add_argument("--out", required=True, help="run folder: checkpoint, policy, progress.csv, tb/")
    t.add_argument("--steps", type=_positive("--steps"), default=None,
                   help="robot-steps to train in total (default: the config's run.total_steps)")
    t.add_argument("--seed", type=_seed, default=None, help="seed (default: the config's run.seed)")
    t.add_argument("--device", choices=("cpu", "cuda", "auto"), default=None,
                   help="where to train (default: the config's run.device; auto = cuda if available)")
    t.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    t.add_argument("--init-from", default=None,
                   help="start from these weights (policy or checkpoint file; fresh optimizer), e.g. to fine-tune")
    _common(t)
    t.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change one config value, e.g. --set ppo.lr=3e-4 --set env.num_envs=16 (repeatable; "
                        "validated like the YAML)")
    t.add_argument("--eval-every", type=_int_at_least("--eval-every", 0), default=0,
                   help="quick evaluation every K iterations into quick_eval.csv (0 = off)")
    t.add_argument("--eval-scenario", type=_scenario_arg, default="paper-random-goals",
                   help="validation scenario of the quick evaluations (test-only scenarios are refused; "
                        "docs/splits.md)")
    t.add_argument("--eval-hours", type=_hours_for("--eval-hours"), default=0.25,
                   help="simulated hours per quick evaluation")
    t.set_defaults(func=_train)
    e = sub.add_parser("eval", help="run the paper's test protocol and write metrics, figures and a report")
    e.add_argument("--policy", required=True, help=POLICY_HELP)
    e.add_argument("--scenario", type=_scenario_arg, default="paper-test",
                   help="scenario name or YAML path (default paper-test)")
    e.add_argument("--sim-hours", type=_hours, default=2.0,
                   help="simulated hours in which episodes start, as one world's timeline; each is played to its "
                        "end (paper: 2)")
    e.add_argument("--out", required=True, help="folder for results.json, episodes.csv, figures, report.html")
    e.add_argument("--envs", type=_positive("--envs"), default=32, help="parallel environments (default 32)")
    e.add_argument("--seed", type=_seed, default=0, help="evaluation seed (0-2 are the test seeds, docs/splits.md)")
    e.add_argument("--device", choices=("cpu", "cuda", "auto"), default="cpu",
                   help="where to run (default cpu; auto = cuda if available)")
    _common(e)
    e.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override one scenario value, e.g. --set T_max=60 --set lidar_noise_std=0 (repeatable; "
                        "the results then name the changed scenario)")
    e.add_argument("--overwrite", action="store_true",
                   help="replace an earlier evaluation in --out (its files are removed first)")
    e.add_argument("--baseline-config", default=None, metavar="YAML",
                   help="settings of the fan / orca baselines (sections 'fan' and 'orca'; keys as FanConfig / "
                        "ORCAConfig)")
    e.set_defaults(func=_eval)
    v = sub.add_parser("play", help="write a GIF or MP4 of a policy's episodes (the whole world, lidar optional)")
    v.add_argument("--policy", required=True, help="as for eval: " + POLICY_HELP)
    v.add_argument("--scenario", type=_scenario_arg, default="paper-test", help="scenario (default paper-test)")
    v.add_argument("--out", required=True, help="the video file: NAME.gif (Pillow) or NAME.mp4 (imageio-ffmpeg)")
    v.add_argument("--episodes", type=_int_at_least("--episodes", 1), default=3, help="episodes to play (default 3)")
    v.add_argument("--seed", type=_seed, default=0, help="seed of the goals, starts and noise (default 0)")
    v.add_argument("--fps", type=_int_at_least("--fps", 1), default=10, help="frames per second (default 10: "
                   "the control rate of 5 Hz played twice as fast)")
    v.add_argument("--lidar", action="store_true", help="draw every robot's lidar returns")
    v.add_argument("--size", type=_int_at_least("--size", 64), default=480, help="frame size in pixels (default 480)")
    v.add_argument("--device", choices=("cpu", "cuda", "auto"), default="cpu", help="where the policy runs")
    v.add_argument("--baseline-config", default=None, metavar="YAML", help="fan / orca settings")
    _common(v)
    v.set_defaults(func=handlers.play)
    x = sub.add_parser("export", help="a learned policy's actor as an ONNX graph, checked against PyTorch")
    x.add_argument("--policy", required=True, help="a learned policy: pretrained, any-n, long, or a .safetensors file")
    x.add_argument("--scenario", type=_scenario_arg, default="paper-test",
                   help="sets the observation sizes (N, G, q, beams) and records the parity observations")
    x.add_argument("--out", required=True, help="FILE.onnx (its inputs, outputs and parity go to FILE.onnx.json)")
    x.add_argument("--check", type=_int_at_least("--check", 0), default=1000,
                   help="recorded observations for the ONNX Runtime vs PyTorch parity check (0 = none)")
    x.add_argument("--seed", type=_seed, default=0, help="seed of the episodes the observations come from")
    _common(x)
    x.set_defaults(func=handlers.export)
    r = sub.add_parser("replay", help="run the deployment core on a ROS 2 bag (scan, odom, goals); write its commands")
    r.add_argument("bag", help="a ROS 2 bag folder (sensor_msgs/LaserScan on /tb3_<i>/scan, nav_msgs/Odometry on "
                   "/tb3_<i>/odom, geometry_msgs/PoseArray on /goals)")
    r.add_argument("--policy", required=True, help="the exported graph, FILE.onnx (mrtanav export)")
    r.add_argument("--scenario", type=_scenario_arg, default="paper-test", help="team size, goals and sensor model")
    r.add_argument("--out", required=True, help="CSV of every robot's command at every scan")
    r.add_argument("--timeout", type=float, default=0.5, help="inputs older than this (s) stop the robot")
    _common(r)
    r.set_defaults(func=handlers.replay)
    c = sub.add_parser("compare", help="Table 3 of several evaluations side by side, plus Fig. 5 and 7")
    c.add_argument("runs", nargs="*", help="folders written by `mrtanav eval`")
    c.add_argument("--methods", nargs="+", default=None, metavar="POLICY",
                   help="evaluate these --policy names/files now (e.g. pretrained long fan hungarian-orca)")
    c.add_argument("--scenario", type=_scenario_arg, default="paper-test",
                   help="with --methods: a scenario (default paper-test), a family (scale, dense: every <family>-N, "
                        "metrics drawn against N) or a comma-separated list of scenarios")
    c.add_argument("--sim-hours", type=_hours, default=2.0, help="with --methods: simulated hours per seed")
    c.add_argument("--seeds", type=_int_at_least("--seeds", 0), nargs="+", default=[0, 1, 2],
                   help="with --methods: seeds (default 0 1 2)")
    c.add_argument("--envs", type=_positive("--envs"), default=32, help="with --methods: parallel environments")
    c.add_argument("--device", choices=("cpu", "cuda", "auto"), default="cpu", help="with --methods")
    c.add_argument("--out", default=None, help="folder for table.md and the figures")
    c.add_argument("--no-paper", action="store_true", help="leave out the paper's published numbers")
    c.add_argument("--overwrite", action="store_true", help="with --methods: write into a non-empty --out "
                   "(refreshing earlier results there)")
    c.add_argument("--resume", action="store_true", help="with --methods: keep what a stopped run in --out finished "
                   "(same methods, seeds, hours, envs: a family's scenarios, each (method, seed) evaluation) and run "
                   "the rest")
    c.add_argument("--baseline-config", default=None, metavar="YAML", help="with --methods: fan / orca settings")
    c.add_argument("--jobs", type=_int_at_least("--jobs", 1), default=1, metavar="J",
                   help="with --methods and --out: run the evaluations in J processes (each at --threads; the "
                        "numbers are a sequential run's)")
    _common(c)
    c.set_defaults(func=_compare)
    runs.add_parsers(sub, _common)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from mrtanav.utils.progress import set_quiet

    set_quiet(getattr(args, "quiet", False))
    try:
        if hasattr(args, "threads"):
            from mrtanav.utils.threads import apply_threads

            apply_threads(args.threads)  # train: its config's run.threads applies unless --threads is given
        code = args.func(args)
        sys.stdout.flush()  # a full disk or a closed pipe shows here, not as a traceback at exit
        return code
    except ValueError as err:  # every user error is a ValueError (ConfigError, TensorFileError, ...);
        print(f"mrtanav: error: {err}", file=sys.stderr)  # anything else is a bug and keeps its traceback
        return 2
    except BrokenPipeError:  # `mrtanav list | head -1`: the reader has gone, which is not an error
        _stdout_to_devnull()
        return 0
    except OSError as err:  # a full disk (or quota) is the user's to fix, not a traceback
        if err.errno not in (errno.ENOSPC, errno.EDQUOT, errno.EIO):
            raise
        where = err.filename if err.filename else "standard output"
        if not err.filename:
            _stdout_to_devnull()
        print(f"mrtanav: error: cannot write to {where} ({err.strerror})", file=sys.stderr)
        return 2


def _stdout_to_devnull() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush at exit cannot fail again."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
