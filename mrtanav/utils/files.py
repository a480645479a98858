"""Atomic file writes: write a temporary file beside the target, flush it to disk, rename it.

A reader (or a crash) sees either the old file or the new one, never a half-written file. Every
text, JSON, CSV, YAML and figure file the package writes goes through :func:`atomic_write`.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str = "") -> Iterator[Path]:
    """A temporary path to write to; on success it replaces ``path`` (``suffix`` keeps a file
    extension that a writer such as ``savefig`` or ``np.savez`` looks at)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}{suffix}")
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write(path: str | Path, write: Callable[[IO[str]], Any], newline: str | None = None) -> None:
    """Call ``write(fh)`` on a text file handle and move the result over ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "w", newline=newline, encoding="utf-8") as fh:
        write(fh)


def write_text(path: str | Path, text: str) -> None:
    atomic_write(path, lambda fh: fh.write(text))


def json_safe(obj: Any) -> Any:
    """Non-finite floats become ``null``; numpy scalars become Python numbers."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return json_safe(obj.item())
    return obj


def write_json(path: str | Path, data: Any) -> None:
    write_text(path, json.dumps(json_safe(data), indent=2))


def write_csv(path: str | Path, header: Iterable[str], rows: Iterable[Iterable[Any]]) -> None:
    def _write(fh: IO[str]) -> None:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)

    atomic_write(path, _write, newline="")
