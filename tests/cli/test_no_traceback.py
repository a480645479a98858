"""Every command, every option, a set of bad values: a refusal in one line (exit 2) or, for a value
that is in fact valid, the start of the work; never a traceback.

Each case replaces one option (or positional) of a minimal valid command line by a bad value. The
work itself is cut off at its start (the first environment built, the ONNX export, the Ray tuner)
by a sentinel, so a case takes milliseconds unless the value was accepted and loading began."""

from __future__ import annotations

import argparse
import contextlib
import io

import pytest

from mrtanav.cli import main
from mrtanav.cli.app import build_parser

# values that no option accepts ("" also no name or path); each must be refused before any work starts
NEVER_VALID = [""]
NEVER_VALID_NUMBER = ["nan", "9" * 200, "-1e999", "ten"]  # ... nor any numeric option
# values that some options accept (a name, a path to create, a number): no traceback, whatever happens
ODD = ["-1", "0", "1e999", "inf", "/nonexistent-mrtanav/a/b", "x" * 300, "..", "-", ",", "a=b", "/dev/null",
       "/proc/mrtanav"]


class WorkStarted(BaseException):  # noqa: N818 - not an error: the sentinel that ends a case
    """Raised where a command's real work would begin: the arguments were accepted."""


def _templates(tmp) -> dict[str, list[str]]:
    """A minimal valid command line per command (its paths inside ``tmp``)."""
    return {
        "list": ["list"],
        "scenario show": ["scenario", "show", "paper-test"],
        "scenario draw": ["scenario", "draw", "paper-test", "--out", f"{tmp}/w.png"],
        "demo": ["demo", "--out", f"{tmp}/demo", "--sim-hours", "0.001", "--envs", "1", "--quiet"],
        "train": ["train", "fast", "--out", f"{tmp}/run", "--steps", "64", "--quiet"],
        "eval": ["eval", "--policy", "random", "--scenario", "paper-test", "--sim-hours", "0.001", "--envs", "1",
                 "--out", f"{tmp}/ev", "--quiet"],
        "play": ["play", "--policy", "random", "--scenario", "paper-test", "--out", f"{tmp}/p.gif", "--quiet"],
        "export": ["export", "--policy", "pretrained", "--scenario", "paper-test", "--out", f"{tmp}/p.onnx",
                   "--check", "0", "--quiet"],
        "replay": ["replay", f"{tmp}/bag", "--policy", f"{tmp}/p.onnx", "--out", f"{tmp}/r.csv", "--quiet"],
        "compare": ["compare", "--methods", "random", "nearest-goal", "--scenario", "paper-test", "--sim-hours",
                    "0.001", "--envs", "1", "--out", f"{tmp}/cmp", "--quiet"],
        "sweep": ["sweep", f"{tmp}/spec.yaml", "--out", f"{tmp}/sw", "--quiet"],
        "sweep-report": ["sweep-report", f"{tmp}/sw"],
    }


def _numeric(action: argparse.Action) -> bool:
    """Whether ``action`` takes a number (its type turns "1" into an int or float)."""
    try:
        return action.type is not None and isinstance(action.type("1"), (int, float))
    except (argparse.ArgumentTypeError, ValueError, TypeError):
        return False


def _options(command: str) -> list[tuple[str | None, str, bool]]:
    """(option string or None for a positional, dest, numeric) of every option of ``command`` (e.g.
    "eval", "scenario draw") that takes a value."""
    parser: argparse.ArgumentParser = build_parser()
    for word in command.split():
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub.choices[word]
    out = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)) or action.nargs == 0:
            continue
        out.append((action.option_strings[0] if action.option_strings else None, action.dest, _numeric(action)))
    return out


def _with(template: list[str], option: str | None, dest: str, value: str) -> list[str]:
    """``template`` with ``option``'s value (or the positional ``dest``'s) replaced by ``value``."""
    argv = list(template)
    if option is None:  # positionals: the first word after the command(s) that is not an option
        start = 2 if argv[0] == "scenario" else 1
        if start < len(argv) and not argv[start].startswith("-"):
            argv[start] = value
        else:
            argv.insert(start, value)
        return argv
    if option in argv:
        i = argv.index(option)
        j = i + 1
        while j < len(argv) and not argv[j].startswith("--"):
            j += 1
        return argv[:i + 1] + [value] + argv[j:]
    return argv + [option, value]


def _run(argv: list[str]) -> tuple[str, int | None, str]:
    """("refused" | "started" | "ran", exit code, stderr) of ``mrtanav argv``; any other exception
    escapes (it would have been a traceback)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else 2
        except WorkStarted:
            return "started", None, err.getvalue()
    return ("refused" if code == 2 else "ran"), code, err.getvalue()


@pytest.fixture
def sentinels(monkeypatch, tmp_path):
    """Cut every command off where its work would begin; relative paths land in ``tmp_path``."""
    import torch

    import mrtanav.sweep.runner as runner
    from mrtanav.env.vec_env import BatchedEnv

    def stop(*args, **kwargs):
        raise WorkStarted

    monkeypatch.setattr(BatchedEnv, "__init__", stop)
    monkeypatch.setattr(torch.onnx, "export", stop)
    monkeypatch.setattr(runner, "_tune", stop)
    monkeypatch.chdir(tmp_path)


COMMANDS = ["list", "scenario show", "scenario draw", "demo", "train", "eval", "play", "export", "replay",
            "compare", "sweep", "sweep-report"]


@pytest.mark.parametrize("command", COMMANDS)
def test_no_command_answers_a_bad_value_with_a_traceback(command, tmp_path, sentinels):
    template = _templates(tmp_path)[command]
    seen = []
    for option, dest, numeric in _options(command):
        never = NEVER_VALID + (NEVER_VALID_NUMBER if numeric else [])
        for value in never + ODD + ([] if numeric else NEVER_VALID_NUMBER):
            argv = _with(template, option, dest, value)
            try:
                outcome, code, err = _run(argv)
            except Exception as exc:  # noqa: BLE001 - the bug this test looks for
                pytest.fail(f"mrtanav {' '.join(a[:30] for a in argv)}: {type(exc).__name__}: {exc}")
            assert "Traceback" not in err, argv
            if outcome == "refused":
                last = err.strip().splitlines()[-1] if err.strip() else ""
                assert "error:" in last and len(last) < 1500, (argv, err[-600:])
            elif value in never:
                pytest.fail(f"mrtanav {' '.join(a[:30] for a in argv)}: {value[:20]!r} for {option or dest} "
                            f"was accepted ({outcome})")
            seen.append((option or dest, value[:12], outcome))
    assert any(outcome == "refused" for *_, outcome in seen), f"{command}: nothing was refused"


@pytest.mark.parametrize("command", COMMANDS)
def test_missing_and_unknown_arguments_are_one_line(command, sentinels):
    for argv in (command.split(), [*command.split(), "--no-such-option"], [*command.split(), "--threads"]):
        outcome, code, err = _run(argv)
        assert "Traceback" not in err
        if outcome == "refused":
            assert "error:" in err.strip().splitlines()[-1]
        else:  # only `list` and `demo` run with no arguments at all
            assert argv in (["list"], ["demo"]) and outcome in ("ran", "started"), (argv, outcome, err[-400:])
