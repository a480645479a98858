"""Typed, validated config objects built from plain dicts (YAML).

Every config section in mrtanav is a frozen dataclass. :func:`from_dict` builds one from a
mapping and refuses, with a :class:`ConfigError` that names the key, the value and what is
allowed: unknown keys, values of the wrong type, and values outside the range or choices
declared in the field's metadata (``range=(lo, hi)``, ``choices=(...)``).
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from collections.abc import Mapping
from typing import Any, TypeVar, Union, get_args, get_origin

T = TypeVar("T")


class ConfigError(ValueError):
    """A config value was refused; the message names the key and what is allowed."""


def spec(default: Any = dataclasses.MISSING, *, range: tuple[float | None, float | None] | None = None,
         choices: tuple[Any, ...] | None = None, doc: str = "", default_factory: Any = dataclasses.MISSING) -> Any:
    """A dataclass field with validation metadata (``range`` is inclusive; ``None`` = open)."""
    meta = {"range": range, "choices": choices, "doc": doc}
    if default_factory is not dataclasses.MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _type_name(tp: Any) -> str:
    if isinstance(tp, type):
        return tp.__name__
    return str(tp).replace("typing.", "")


_SCALARS = (bool, int, float, str)


def _coerce(value: Any, tp: Any, key: str) -> Any:
    """Check ``value`` against annotation ``tp``; return it (ints are accepted for floats)."""
    origin = get_origin(tp)
    if tp is Any:
        return value
    if origin in (Union, types.UnionType):
        return _coerce_union(value, tp, key)
    if dataclasses.is_dataclass(tp):
        if isinstance(value, tp):
            return value
        if not isinstance(value, Mapping):
            raise ConfigError(f"{key}: expected a mapping for section {tp.__name__}, got {value!r}")
        return from_dict(tp, value, prefix=key)
    if origin in (list, tuple):
        return _coerce_sequence(value, tp, origin, key)
    if origin is dict:
        if not isinstance(value, Mapping):
            raise ConfigError(f"{key}: expected a mapping, got {value!r}")
        return dict(value)
    if any(tp is t for t in _SCALARS):
        return _coerce_scalar(value, tp, key)
    if isinstance(tp, type) and not isinstance(value, tp):
        raise ConfigError(f"{key}: expected {_type_name(tp)}, got {value!r}")
    return value


def _coerce_union(value: Any, tp: Any, key: str) -> Any:
    """``value`` as the first member of the union ``tp`` that takes it (None for an optional)."""
    args = get_args(tp)
    if value is None and type(None) in args:
        return None
    sections = [a for a in args if dataclasses.is_dataclass(a)]
    if len(sections) == 1 and isinstance(value, Mapping):  # an optional section: its own, precise errors
        return _coerce(value, sections[0], key)
    for arg in args:
        if arg is type(None):
            continue
        try:
            return _coerce(value, arg, key)
        except ConfigError:
            continue
    raise ConfigError(f"{key}: {value!r} is not one of {_type_name(tp)}")


def _coerce_sequence(value: Any, tp: Any, origin: Any, key: str) -> list | tuple:
    """``value`` as the list or tuple ``tp`` (a fixed-length tuple, or items of one type)."""
    if not isinstance(value, (list, tuple)):
        raise ConfigError(f"{key}: expected a list, got {value!r}")
    args = get_args(tp)
    if origin is tuple and args and args[-1] is not Ellipsis:
        if len(value) != len(args):
            raise ConfigError(f"{key}: expected {len(args)} items, got {len(value)} ({value!r})")
        return tuple(_coerce(v, a, f"{key}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
    inner = args[0] if args else Any
    items = [_coerce(v, inner, f"{key}[{i}]") for i, v in enumerate(value)]
    return tuple(items) if origin is tuple else items



def _coerce_scalar(value: Any, tp: type, key: str) -> Any:
    """``value`` as the scalar ``tp`` (bool, int, float or str): no bool for a number, no NaN or inf."""
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true/false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        if not math.isfinite(float(value)):
            raise ConfigError(f"{key}: expected a finite number, got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise ConfigError(f"{key}: expected a string, got {value!r}")
    return value


def _check_meta(value: Any, meta: Mapping[str, Any], key: str) -> None:
    choices = meta.get("choices")
    if choices is not None and value not in choices:
        raise ConfigError(f"{key}: {value!r} is not allowed; choose one of {list(choices)}")
    rng = meta.get("range")
    if rng is not None and value is not None and isinstance(value, (int, float)):
        lo, hi = rng
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            lo_s = "-inf" if lo is None else repr(lo)
            hi_s = "inf" if hi is None else repr(hi)
            raise ConfigError(f"{key}: {value!r} is out of range; allowed [{lo_s}, {hi_s}]")


def from_dict(cls: type[T], data: Mapping[str, Any] | None, prefix: str = "") -> T:
    """Build dataclass ``cls`` from ``data``, validating every key (see module doc)."""
    data = {} if data is None else data
    if not isinstance(data, Mapping):
        raise ConfigError(f"{prefix or cls.__name__}: expected a mapping, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    unknown = [k for k in data if k not in fields]
    if unknown:
        where = f"{prefix}." if prefix else ""
        raise ConfigError(
            f"unknown key '{where}{unknown[0]}'; allowed keys: {sorted(fields)}")
    kwargs = {}
    for name, value in data.items():
        key = f"{prefix}.{name}" if prefix else name
        coerced = _coerce(value, hints[name], key)
        _check_meta(coerced, fields[name].metadata, key)
        kwargs[name] = coerced
    for name, f in fields.items():
        if name not in kwargs and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            key = f"{prefix}.{name}" if prefix else name
            raise ConfigError(f"missing required key {key!r}")
    try:
        obj = cls(**kwargs)
    except ValueError as err:  # a cross-field check of the section: name the section (and field)
        if not prefix:
            raise
        msg = str(err)
        head = re.match(r"[A-Za-z_]\w*", msg)
        raise ConfigError(f"{prefix}.{msg}" if head and head.group(0) in fields else f"{prefix}: {msg}") from None
    for name, f in fields.items():  # defaults are validated too (cheap, catches bad code defaults)
        if name not in kwargs:
            key = f"{prefix}.{name}" if prefix else name
            _check_meta(getattr(obj, name), f.metadata, key)
    return obj


def to_dict(obj: Any) -> Any:
    """Plain-Python (YAML-safe) view of a config dataclass."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_dict(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_dict(v) for k, v in obj.items()}
    return obj
