"""utils.signals: the first stop signal raises, a shielded block only notes, a deferred block
raises after it is done; SIGHUP is handled like SIGINT and SIGTERM; handlers are restored."""

import os
import signal

import pytest

from mrtanav.utils.signals import STOP_SIGNALS, interrupt_guard

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGHUP"), reason="a platform without SIGHUP")


def _send(sig: int) -> None:
    """Deliver ``sig`` to this process; Python runs the handler before the next bytecode."""
    os.kill(os.getpid(), sig)
    signal.getsignal(sig)  # a bytecode boundary: the handler has run


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", 0)],
                         ids=["sigint", "sigterm", "sighup"])
def test_the_first_signal_raises_and_later_ones_are_noted(sig, capsys):
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    with interrupt_guard("NOTE") as guard:
        with pytest.raises(KeyboardInterrupt):
            _send(sig)
        _send(sig)  # the loop has stopped: no second raise
        _send(sig)
        assert guard.seen == [sig] * 3 and guard.interrupted
    assert capsys.readouterr().err.count("NOTE") == 1
    assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == before


def test_a_shielded_block_is_never_interrupted(capsys):
    with interrupt_guard("NOTE") as guard:
        guard.shield()
        written = []
        for sig in (signal.SIGHUP, signal.SIGTERM, signal.SIGINT):
            _send(sig)
            written.append(sig)
        assert written == [signal.SIGHUP, signal.SIGTERM, signal.SIGINT] and len(guard.seen) == 3
    assert capsys.readouterr().err.count("NOTE") == 1


def test_a_deferred_block_finishes_then_raises():
    steps = []
    with interrupt_guard("NOTE") as guard:
        with pytest.raises(KeyboardInterrupt):
            with guard.deferred():
                _send(signal.SIGTERM)
                steps.append("written")  # the write is not cut short
        assert steps == ["written"] and not guard.shielded
        with guard.deferred():  # no signal: nothing raised
            steps.append("again")
        guard.shield()
        with guard.deferred():  # already shielded (the final files): stays shielded, never raises
            _send(signal.SIGINT)
        assert guard.shielded
    assert steps == ["written", "again"]
