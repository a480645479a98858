"""``mrtanav list``: bundled scenarios, training configs, recipes and built-in policies, one line each."""

from __future__ import annotations

import argparse
import re

KINDS = ("scenarios", "configs", "recipes", "policies")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """The ``list`` command and its one optional argument."""
    ls = subparsers.add_parser("list", help="bundled scenarios, training configs, recipes and built-in policies, "
                               "one each")
    ls.add_argument("what", nargs="?", choices=KINDS, default=None, help="only this kind (default: all four)")
    ls.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Bundled scenarios, training configs, recipes and built-in policies, one line each."""
    for what in (args.what,) if args.what else KINDS:
        print(f"{what}:")
        for name, text in _catalogue(what):
            print(f"  {name:<20} {text}")
    return 0


def _catalogue(what: str) -> list[tuple[str, str]]:
    """(name, one-line description) of every bundled item of one kind."""
    if what == "policies":
        from mrtanav.policies.registry import BUILTIN

        return [*sorted(BUILTIN.items()), ("long-MODE, fan-MODE", "with goals pre-assigned by MODE: index, "
                                           "hungarian, minmax or greedy"), ("FILE.safetensors", "a policy or "
                                                                            "checkpoint file written by train")]
    if what == "scenarios":
        return _scenario_lines()
    if what == "recipes":
        from mrtanav.train.recipe import load_recipe, recipe_names

        return [(name, load_recipe(name).description) for name in recipe_names()]
    return _config_lines()


def _scenario_lines() -> list[tuple[str, str]]:
    """Every bundled scenario file (``random`` as ``random-N`` with its range of N), then the
    ``NAME-realistic`` variant that every one of them has."""
    import dataclasses
    from importlib import resources

    from mrtanav.env.config import REALISTIC, ScenarioConfig, scenario_names
    from mrtanav.utils.yamlio import parse_yaml

    files = resources.files("mrtanav.scenarios")
    lo, hi = next(f for f in dataclasses.fields(ScenarioConfig) if f.name == "n_robots").metadata["range"]
    out = []
    for name in scenario_names():
        text = str(parse_yaml((files / f"{name}.yaml").read_text(encoding="utf-8"), name).get("description", ""))
        if name == "random":
            name, text = "random-N", re.sub(r"\s*\(any N[^)]*\)", "", text) + f" (N = {lo}..{hi}, e.g. random-4)"
        out.append((name, text))
    lat, pose = REALISTIC["realism"]["latency_steps"], REALISTIC["realism"]["pose_noise_std"]
    out.append(("NAME-realistic", f"any scenario above + real-robot effects ({lat} step latency, acceleration limits, "
                                  f"{pose:g} m pose noise, {100 * REALISTIC['lidar']['dropout']:g}% lidar dropouts; "
                                  "docs/worlds.md), e.g. warehouse-4-realistic"))
    return out


def _config_lines() -> list[tuple[str, str]]:
    """Every bundled training config with the first sentence of its opening comment (what it is for)."""
    from mrtanav.train.config import CONFIG_DIR, config_names

    out = []
    for name in config_names():
        head = []
        for ln in (CONFIG_DIR / f"{name}.yaml").read_text(encoding="utf-8").splitlines():
            if not ln.startswith("#"):
                break
            head.append(ln.lstrip("#").strip())
        out.append((name, re.split(r"(?<! al)(?<! Sec)\. (?=[A-Z`(])", " ".join(head))[0].rstrip(".") + "."))
    return out
