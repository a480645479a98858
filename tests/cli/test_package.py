"""The shape of :mod:`mrtanav.cli`: one module per command, ``python -m mrtanav``, the deprecated aliases."""

import argparse
import importlib
import subprocess
import sys
import warnings

import pytest

import mrtanav
from mrtanav.cli import build_parser

# old module -> {public name: the module that now defines it}
ALIASES = {"mrtanav.cli_runs": {"train_recipe": "mrtanav.cli.train", "sweep": "mrtanav.cli.sweep",
                                "sweep_report": "mrtanav.cli.sweep_report"},
           "mrtanav.cli_tools": {"play": "mrtanav.cli.play", "export": "mrtanav.cli.export",
                                 "replay": "mrtanav.cli.replay"}}


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices


def test_every_command_has_its_own_module_with_add_parser_and_run():
    commands = _commands()
    assert list(commands) == ["list", "scenario", "demo", "train", "eval", "play", "export", "replay", "compare",
                              "sweep", "sweep-report"]
    for name, sub in commands.items():
        module = importlib.import_module(f"mrtanav.cli.{name.replace('-', '_')}")
        assert callable(module.add_parser) and callable(module.run), name
        assert sub.get_default("func") is module.run, f"mrtanav {name} does not run {module.__name__}.run"


def test_a_module_adds_only_its_own_command():
    """add_parser on a fresh subparsers object adds exactly the one command, with the same options."""
    full = _commands()
    for name in full:
        module = importlib.import_module(f"mrtanav.cli.{name.replace('-', '_')}")
        sub = argparse.ArgumentParser(prog="mrtanav").add_subparsers()
        module.add_parser(sub)
        assert list(sub.choices) == [name]
        assert sub.choices[name].format_help() == full[name].format_help()


@pytest.mark.parametrize("target", ["mrtanav", "mrtanav.cli"])
def test_python_dash_m_runs_the_command(target):
    proc = subprocess.run([sys.executable, "-m", target, "--version"], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and proc.stdout.strip() == f"mrtanav {mrtanav.__version__}", proc.stderr


def test_python_dash_m_reports_user_errors_like_the_script():
    proc = subprocess.run([sys.executable, "-m", "mrtanav", "compare"], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "mrtanav: error: give either evaluation folders or --methods NAME ... (not both)"


@pytest.mark.parametrize("old", sorted(ALIASES))
def test_deprecated_modules_warn_and_re_export(old):
    sys.modules.pop(old, None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    assert any(issubclass(w.category, DeprecationWarning) and f"{old} is deprecated" in str(w.message)
               for w in caught)
    assert module.__doc__.startswith("Deprecated alias")
    for name, home in ALIASES[old].items():
        assert getattr(module, name).__module__ == home, f"{old}.{name}"


def test_the_package_does_not_import_its_deprecated_aliases():
    code = ("import sys, warnings; warnings.simplefilter('error', DeprecationWarning); import mrtanav.cli; "
            "mrtanav.cli.build_parser(); print(sorted(m for m in sys.modules if m.startswith('mrtanav.cli_')))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and proc.stdout.strip() == "[]", proc.stderr
