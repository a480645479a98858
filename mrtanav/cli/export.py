"""``mrtanav export``: a learned policy's actor as an ONNX graph or a compiled PyTorch package (AOTInductor),
checked against PyTorch."""

from __future__ import annotations

import argparse

from mrtanav.cli.common import add_common, add_seed, int_in_range, nonempty, scenario_arg

MAX_CHECK = 100_000  # = mrtanav.deploy.export.MAX_CHECK (not imported here: the parser stays free of torch)
MAX_BATCH = 4096  # = mrtanav.deploy.compiled.MAX_BATCH


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``export`` command and its options."""
    x = subparsers.add_parser("export", help="a learned policy's actor as an ONNX graph or a compiled PyTorch "
                              "package, checked against PyTorch")
    x.add_argument("--policy", required=True, type=nonempty("--policy"),
                   help="a learned policy: pretrained, any-n, any-n-v1, long, or a .safetensors file")
    x.add_argument("--scenario", type=scenario_arg, default="paper-test",
                   help="sets the observation sizes (N, G, q, beams) and records the parity observations")
    x.add_argument("--out", required=True, help="FILE.onnx or FILE.pt2 (its inputs, outputs and parity go to "
                   "FILE.onnx.json / FILE.pt2.json)")
    x.add_argument("--format", choices=("onnx", "pt2"), default="onnx",
                   help="onnx: an ONNX graph (any batch; any N and G for any-n-v1, one N for the fast network of "
                   "any-n); pt2: the actor compiled ahead of time by AOTInductor for one shape (needs a C++ "
                   "compiler; the fastest decision in PyTorch; native code: load only packages you built)")
    x.add_argument("--batch", type=int_in_range("--batch", 1, MAX_BATCH), default=1,
                   help="pt2: robots decided per call (the package's one batch size)")
    x.add_argument("--check", type=int_in_range("--check", 0, MAX_CHECK), default=1000,
                   help=f"recorded observations for the ONNX Runtime vs PyTorch parity check (0 = none; at most "
                   f"{MAX_CHECK:,}: each is run one at a time)")
    add_seed(x, "seed of the episodes the observations come from")
    add_common(x)
    x.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Export the graph and print its record."""
    from mrtanav.utils.files import check_out_file

    check_out_file(args.out, "--out", (f".{args.format}",))  # before any work: a folder, a long name, no write access
    check_out_file(args.out + ".json", "--out")  # its companion record
    if args.format == "pt2":
        from mrtanav.deploy.compiled import compile_package
        from mrtanav.deploy.compiled import main_record as package_record

        print(package_record(compile_package(args.policy, args.scenario, args.out, batch=args.batch,
                                             check=args.check, seed=args.seed)))
        print(f"package in {args.out}; inputs, outputs and parity in {args.out}.json")
        return 0
    from mrtanav.deploy.export import export, main_record

    if args.batch != 1:
        raise ValueError("--batch is for --format pt2 (an ONNX graph takes any batch)")
    print(main_record(export(args.policy, args.scenario, args.out, check=args.check, seed=args.seed)))
    print(f"graph in {args.out}; inputs, outputs and parity in {args.out}.json")
    return 0
