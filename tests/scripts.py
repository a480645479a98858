"""Load a repository script (tools/, benchmarks/, ros2/) as a module by its path, without putting its
folder on ``sys.path``: tests call the scripts' functions directly."""

import importlib.util
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent


def load_script(path: str | Path, name: str | None = None) -> ModuleType:
    """The module of ``path`` (relative to the repository root, or absolute), freshly executed."""
    path = ROOT / path
    spec = importlib.util.spec_from_file_location(name or path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod
