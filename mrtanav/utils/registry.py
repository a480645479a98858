"""Name -> object tables behind the package's extension points (tasks, methods, metrics)."""

from __future__ import annotations

from typing import Any, TypeVar

T = TypeVar("T")


def register(table: dict[str, T], item: T, valid: bool, caller: str, expected: str) -> T:
    """Add (or replace) ``item`` under its ``name``; ``valid`` is the caller's type check."""
    if not valid or not getattr(item, "name", ""):
        raise ValueError(f"{caller} needs {expected}, got {item!r}")
    table[item.name] = item  # type: ignore[attr-defined]
    return item


def lookup(table: dict[str, T], name: Any, kind: str) -> T:
    """``table[name]``, or a ValueError naming what is registered."""
    if name not in table:
        raise ValueError(f"unknown {kind} {name!r}; registered: {sorted(table)}")
    return table[name]
