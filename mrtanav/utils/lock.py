"""An exclusive lock on a run or output folder, so that two processes never write into one.

``with FolderLock(folder, "train"):`` holds an OS advisory lock (``fcntl.flock``) on
``folder/.mrtanav.lock`` for the life of the block. The operating system releases it when the
process exits in any way, kill -9 included, so a lock left behind by a dead process never blocks
anyone: the file may remain, but it is not locked. The file records the holder's PID and command,
which the refusal message names. Where ``fcntl`` is missing (Windows), an exclusive-create lock
file with the holder's PID is used instead, and a file whose PID is no longer alive is taken over.
"""

from __future__ import annotations

import json
import os
import sys
import time
from glob import escape as glob_escape
from pathlib import Path
from types import TracebackType

try:
    import fcntl
except ImportError:  # pragma: no cover - not on Linux / macOS
    fcntl = None  # type: ignore[assignment]

LOCK_NAME = ".mrtanav.lock"


class FolderBusyError(ValueError):
    """Another live process holds the folder's lock."""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class FolderLock:
    """Exclusive lock on ``folder`` (created if missing) for ``what`` ("train", "eval", ...)."""

    def __init__(self, folder: str | Path, what: str):
        self.folder, self.what = Path(folder), what
        self.path = self.folder / LOCK_NAME
        self._fd: int | None = None

    def _holder(self) -> str:
        try:
            info = json.loads(self.path.read_text(encoding="utf-8") or "{}")
            return f"process {info.get('pid', '?')} ({info.get('what', '?')}, since {info.get('since', '?')})"
        except (OSError, ValueError):
            return "another process"

    def acquire(self) -> FolderLock:
        self.folder.mkdir(parents=True, exist_ok=True)
        note = json.dumps({"pid": os.getpid(), "what": self.what, "since": time.strftime("%Y-%m-%d %H:%M:%S"),
                           "argv": sys.argv[:6]})
        if fcntl is not None:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise FolderBusyError(f"{self.folder} is in use by {self._holder()}; wait for it to finish or "
                                      "choose another folder") from None
            os.ftruncate(fd, 0)
            os.write(fd, note.encode())
            self._fd = fd
            return self
        for _ in range(2):  # pragma: no cover - the fallback without fcntl
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644)
            except FileExistsError:
                try:
                    pid = int(json.loads(self.path.read_text(encoding="utf-8")).get("pid", -1))
                except (OSError, ValueError):
                    pid = -1
                if pid > 0 and _alive(pid):
                    raise FolderBusyError(f"{self.folder} is in use by {self._holder()}; wait for it to finish or "
                                          "choose another folder") from None
                self.path.unlink(missing_ok=True)  # stale: its process is gone
                continue
            os.write(fd, note.encode())
            self._fd = fd
            return self
        raise FolderBusyError(f"{self.folder}: could not take its lock")  # pragma: no cover

    def release(self) -> None:
        if self._fd is None:
            return
        if fcntl is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
        else:  # pragma: no cover
            os.close(self._fd)
            self.path.unlink(missing_ok=True)
        self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.release()


def remove_leftover_temp_files(folder: str | Path) -> list[Path]:
    """Delete ``.<name>.tmp-<pid>...`` files that an interrupted atomic write left in ``folder``
    (call it while holding the folder's lock: then no live writer owns them)."""
    gone = []
    folder = Path(folder)
    if not folder.is_dir():
        return gone
    for p in folder.glob(".*.tmp-*"):
        if p.is_file():
            p.unlink(missing_ok=True)
            gone.append(p)
    return gone


def remove_dead_writers_temp_files(target: str | Path) -> list[Path]:
    """Delete ``.<name>.tmp-<pid>...`` files beside ``target`` (one output file, no folder lock:
    ``play``, ``export``, ``replay``) whose writing process no longer runs, e.g. one killed with -9."""
    target = Path(target)
    gone = []
    if not target.parent.is_dir():
        return gone
    for p in target.parent.glob(f".{glob_escape(target.name)}.tmp-*"):
        digits = p.name[len(target.name) + 6:].split(".", 1)[0]  # ".<name>.tmp-" is name + 6 characters
        if p.is_file() and digits.isdigit() and int(digits) != os.getpid() and not _alive(int(digits)):
            p.unlink(missing_ok=True)
            gone.append(p)
    return gone
