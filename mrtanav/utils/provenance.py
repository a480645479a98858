"""Where a result came from: package and library versions and the git commit of the checkout."""

from __future__ import annotations

import platform
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

from mrtanav.utils.version import VERSION

ROOT = Path(__file__).resolve().parents[2]


@lru_cache(maxsize=1)
def git_commit() -> str | None:
    """The checkout's commit (with ``-dirty`` when tracked files differ), or None outside a git checkout."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, timeout=10)
        if head.returncode != 0:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True, timeout=10)
        return head.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None


def provenance() -> dict[str, str | None]:
    """What ``results.json`` records under ``provenance``."""
    import torch


    return {"mrtanav": VERSION, "git_commit": git_commit(), "torch": torch.__version__,
            "python": sys.version.split()[0], "machine": f"{platform.system()} {platform.machine()}",
            "threads": str(torch.get_num_threads())}
