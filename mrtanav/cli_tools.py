"""Deprecated alias of :mod:`mrtanav.cli.play`, :mod:`mrtanav.cli.export` and :mod:`mrtanav.cli.replay`
(their ``run``), kept for one release."""

import warnings

from mrtanav.cli.export import run as export
from mrtanav.cli.play import run as play
from mrtanav.cli.replay import run as replay

__all__ = ["export", "play", "replay"]

warnings.warn("mrtanav.cli_tools is deprecated; use mrtanav.cli.play, mrtanav.cli.export and mrtanav.cli.replay",
              DeprecationWarning, stacklevel=2)
