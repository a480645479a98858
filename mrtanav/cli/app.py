"""The ``mrtanav`` parser (one subcommand per module of :mod:`mrtanav.cli`) and :func:`main`, which runs a
command and turns user errors, a closed pipe and a full disk into one line and an exit code."""

from __future__ import annotations

import argparse
import errno
import os
import sys

import mrtanav.cli.compare as compare_cmd
import mrtanav.cli.demo as demo_cmd
import mrtanav.cli.eval as eval_cmd
import mrtanav.cli.export as export_cmd
import mrtanav.cli.list as list_cmd
import mrtanav.cli.play as play_cmd
import mrtanav.cli.replay as replay_cmd
import mrtanav.cli.scenario as scenario_cmd
import mrtanav.cli.sweep as sweep_cmd
import mrtanav.cli.sweep_report as sweep_report_cmd
import mrtanav.cli.train as train_cmd

# one module per command, each with add_parser(subparsers) and run(args), in the order of `mrtanav --help`
COMMANDS = (list_cmd, scenario_cmd, demo_cmd, train_cmd, eval_cmd, play_cmd, export_cmd, replay_cmd, compare_cmd,
            sweep_cmd, sweep_report_cmd)


def build_parser() -> argparse.ArgumentParser:
    """The ``mrtanav`` parser: ``--version`` and every command's subparser."""
    from mrtanav.utils.version import VERSION

    p = argparse.ArgumentParser(prog="mrtanav", description="Multi-robot task allocation and navigation")
    p.add_argument("--version", action="version", version=f"mrtanav {VERSION}")
    sub = p.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run one command; 2 on a user error (a ValueError) or a full disk, 0 when the reader of stdout left."""
    args = build_parser().parse_args(argv)
    from mrtanav.utils.progress import set_quiet

    set_quiet(getattr(args, "quiet", False))
    try:
        if hasattr(args, "threads"):
            from mrtanav.utils.threads import apply_threads

            apply_threads(args.threads)  # train: its config's run.threads applies unless --threads is given
        code = args.func(args)
        sys.stdout.flush()  # a full disk or a closed pipe shows here, not as a traceback at exit
        return code
    except ValueError as err:  # every user error is a ValueError (ConfigError, TensorFileError, ...);
        print(f"mrtanav: error: {err}", file=sys.stderr)  # anything else is a bug and keeps its traceback
        return 2
    except BrokenPipeError:  # `mrtanav list | head -1`: the reader has gone, which is not an error
        _stdout_to_devnull()
        return 0
    except OSError as err:  # a full disk (or quota) is the user's to fix, not a traceback
        if err.errno == errno.ENAMETOOLONG:  # a name given on the command line, wherever it was first used
            name = str(err.filename or "")
            shown = name if len(name) <= 60 else f"{name[:40]}...({len(name)} characters)"
            print(f"mrtanav: error: a file name is too long for this file system: {shown}", file=sys.stderr)
            return 2
        if err.errno not in (errno.ENOSPC, errno.EDQUOT, errno.EIO):
            raise
        where = err.filename if err.filename else "standard output"
        if not err.filename:
            _stdout_to_devnull()
        print(f"mrtanav: error: cannot write to {where} ({err.strerror})", file=sys.stderr)
        return 2


def _stdout_to_devnull() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush at exit cannot fail again."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError):
        pass
