"""Progress output for every phase that can take more than a couple of seconds.

One switch for the whole process: :func:`set_quiet` (the CLI's ``--quiet``) silences every bar
and status line. :func:`phase` is a tqdm bar on stderr: with a ``total`` it shows an ETA; without
one it is a status line whose elapsed time keeps ticking (a background refresh), so a long step
with no natural count (writing the report, building a compiled simulator) is never silent.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

_QUIET = False


def set_quiet(quiet: bool) -> None:
    global _QUIET
    _QUIET = bool(quiet)


def is_quiet() -> bool:
    return _QUIET


class _Silent:
    """Stands in for a bar when output is off."""

    n = 0
    total = None

    def update(self, n: int = 1) -> None:
        pass

    def set_postfix_str(self, s: str, refresh: bool = True) -> None:
        pass

    def set_description_str(self, s: str, refresh: bool = True) -> None:
        pass

    def write(self, s: str) -> None:
        pass

    def refresh(self) -> None:
        pass

    def close(self) -> None:
        pass


def bar(desc: str, total: float | None = None, unit: str = "it", leave: bool = True, quiet: bool | None = None,
        **kwargs: Any) -> Any:
    """A tqdm bar on stderr (or a silent stand-in when quiet); the caller closes it."""
    if _QUIET if quiet is None else quiet:
        return _Silent()
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, leave=leave, dynamic_ncols=True, file=sys.stderr, **kwargs)


@contextmanager
def phase(desc: str, total: float | None = None, unit: str = "it", leave: bool = True,
          quiet: bool | None = None) -> Iterator[Any]:
    """``with phase("figures", total=9) as p: ... p.update()``. Without ``total`` the line is
    refreshed twice a second, so its elapsed time moves while the work runs."""
    b = bar(desc, total, unit, leave, quiet, **({} if total is not None else {"bar_format": "{desc}: {elapsed}"}))
    stop = threading.Event()
    ticker = None
    if total is None and not isinstance(b, _Silent):
        def tick() -> None:
            while not stop.wait(0.5):
                b.refresh()
        ticker = threading.Thread(target=tick, daemon=True)
        ticker.start()
    try:
        yield b
    finally:
        stop.set()
        if ticker is not None:
            ticker.join()
        b.close()


def note(text: str) -> None:
    """A status line on stderr (nothing when quiet)."""
    if not _QUIET:
        print(text, file=sys.stderr, flush=True)
