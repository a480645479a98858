"""Progress output for every phase that can take more than a couple of seconds.

One switch for the whole process: :func:`set_quiet` (the CLI's ``--quiet``) silences every bar
and status line. :func:`phase` is a tqdm bar on stderr: with a ``total`` it shows an ETA; without
one it is a status line whose elapsed time keeps ticking (a background refresh), so a long step
with no natural count (writing the report, building a compiled simulator) is never silent.

Off a terminal (stderr redirected to a file or a pipe, as in CI or ``nohup ... > run.log``) a bar
is a :class:`PlainBar` instead: plain lines, no carriage returns or cursor codes. Each phase says
once that it started, then one line every ``PLAIN_EVERY_S`` seconds while it runs (count, total,
rate, elapsed), and one line when a counted phase ends.
"""

from __future__ import annotations

import sys
import threading
import time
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


PLAIN_EVERY_S = 30.0  # seconds between two progress lines off a terminal


def _count(x: float) -> str:
    return f"{x:,.0f}" if float(x).is_integer() else f"{x:,.1f}"


class PlainBar:
    """The part of tqdm's interface the package uses, printed as plain periodic lines (for stderr
    that is not a terminal): a start line, a line every ``every_s`` seconds, an end line."""

    def __init__(self, desc: str, total: float | None = None, unit: str = "it", initial: float = 0,
                 file: Any = None, every_s: float = PLAIN_EVERY_S, **_: Any):
        self.desc, self.total, self.unit, self.n = desc, total, unit, initial
        self.file = sys.stderr if file is None else file
        self.every_s, self.postfix = float(every_s), ""
        self._t0 = self._last = time.monotonic()
        self._start_n, self._closed = initial, False
        self._print(f"{desc}: started" + (f" ({_count(initial)}/{_count(total)} {unit})" if total else ""))

    @property
    def format_dict(self) -> dict[str, float]:
        return {"elapsed": time.monotonic() - self._t0, "n": self.n, "total": self.total or 0}

    def _print(self, text: str) -> None:
        print(text, file=self.file, flush=True)

    def _status(self, done: bool = False) -> str:
        elapsed = time.monotonic() - self._t0
        parts = [f"{self.desc}: done," if done else f"{self.desc}:"]
        if self.total:
            rate = (self.n - self._start_n) / elapsed if elapsed > 0 else 0.0
            parts.append(f"{_count(self.n)}/{_count(self.total)} {self.unit} ({100 * self.n / self.total:.0f}%), "
                         f"{rate:,.1f} {self.unit}/s,")
        parts.append(f"{elapsed:.0f} s elapsed" + (f", {self.postfix}" if self.postfix else ""))
        return " ".join(parts)

    def refresh(self) -> None:
        now = time.monotonic()
        if not self._closed and now - self._last >= self.every_s:
            self._last = now
            self._print(self._status())

    def update(self, n: float = 1) -> None:
        self.n += n
        self.refresh()

    def set_postfix_str(self, s: str, refresh: bool = True) -> None:
        self.postfix = s

    def set_postfix(self, ordered_dict: dict | None = None, refresh: bool = True, **kwargs: Any) -> None:
        self.postfix = ", ".join(f"{k}={v}" for k, v in {**(ordered_dict or {}), **kwargs}.items())

    def set_description_str(self, s: str, refresh: bool = True) -> None:
        self.desc = s

    def write(self, s: str) -> None:
        self._print(s)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            if self.total or time.monotonic() - self._t0 >= self.every_s:
                self._print(self._status(done=True))


def on_terminal() -> bool:
    """Whether stderr is a terminal (tqdm's redrawn bars); otherwise plain lines."""
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def bar(desc: str, total: float | None = None, unit: str = "it", leave: bool = True, quiet: bool | None = None,
        **kwargs: Any) -> Any:
    """A tqdm bar on stderr (a :class:`PlainBar` off a terminal, a silent stand-in when quiet); the
    caller closes it."""
    if _QUIET if quiet is None else quiet:
        return _Silent()
    if not on_terminal():
        return PlainBar(desc, total, unit, initial=kwargs.get("initial", 0))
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
    if total is None and not isinstance(b, _Silent):  # a PlainBar prints only every PLAIN_EVERY_S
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
