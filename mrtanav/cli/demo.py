"""``mrtanav demo``: the shipped policy on the paper's test protocol, Table 3 next to the paper, and a report."""

from __future__ import annotations

import argparse
from pathlib import Path

from mrtanav.cli.common import SIM_HOURS, add_common, add_envs, add_seed, nonempty, scenario_arg

DEMO_MARK = ".mrtanav-demo"  # marks a folder the demo wrote, the only kind it replaces


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``demo`` command and its options."""
    d = subparsers.add_parser("demo", help="evaluate the shipped policy on the paper's test protocol and write a "
                              "report")
    d.add_argument("--policy", default="pretrained", type=nonempty("--policy"),
                   help="policy to show (default: the shipped one; `mrtanav list policies`)")
    d.add_argument("--scenario", type=scenario_arg, default="paper-test", help="scenario (default paper-test)")
    d.add_argument("--sim-hours", type=SIM_HOURS, default=0.6,
                   help="simulated hours in which episodes start (default 0.6; the paper's protocol: 2)")
    add_envs(d)
    add_seed(d, "evaluation seed (0-2 are the test seeds)")
    d.add_argument("--out", default="demo-output",
                   help="folder for the report (default demo-output; an earlier demo's folder is replaced, any other "
                        "non-empty one refused)")
    add_common(d)
    d.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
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
