"""``mrtanav sweep-report``: a sweep's results across seeds (IQM with bootstrap CIs, time to quality,
probability of improvement, figures)."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``sweep-report`` command and its options."""
    r = subparsers.add_parser("sweep-report", help="a sweep's results across seeds: IQM with bootstrap CIs, time to "
                              "quality, probability of improvement, figures")
    r.add_argument("dir", help="a sweep folder (mrtanav sweep --out)")
    r.add_argument("--out", default=None, help="where to write the report (default DIR/report)")
    r.add_argument("--metric", default="success_rate", help="metric of the probability of improvement and the "
                   "performance profiles (default success_rate)")
    r.add_argument("--carry", default=None, metavar="REPORT_JSON",
                   help="keep the finished seeds of this earlier report.json of the same sweep whose trial folders "
                   "are not in DIR (e.g. docs/results/seeds/report.json)")
    r.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the report and print one line per setting."""
    from mrtanav.sweep.report import write_report
    from mrtanav.utils.files import check_out_path

    check_out_path(args.out if args.out is not None else f"{args.dir}/report", "--out", "folder")  # before any work
    rep = write_report(args.dir, args.out, metric=args.metric, carry=args.carry)
    dest = args.out or f"{args.dir}/report"
    for s in rep["settings"]:
        sc = rep["final_scenarios"]
        print(f"setting {s['index']} ({s['label']}): {len(s['per_seed'])} of {s['trials']} seeds finished; "
              + "; ".join(f"{x}: {s['meeting_targets'][x]} meet the targets" for x in sc) if s["per_seed"] else
              f"setting {s['index']} ({s['label']}): no seed finished yet")
    print(f"report in {dest}/report.md (report.json, curves.png, profiles.png)")
    return 0
