"""Interrupts that end a long computation but never the writing of its results.

Ctrl-C (SIGINT), ``kill`` / a batch scheduler (SIGTERM) and a closed terminal or SSH session
(SIGHUP) are handled alike: while the guarded work runs, the first of them raises
``KeyboardInterrupt`` (the protocol or training loop stops and keeps what it finished); once
:meth:`InterruptGuard.shield` is called (or inside :meth:`InterruptGuard.deferred`), every
later signal is only noted, so the files being written are finished. A forked worker (the
figure pool) inherits the handler and its state.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator

# the signals that mean "stop, keep what you have": SIGHUP is absent on some platforms
STOP_SIGNALS: tuple[signal.Signals, ...] = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class InterruptGuard:
    """What the guard has seen: ``seen`` (the signal numbers, in order) and whether it is shielded."""

    def __init__(self, note: str) -> None:
        self.note = note
        self.seen: list[int] = []
        self.shielded = False
        self._noted = False
        self._pid = os.getpid()

    @property
    def interrupted(self) -> bool:
        """Whether any stop signal arrived."""
        return bool(self.seen)

    def shield(self) -> None:
        """From now on no signal raises: the results are being written."""
        self.shielded = True

    @contextlib.contextmanager
    def deferred(self) -> Iterator[None]:
        """Shield the block (e.g. a periodic checkpoint write); a signal that arrived meanwhile
        raises ``KeyboardInterrupt`` once the block is done, when it was not shielded before."""
        before, count = self.shielded, len(self.seen)
        self.shielded = True
        try:
            yield
        finally:
            self.shielded = before
        if not before and len(self.seen) > count:
            raise KeyboardInterrupt

    def handle(self, signum: int, frame: object) -> None:
        """The signal handler: raise once before :meth:`shield`, note otherwise."""
        self.seen.append(signum)
        if not self.shielded and len(self.seen) == 1:
            raise KeyboardInterrupt
        if os.getpid() == self._pid and not self._noted:  # the first signal that does not raise
            self._noted = True
            print(self.note, file=sys.stderr, flush=True)


@contextlib.contextmanager
def interrupt_guard(note: str) -> Iterator[InterruptGuard]:
    """Install the handler for :data:`STOP_SIGNALS` for the block, restoring the previous ones after.

    ``note`` is printed (once) for a signal that arrives while the results are written. Outside
    the main thread signals cannot be handled: the guard is inert there (nothing raises)."""
    guard = InterruptGuard(note)
    if threading.current_thread() is not threading.main_thread():
        yield guard
        return
    previous = {sig: signal.signal(sig, guard.handle) for sig in STOP_SIGNALS}
    try:
        yield guard
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
