"""``mrtanav eval``: the paper's test protocol for one policy, with metrics, figures and a report."""

from __future__ import annotations

import argparse
import sys

from mrtanav.cli.common import (
    POLICY_HELP,
    SIM_HOURS,
    add_baseline_config,
    add_common,
    add_device,
    add_envs,
    add_seed,
    add_set,
    nonempty,
    positive,
    scenario_arg,
)


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``eval`` command and its options."""
    e = subparsers.add_parser("eval", help="run the paper's test protocol and write metrics, figures and a report")
    e.add_argument("--policy", required=True, type=nonempty("--policy"), help=POLICY_HELP)
    e.add_argument("--scenario", type=scenario_arg, default="paper-test",
                   help="scenario name or YAML path (default paper-test)")
    budget = e.add_mutually_exclusive_group()
    budget.add_argument("--sim-hours", type=SIM_HOURS, default=None,
                        help="simulated hours in which episodes start, as one world's timeline; each is played to "
                             "its end (default and paper: 2)")
    budget.add_argument("--episodes", type=positive("--episodes"), default=None, metavar="N",
                        help="instead of --sim-hours: count the first N episodes to start on that timeline, each "
                             "played to its end")
    e.add_argument("--out", required=True, help="folder for results.json, episodes.csv, figures, report.html")
    add_envs(e)
    add_seed(e, "evaluation seed (0-2 are the test seeds, docs/splits.md)")
    add_device(e, "where to run (default cpu; auto = cuda if available)")
    add_common(e)
    add_set(e, "override one scenario value, e.g. --set T_max=60 --set lidar_noise_std=0 (repeatable; the results "
            "then name the changed scenario)")
    e.add_argument("--overwrite", action="store_true",
                   help="replace an earlier evaluation in --out (its files are removed first)")
    add_baseline_config(e, "settings of the fan / orca baselines and of +shield (sections 'fan', 'orca' and "
                        "'shield'; keys as FanConfig / ORCAConfig / ShieldConfig, docs/shield.md)")
    e.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate one policy; 130 when interrupted (the partial results are written)."""
    from mrtanav.eval.run import budget_line, evaluate, markdown_table, tai_warning
    from mrtanav.utils.device import resolve_device
    from mrtanav.utils.perf import tune_malloc

    tune_malloc()
    from mrtanav.policies.registry import load_baseline_config

    device = resolve_device(args.device)
    baselines = load_baseline_config(args.baseline_config)
    scenario = args.scenario
    if args.set:
        scenario = _scenario_with_sets(args.scenario, args.set)
    hours = 2.0 if args.sim_hours is None and args.episodes is None else args.sim_hours
    results = evaluate(args.policy, scenario, hours, args.out, num_envs=args.envs, seed=args.seed, device=device,
                       progress=not args.quiet, baselines=baselines, overwrite=args.overwrite, episodes=args.episodes)
    print(markdown_table([results], with_paper=results["scenario"] == "paper-test"))
    why = tai_warning(results) if results.get("tai") is not None else None
    if why:
        print(f"mrtanav: warning: {why} (success {100 * results['success_rate']:.1f}%, time-outs "
              f"{results['timeout_pct']:.1f}%); TAI (Eq. 14) counts only Category B and must be read with them",
              file=sys.stderr)
    if results["warnings"]:  # once, one line (also in results.json)
        print(f"mrtanav: warning: {'; '.join(results['warnings'])}", file=sys.stderr)
    note = " (interrupted: partial results)" if results["interrupted"] else ""
    print(f"{budget_line(results)}{note}; results, episode log, figures and report.html in {args.out}")
    return 130 if results["interrupted"] else 0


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
