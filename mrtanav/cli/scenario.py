"""``mrtanav scenario show|draw``: a scenario's resolved YAML, and a picture of its world.

``show NAME|FILE`` prints every key of the resolved scenario (defaults included) as YAML that
loads back to the same scenario; ``draw NAME|FILE --out world.png`` draws its plan or
``--layouts K`` sampled layouts (:mod:`mrtanav.env.world_plot`). Both take ``--set KEY=VALUE``
like ``eval``. The keys are documented in ``docs/scenarios.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from mrtanav.cli.common import add_seed, add_set, int_in_range

SET_HELP = ("override one scenario value, e.g. --set T_max=60 --set lidar_noise_std=0 (repeatable; as eval --set: a "
            "top-level key, <section>_<key>, or a key of one section only)")
MAX_LAYOUTS = 16  # = mrtanav.env.world_plot.MAX_LAYOUTS (not imported here: the parser stays light)
NAME_HELP = "a bundled scenario (`mrtanav list scenarios`, random-N, NAME-realistic) or a YAML file"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``scenario`` command and its two actions, ``show`` and ``draw``."""
    sc = subparsers.add_parser("scenario", help="print a scenario's resolved YAML or draw its world "
                               "(docs/scenarios.md)")
    actions = sc.add_subparsers(dest="action", required=True, metavar="{show,draw}",
                                help="show: the resolved YAML; draw: a PNG of the world")
    show = actions.add_parser("show", help="print the resolved YAML (every key, defaults included)")
    show.add_argument("scenario", metavar="NAME|FILE", help=NAME_HELP)
    add_set(show, SET_HELP)
    draw = actions.add_parser("draw", help="draw the arena, obstacles, start and goal regions (or sampled layouts)")
    draw.add_argument("scenario", metavar="NAME|FILE", help=NAME_HELP)
    draw.add_argument("--out", required=True, help="the PNG to write (a missing folder is created)")
    draw.add_argument("--layouts", type=_layouts(MAX_LAYOUTS), default=0, metavar="K",
                      help=f"draw K sampled layouts of starts, goals and random obstacles (1..{MAX_LAYOUTS}); "
                           "default 0: the plan (fixed starts and goals, the regions random ones come from, and one "
                           "draw of them)")
    add_seed(draw, "seed of the sampled layouts (default 0)")
    draw.add_argument("--size", type=int_in_range("--size", 64, 4096), default=480, metavar="PX",
                      help="pixels per panel side (default 480; K layouts: a grid of ceil(sqrt(K)) columns)")
    add_set(draw, SET_HELP)
    sc.set_defaults(func=run)


def _layouts(most: int) -> Any:
    """An argparse type: an integer in 0..``most`` for ``--layouts``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"--layouts must be an integer, got {text!r}") from None
        if not 0 <= value <= most:
            raise argparse.ArgumentTypeError(f"--layouts must be in 0..{most}, got {value}")
        return value
    return parse


def run(args: argparse.Namespace) -> int:
    """Print the resolved YAML (``show``) or write the picture (``draw``)."""
    cfg = resolve(args.scenario, args.set)
    if args.action == "show":
        print(f"# mrtanav scenario show {args.scenario}" + "".join(f" --set {s}" for s in args.set))
        print(scenario_yaml(cfg), end="")
        return 0
    out = _check_png(args.out)
    if args.size > 4096:
        raise ValueError(f"--size must be at most 4096 pixels, got {args.size}")
    from mrtanav.env.world_plot import save_world

    save_world(cfg, out, args.layouts, args.seed, args.size)
    what = f"{args.layouts} sampled layouts (seed {args.seed})" if args.layouts else "the plan"
    print(f"{cfg.name}: {what} in {out}")
    return 0


def resolve(name: str, sets: list[str]) -> Any:
    """The validated scenario ``name`` (a bundled name or a YAML path) with ``--set`` overrides."""
    from mrtanav.env.config import load_scenario
    from mrtanav.train.config import parse_set

    return load_scenario(name, **dict(parse_set(item) for item in sets))


def scenario_yaml(cfg: Any) -> str:
    """Every key of ``cfg`` as YAML (lists of numbers in flow style) that loads back to ``cfg``."""
    import yaml

    from mrtanav.utils.config import to_dict

    class Dumper(yaml.SafeDumper):
        """Flow style for the innermost lists (points, boxes, poses)."""

    def flow_lists(dumper: yaml.SafeDumper, data: list) -> Any:
        flat = all(not isinstance(v, (list, dict)) for v in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flat)

    Dumper.add_representer(list, flow_lists)
    return yaml.dump(to_dict(cfg), Dumper=Dumper, sort_keys=False, width=100, allow_unicode=True)


def _check_png(text: str) -> Path:
    """``--out``: a ``.png`` file path whose folder can be created and written (refused in one line)."""
    from mrtanav.utils.files import check_out_folder

    out = Path(text)
    if str(text).strip() != "" and out.is_dir():
        raise ValueError(f"--out {text}: is a folder; give a .png file inside it, e.g. {out / 'world.png'}")
    if str(text).strip() == "" or out.suffix.lower() != ".png":
        raise ValueError(f"--out {text!r}: give a .png file, e.g. --out world.png")
    check_out_folder(out.parent, "--out")  # a missing folder is created; a file in the way is refused
    return out
