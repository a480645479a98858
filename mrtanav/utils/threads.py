"""How many CPU threads torch may use (``--threads`` on every command).

On small shared machines torch's default (one intra-op thread per core) is much slower than one
thread: the simulator's kernels are small, so threads mostly wait for each other and for other
processes (``benchmarks/threads.py`` measures 1 thread against all cores, idle and loaded; the
figures and the choice are in ``docs/threads.md``). mrtanav therefore uses
:data:`DEFAULT_THREADS` unless told otherwise: ``--threads N``, a training config's
``run.threads``, or the environment variable ``MRTANAV_THREADS``.
"""

from __future__ import annotations

import os

DEFAULT_THREADS = 1
ENV_VAR = "MRTANAV_THREADS"


def resolve_threads(requested: int | None) -> int:
    """``requested`` if given, else ``$MRTANAV_THREADS``, else :data:`DEFAULT_THREADS`; refused
    (ValueError naming the source) unless an integer in [1, 1024]."""
    source, value = "--threads", requested
    if value is None:
        text = os.environ.get(ENV_VAR)
        if text is None or not text.strip():
            return DEFAULT_THREADS
        source = ENV_VAR
        try:
            value = int(text)
        except ValueError:
            raise ValueError(f"{ENV_VAR} must be an integer in [1, 1024], got {text!r}") from None
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 1024:
        raise ValueError(f"{source} must be an integer in [1, 1024], got {value!r}")
    return value


def apply_threads(requested: int | None) -> int:
    """Set torch's intra-op thread count (see :func:`resolve_threads`); returns it."""
    import torch

    n = resolve_threads(requested)
    if torch.get_num_threads() != n:
        torch.set_num_threads(n)
    return n
