"""Command line: ``mrtanav list | demo | train | eval | play | export | replay | compare | sweep | sweep-report``.

One module per command (``mrtanav.cli.<command>``, ``-`` written ``_``), each with ``add_parser(subparsers)``
and ``run(args) -> int``; the options several commands share are in :mod:`mrtanav.cli.common`, the parser
and :func:`main` in :mod:`mrtanav.cli.app`."""

from mrtanav.cli.app import build_parser, main
from mrtanav.cli.common import POLICY_HELP

__all__ = ["POLICY_HELP", "build_parser", "main"]
