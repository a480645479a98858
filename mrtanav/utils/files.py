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

from mrtanav.utils.lock import remove_dead_writers_temp_files


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str = "") -> Iterator[Path]:
    """A temporary path to write to; on success it replaces ``path`` (``suffix`` keeps a file
    extension that a writer such as ``savefig`` or ``np.savez`` looks at). Temporary files of
    ``path`` that a writer killed earlier (kill -9) left are removed first."""
    path = Path(path)
    remove_dead_writers_temp_files(path)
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



NAME_MAX = 255  # bytes in one name (ext4, xfs, btrfs, tmpfs, APFS)
PATH_MAX = 4096  # bytes in a whole path (Linux)
NAME_SPARE = 40  # room a name needs beside it: the temporary file of atomic_path, a companion such as ".json"


def check_in_path(path: str | Path, what: str) -> Path:
    """A path to read, refused (``ValueError`` naming ``what``) when no file system could hold it: a
    whole path over PATH_MAX bytes or one name over NAME_MAX; the file itself is not looked at."""
    text = os.fspath(path)
    size = len(os.fsencode(text))
    if size > PATH_MAX:
        raise ValueError(f"{what}: the path is {size} bytes long; at most {PATH_MAX} are allowed")
    for part in Path(text).parts:
        if len(os.fsencode(part)) > NAME_MAX:
            raise ValueError(f"{what}: the name {part[:20]!r}... is {len(os.fsencode(part))} bytes long; "
                             f"file systems allow {NAME_MAX}")
    return Path(text)


def check_out_path(path: str | Path, what: str = "--out", kind: str = "file",
                   suffixes: tuple[str, ...] | None = None) -> Path:
    """Refuse, before any work starts, an output path that cannot be written, in one line naming
    ``what``: an empty name, a path over PATH_MAX bytes or a name over NAME_MAX (less the room the
    temporary file needs), an existing folder where a file is meant (``kind`` "file") or an existing
    file where a folder is meant (``kind`` "folder"), a file name without one of ``suffixes``, a
    file in the way of a parent, or a nearest existing parent that cannot be written (tested by
    creating and deleting a probe file there). Creates nothing; returns the path."""
    if kind not in ("file", "folder"):
        raise ValueError(f"kind must be 'file' or 'folder', got {kind!r}")
    if str(path).strip() == "":
        raise ValueError(f"{what}: an empty {'file' if kind == 'file' else 'folder'} name")
    path = Path(path)
    size = len(os.fsencode(str(path.absolute())))
    if size > PATH_MAX:
        raise ValueError(f"{what}: the path is {size} bytes long; at most {PATH_MAX} are allowed")
    for part in path.parts:
        if len(os.fsencode(part)) > NAME_MAX - NAME_SPARE:
            raise ValueError(f"{what}: the name {part[:40]}... is {len(os.fsencode(part))} bytes long; at most "
                             f"{NAME_MAX - NAME_SPARE} are allowed (file systems allow {NAME_MAX}, less room for "
                             "the temporary file)")
    if kind == "file" and path.is_dir():
        want = f" ending in {' or '.join(suffixes)}" if suffixes else ""
        raise ValueError(f"{what} {path}: is a folder; give a file name{want}")
    if kind == "folder" and path.exists() and not path.is_dir():
        raise ValueError(f"{what} {path}: exists and is not a folder")
    if suffixes and path.suffix.lower() not in suffixes:
        raise ValueError(f"{what} must end in {' or '.join(suffixes)}, got {path.name!r}")
    if path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"{what} {path}: exists and cannot be written")
    _check_parent_writable(path, what)
    return path


def _check_parent_writable(path: Path, what: str) -> None:
    """The nearest existing parent of ``path`` is a folder in which a file can be created."""
    for parent in path.parents:  # as given (a relative path ends at ".", which exists)
        if parent.exists():
            if not parent.is_dir():
                if parent == path.parent:
                    raise ValueError(f"{what} {parent}: exists and is not a folder")
                raise ValueError(f"{what} {path}: {parent} is a file, not a folder")
            probe = parent / f".write-test-{os.getpid()}"
            try:
                probe.write_bytes(b"")
                probe.unlink()
            except OSError as err:
                raise ValueError(f"{what} {path}: cannot write in {parent} ({err.strerror or err})") from None
            return


def check_out_file(path: str | Path, what: str = "--out", suffixes: tuple[str, ...] | None = None) -> Path:
    """:func:`check_out_path` of an output file (``suffixes``: the allowed extensions, lower case)."""
    return check_out_path(path, what, "file", suffixes)
