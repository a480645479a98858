"""How a full lidar scan is computed fast: ``torch.compile`` for large batches, eager otherwise.

The ray cast is ~40 element-wise passes over (B, N, R) arrays. At a few thousand readings per
scan a step is bound by the fixed cost of each tensor operation, and compiling gains nothing;
at hundreds of thousands it is bound by memory traffic, and ``torch.compile`` (which fuses the
passes into one loop) is the fastest path. ``compile=None`` (the default everywhere) decides by
size: a simulator whose full scan has at least :data:`AUTO_COMPILE_READINGS` readings compiles
(1024 envs x 2 robots x 360 beams = 737,280 do; 32 x 2 x 360 = 23,040 do not), the others run
eager, in cache-sized env blocks (``Simulator.SCAN_CHUNK``).

Compiling costs tens of seconds the first time on a machine (``benchmarks/sim_throughput.py``
measures it); TorchInductor keeps the compiled kernel in its on-disk cache
(``TORCHINDUCTOR_CACHE_DIR``, by default under the system temp folder), so a later process with
the same shapes starts in a few seconds. Where compiling is not possible (no C++ compiler, an
unsupported device), the first call warns once and the scan runs eager. A compiled scan may
differ from the eager one in the last bits of a reading (fused arithmetic), so results are
reproducible for a given ``num_envs`` and ``compile`` setting, not across them.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable
from typing import Any

import torch

AUTO_COMPILE_READINGS = 1 << 18  # readings per full scan from which compile=None compiles
_announced: set[str] = set()  # one note per process and label


def resolve_compile(compile: bool | None, num_envs: int, n_robots: int, beams: int) -> bool:
    """The ``compile`` setting a simulator of this size runs with (``None`` = decide by size)."""
    if compile is not None and not isinstance(compile, bool):
        raise ValueError(f"compile must be true, false or null (decide by size), got {compile!r}")
    if compile is None:
        return num_envs * n_robots * beams >= AUTO_COMPILE_READINGS
    return compile


class CompiledOrEager:
    """``torch.compile(fn)``, falling back to ``fn`` (with one warning) if compiling fails.
    ``dynamic`` compiles one kernel for all input shapes (the culled cast's K and W vary)."""

    def __init__(self, fn: Callable[..., Any], label: str, dynamic: bool = False):
        self.fn, self.label = fn, label
        self.compiled: Callable[..., Any] | None = torch.compile(fn, dynamic=dynamic)
        self._first = True

    def __call__(self, *args: Any) -> Any:
        if self.compiled is None:
            return self.fn(*args)
        if self._first and self.label not in _announced:
            _announced.add(self.label)
            print(f"mrtanav: compiling {self.label} with torch.compile (slow the first time on a machine, a few "
                  "seconds once cached; compile=False turns it off)", file=sys.stderr, flush=True)
        try:
            out = self.compiled(*args)
        except Exception as exc:  # noqa: BLE001 - any compile failure (no compiler, backend) -> eager
            if not self._first:
                raise
            warnings.warn(f"torch.compile of {self.label} failed ({type(exc).__name__}: {exc}); running it eager",
                          RuntimeWarning, stacklevel=2)
            self.compiled = None
            return self.fn(*args)
        self._first = False
        return out
