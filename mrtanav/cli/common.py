"""What several ``mrtanav`` commands share: argument types that name the option they refuse, and the
options (``--threads``, ``--quiet``, ``--device``, ``--seed``, ``--envs``, ``--set``, ``--baseline-config``)."""

from __future__ import annotations

import argparse
from collections.abc import Callable

# every built-in of mrtanav.policies.registry.BUILTIN (tests/cli/test_eval_cli.py keeps the two in step)
POLICY_HELP = ("a policy or checkpoint file (.safetensors), sb3:FILE.zip (a Stable-Baselines3 model), "
               "benchmarl:FILE (a BenchMARL checkpoint .pt or an actor from "
               "mrtanav.integrations.benchmarl.export_policy), or a built-in "
               "(`mrtanav list`): pretrained, any-n, any-n-v1, any-n-worlds, expert, random, nearest-goal, "
               "long[-MODE], fan[-MODE], MODE-orca (MODE: index, hungarian, minmax, greedy); any of them +shield "
               "behind the action shield (docs/shield.md)")
DEVICES = ("cpu", "cuda", "auto")


def hours_for(name: str) -> Callable[[str], float]:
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


def _shown(text: str) -> str:
    """``text`` as an error message quotes it: at most about 40 characters."""
    return repr(text) if len(text) <= 40 else repr(text[:20]) + f"...({len(text)} characters)"


def _integer(name: str, text: str) -> int:
    """``int(text)``, refused naming ``name``; over 100 characters is refused before converting
    (Python would otherwise print its own digit-limit message for thousands of digits)."""
    if len(text) > 100:
        raise argparse.ArgumentTypeError(f"{name} must be an integer of at most 100 characters, got {_shown(text)}")
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name} must be an integer, got {_shown(text)}") from None


def int_at_least(name: str, lo: int) -> Callable[[str], int]:
    """An argparse type: an integer >= ``lo``, refused with a message naming the option."""
    def parse(text: str) -> int:
        value = _integer(name, text)
        if value < lo:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lo}, got {value}")
        return value
    return parse


def int_in_range(name: str, lo: int, hi: int, hi_text: str | None = None) -> Callable[[str], int]:
    """An argparse type: an integer in [``lo``, ``hi``], refused with a message naming the option and
    the range (``hi_text``: how to write ``hi`` in it, e.g. "2**63 - 1")."""
    def parse(text: str) -> int:
        value = _integer(name, text)
        if not lo <= value <= hi:
            shown = text if len(text) <= 40 else text[:20] + "..." + text[-10:]
            raise argparse.ArgumentTypeError(f"{name} must be an integer in [{lo}, {hi_text or hi}], got {shown}")
        return value
    return parse


def seconds_for(name: str, hi: float = 3600.0) -> Callable[[str], float]:
    """An argparse type: a finite number of seconds in (0, ``hi``], refused naming ``name``."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number of seconds, got {text!r}") from None
        if not (0 < value <= hi):  # NaN fails this too
            raise argparse.ArgumentTypeError(f"{name} must be in (0, {hi:g}] seconds, got {text}")
        return value
    return parse


def nonempty(name: str) -> Callable[[str], str]:
    """An argparse type: a string that is not empty or blank, refused naming ``name``."""
    def parse(text: str) -> str:
        if text.strip() == "":
            raise argparse.ArgumentTypeError(f"{name} must not be empty")
        return text
    return parse


def positive(name: str) -> Callable[[str], int]:
    """An argparse type: an integer >= 1, refused with a message naming the option."""
    return int_at_least(name, 1)


SIM_HOURS = hours_for("--sim-hours")
SEED_MAX = 2**63 - 1  # what mrtanav.utils.args.check_seed allows (torch and numpy take it too)
SEED = int_in_range("--seed", 0, SEED_MAX, "2**63 - 1")
SEEDS = int_in_range("--seeds", 0, SEED_MAX, "2**63 - 1")


def scenario_arg(text: str) -> str:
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


def add_common(p: argparse.ArgumentParser) -> None:
    """``--threads`` and ``--quiet``, on every command that computes."""
    p.add_argument("--threads", type=int_in_range("--threads", 1, 1024), default=None, metavar="N",
                   help="torch CPU threads (default 1, or $MRTANAV_THREADS; for train also the config's run.threads: "
                        "one thread is fastest on small shared machines, docs/threads.md)")
    p.add_argument("--quiet", action="store_true", help="no progress bars or status lines")


def add_device(p: argparse.ArgumentParser, help_text: str, default: str | None = "cpu") -> None:
    """``--device cpu|cuda|auto``."""
    p.add_argument("--device", choices=DEVICES, default=default, help=help_text)


def add_seed(p: argparse.ArgumentParser, help_text: str, default: int | None = 0) -> None:
    """``--seed``: an integer >= 0."""
    p.add_argument("--seed", type=SEED, default=default, help=help_text)


def add_envs(p: argparse.ArgumentParser, help_text: str = "parallel environments (default 32)") -> None:
    """``--envs``: parallel environments, at least one."""
    p.add_argument("--envs", type=positive("--envs"), default=32, help=help_text)


def add_set(p: argparse.ArgumentParser, help_text: str) -> None:
    """``--set KEY=VALUE``, repeatable."""
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help=help_text)


def add_baseline_config(p: argparse.ArgumentParser, help_text: str) -> None:
    """``--baseline-config YAML``: settings of the fan / orca baselines and of ``+shield``."""
    p.add_argument("--baseline-config", default=None, metavar="YAML", help=help_text)
