"""``mrtanav compare``: Table 3 of several evaluations side by side (Fig. 5 and 7), or of methods run now
on a scenario, a comma-separated list of scenarios or a family."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from mrtanav.cli.common import (
    SEEDS,
    SIM_HOURS,
    add_baseline_config,
    add_common,
    add_device,
    add_envs,
    int_at_least,
    scenario_arg,
)

if TYPE_CHECKING:  # imported where it is used (the command line starts fast)
    from mrtanav.eval.settings import EvalSettings


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``compare`` command and its options."""
    c = subparsers.add_parser("compare", help="Table 3 of several evaluations side by side, plus Fig. 5 and 7")
    c.add_argument("runs", nargs="*", help="folders written by `mrtanav eval`")
    c.add_argument("--methods", nargs="+", default=None, metavar="POLICY",
                   help="evaluate these --policy names/files now (e.g. pretrained long fan hungarian-orca)")
    c.add_argument("--scenario", type=scenario_arg, default="paper-test",
                   help="with --methods: a scenario (default paper-test), a family (scale, dense: every <family>-N, "
                        "metrics drawn against N) or a comma-separated list of scenarios")
    c.add_argument("--sim-hours", type=SIM_HOURS, default=2.0, help="with --methods: simulated hours per seed")
    c.add_argument("--seeds", type=SEEDS, nargs="+", default=[0, 1, 2],
                   help="with --methods: seeds (default 0 1 2)")
    add_envs(c, "with --methods: parallel environments")
    add_device(c, "with --methods")
    c.add_argument("--out", default=None, help="folder for table.md and the figures")
    c.add_argument("--no-paper", action="store_true", help="leave out the paper's published numbers")
    c.add_argument("--overwrite", action="store_true", help="with --methods: write into a non-empty --out, "
                   "removing the earlier comparison's files there first (tables, summaries, figures, runs/, a "
                   "family's scenario folders; other files are kept); with --resume, nothing is removed")
    c.add_argument("--resume", action="store_true", help="with --methods: keep what a stopped run in --out finished "
                   "(same methods, seeds, hours, envs: a family's scenarios, each (method, seed) evaluation) and run "
                   "the rest")
    c.add_argument("--add", action="store_true", help="with --methods and --out: evaluate only these methods and add "
                   "their rows to the comparison already in --out, keeping its other methods' rows (same seeds, hours, "
                   "envs; a family: in each scenario's folder); a method already there is evaluated again")
    add_baseline_config(c, "with --methods: fan / orca / +shield settings")
    c.add_argument("--jobs", type=int_at_least("--jobs", 1), default=1, metavar="J",
                   help="with --methods and --out: run the evaluations in J processes (each at --threads; the "
                        "numbers are a sequential run's)")
    add_common(c)
    c.set_defaults(func=run)


def _no_duplicates(option: str, values: list | None) -> None:
    """Refuse an option that names one value twice (it would run twice and be pooled)."""
    twice = sorted({str(v) for v in values or [] if values.count(v) > 1})
    if twice:
        raise ValueError(f"{option} names {', '.join(twice)} more than once (each would run twice and be pooled)")


def run(args: argparse.Namespace) -> int:
    """Check the options, then compare finished evaluations or run ``--methods`` (locking ``--out``)."""
    if bool(args.runs) == bool(args.methods):
        raise ValueError("give either evaluation folders or --methods NAME ... (not both)")
    if args.methods and any(m.strip() == "" for m in args.methods):
        raise ValueError("--methods must not name an empty policy")
    if args.out is not None:  # before any work: a file in the way, a long name, no write access
        from mrtanav.utils.files import check_out_path

        check_out_path(args.out, "--out", "folder")
    _no_duplicates("--methods", args.methods)
    _no_duplicates("--seeds", args.seeds)
    _no_duplicates("evaluation folders", args.runs)
    if args.add and not (args.methods and args.out):
        raise ValueError("--add adds rows to the comparison in --out: give --methods and --out")
    if args.add and args.overwrite:
        raise ValueError("--add keeps the comparison in --out, --overwrite removes it: choose one")
    if args.resume and not (args.methods and args.out):
        raise ValueError("--resume continues a stopped comparison: give --methods and --out")
    if args.jobs > 1 and not (args.methods and args.out):
        raise ValueError("--jobs runs evaluations in processes that write into --out: give --methods and --out")
    if args.methods and args.out and Path(args.out).is_dir() and any(
            p.name != ".mrtanav.lock" for p in Path(args.out).iterdir()) and not (args.overwrite or args.resume
                                                                                  or args.add):
        raise ValueError(f"--out {args.out} is not empty; pass --overwrite to refresh the results in it, or choose a "
                         "new folder")
    if args.methods and args.out:  # one writer per comparison folder (docs/reliability.md)
        from mrtanav.utils.files import check_out_folder
        from mrtanav.utils.lock import FolderLock

        with FolderLock(check_out_folder(args.out, "--out"), "compare"):
            return _compare_methods(args)
    if args.methods:
        return _compare_methods(args)
    from mrtanav.eval.pipeline import compare
    from mrtanav.eval.settings import EvalSettings

    settings = EvalSettings(out=Path(args.out) if args.out else None, with_paper=not args.no_paper)
    print(_terminal(compare(args.runs, None, settings).rows, settings))
    if args.out:
        print(f"report.html, table.md, fig5_metrics.png, timeouts.png and fig7_collision_map.png in {args.out}")
    return 0


def _compare_methods(args: argparse.Namespace) -> int:
    """``compare --methods``: run every method on a scenario, a list or a family (one pipeline)."""
    from mrtanav.env.config import load_scenario
    from mrtanav.eval.families import is_family
    from mrtanav.eval.pipeline import check_methods, clear_comparison, compare, executor_for
    from mrtanav.eval.settings import EvalSettings
    from mrtanav.policies.registry import load_baseline_config
    from mrtanav.utils.device import resolve_device

    family = is_family(args.scenario)
    # the paper's Table 3 is of paper-test; a family adds it to its paper-test scenario only
    with_paper = not args.no_paper and (family or load_scenario(args.scenario).name == "paper-test")
    settings = EvalSettings(sim_hours=args.sim_hours, seeds=tuple(args.seeds), num_envs=args.envs,
                            device=resolve_device(args.device), baselines=load_baseline_config(args.baseline_config),
                            out=Path(args.out) if args.out else None, resume=args.resume, add=args.add,
                            with_paper=with_paper)
    if settings.out is not None and args.overwrite and not args.resume:  # nothing of the earlier one outlives it
        check_methods(args.methods, args.scenario, settings)  # a bad method or scenario removes nothing
        clear_comparison(settings.out)
    result = compare(args.methods, args.scenario, settings, executor_for(args.jobs))
    print(result.text if family else _terminal(result.rows, settings))
    _warn_small(result.rows, len(args.seeds))
    if args.out:
        print(f"report.html, family.md, family.json, family_metrics.png, family_timeouts.png and one comparison per "
              f"scenario in {args.out}" if family
              else f"report.html, table.md, summary.json, Figures 5-7 and timeouts.png in {args.out}")
    return 0


def _terminal(rows: list[dict], settings: EvalSettings) -> str:
    """The narrow terminal table of a comparison (every column is in table.md)."""
    from mrtanav.eval.tables import terminal_table

    where = str(settings.out / "table.md") if settings.out is not None else None
    return terminal_table(rows, with_paper=settings.with_paper, table_md=where)


def _warn_small(rows: list[dict], seeds: int) -> None:
    """One stderr line per (method, scenario) that counted fewer episodes than a trustworthy row
    needs (``eval.single.MIN_EPISODES``, over all its seeds), with the fix."""
    from mrtanav.eval.single import MIN_EPISODES

    for r in rows:
        if isinstance(r.get("episodes"), int) and r["episodes"] < MIN_EPISODES:
            print(f"mrtanav: warning: {r.get('method')} on {r.get('scenario')}: only {r['episodes']} episodes counted "
                  f"over {seeds} seed(s) (fewer than {MIN_EPISODES}): the row is noisy; raise --sim-hours or use "
                  "fewer --envs", file=sys.stderr)
