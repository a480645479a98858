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


def check_out_folder(path: str | Path, what: str = "--out") -> Path:
    """Refuse, before anything runs, an output folder that cannot be created or written: an empty
    name, an existing file, a parent that is a file, or a read-only folder (tested by creating
    and deleting a probe file). Creates the folder."""
    if str(path).strip() == "":
        raise ValueError(f"{what}: an empty folder name")
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{what} {path}: exists and is not a folder")
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ValueError(f"{what} {path}: {parent} is a file, not a folder")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise ValueError(f"{what} {path}: cannot write there ({err.strerror or err})") from None
    return path


def regenerate(documents: dict[Path, str], mode: str, tool: str, root: Path) -> None:
    """The ``--write`` / ``--check`` step of a table generator: ``documents`` maps each file to its
    regenerated text; "write" rewrites the files that differ, "check" exits with the list of stale
    ones (relative to ``root``) and the command that refreshes them."""
    stale = [path for path, text in documents.items() if text != Path(path).read_text(encoding="utf-8")]
    if mode == "write":
        for path in stale:
            write_text(path, documents[path])
    elif mode == "check" and stale:
        raise SystemExit(f"out of date (run python {tool} --write): "
                         + ", ".join(str(Path(p).relative_to(root)) for p in stale))


def generator_main(doc: str, documents: Callable[[], dict[Path, str]], preview: Callable[[], str], tool: str,
                   root: Path) -> None:
    """The command line of a table generator (``tools/*_card.py``, ``benchmarks/tables.py``):
    without options print ``preview()``; ``--write`` rewrites the ``documents()`` that differ,
    ``--check`` exits naming the stale ones (:func:`regenerate`)."""
    import argparse

    p = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    g = p.add_mutually_exclusive_group()
    g.add_argument("--write", action="store_true", help="rewrite the generated blocks that differ")
    g.add_argument("--check", action="store_true", help="exit 1 naming the documents that are out of date")
    args = p.parse_args()
    if args.write or args.check:
        regenerate(documents(), "write" if args.write else "check", tool, root)
    else:
        print(preview())

