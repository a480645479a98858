"""Key-by-key differences of two nested config dicts (resume checks, run records)."""

from __future__ import annotations


def differences(a: dict, b: dict, prefix: str = "", names: tuple[str, str] = ("checkpoint", "given")) -> list[str]:
    """``key: <names[0]> a vs <names[1]> b`` for every leaf that differs, in key order."""
    out = []
    for k in sorted(set(a) | set(b), key=str):
        key = f"{prefix}{k}"
        if isinstance(a.get(k), dict) and isinstance(b.get(k), dict):
            out += differences(a[k], b[k], key + ".", names)
        elif a.get(k) != b.get(k):
            out.append(f"{key}: {names[0]} {a.get(k)!r} vs {names[1]} {b.get(k)!r}")
    return out
