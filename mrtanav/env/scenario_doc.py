"""The generated blocks of ``docs/scenarios.md``: every scenario key, a new-scenario template, the gallery.

Every key is read from the config classes (:class:`~mrtanav.env.config.ScenarioConfig` and the
sections below it): its dotted path, type, allowed range or choices (the ``spec(...)`` metadata),
default and meaning. The meaning is the field's ``spec(doc=...)``; fields declared without one take
theirs from :data:`MEANINGS` (``tests/env/test_scenario_doc.py`` fails when a key has neither, or
both). ``tools/scenario_doc.py --write`` splices the blocks and redraws the gallery's pictures
(:mod:`mrtanav.env.world_plot`); ``--check`` fails when the page is stale or a picture is missing.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import types
import typing
from pathlib import Path
from typing import Any, Union, get_args, get_origin

from mrtanav.env.config import ScenarioConfig, load_scenario, scenario_names
from mrtanav.env.scenario_meanings import MEANINGS, TEMPLATE
from mrtanav.sim.config import ArenaConfig, MoverConfig
from mrtanav.utils.markdown import splice_all, table

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "scenarios.md"
GALLERY = ROOT / "docs" / "scenarios"
TOOL = "tools/scenario_doc.py"
PICTURE_PX = 320
ITEMS = {"geometry.movers": MoverConfig}  # list fields whose items are sections: documented as key[].field


@dataclasses.dataclass(frozen=True)
class Key:
    """One scenario key: its dotted path, type, allowed values, default and meaning."""

    path: str
    type: str
    allowed: str
    default: str
    meaning: str


def type_name(tp: Any) -> str:
    """A YAML reader's name of annotation ``tp``: ``number``, ``[x, y]`` lists, ``... or null``."""
    origin, args = get_origin(tp), get_args(tp)
    if origin in (Union, types.UnionType):
        names = [type_name(a) for a in args if a is not type(None)]
        return " or ".join(names) + (" or null" if type(None) in args else "")
    if origin is tuple and args and args[-1] is not Ellipsis:
        return "[" + ", ".join(type_name(a) for a in args) + "]"
    if origin in (list, tuple):
        return f"list of {type_name(args[0]) if args else 'values'}"
    if dataclasses.is_dataclass(tp):
        return "mapping"
    names = {float: "number", int: "integer", str: "string", bool: "true/false"}
    return names.get(tp, getattr(tp, "__name__", str(tp)))


def yaml_value(value: Any) -> str:
    """``value`` as written in YAML (``null``, ``true``, ``0.2``, ``[]``, ``"episode"``)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    return str(value)


def _allowed(meta: typing.Mapping[str, Any]) -> str:
    """The ``range`` (inclusive) or ``choices`` of a field's ``spec(...)``, or an empty string."""
    if meta.get("choices"):
        return ", ".join(yaml_value(c) for c in meta["choices"])
    rng = meta.get("range")
    if rng is None:
        return ""
    lo, hi = ("-inf" if rng[0] is None else f"{rng[0]:g}"), ("inf" if rng[1] is None else f"{rng[1]:g}")
    return f"[{lo}, {hi}]"


def _default(f: dataclasses.Field) -> Any:
    """The default value of field ``f`` (a factory is called)."""
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    return f.default


def keys(cls: type = ScenarioConfig, prefix: str = "") -> list[Key]:
    """Every leaf key of ``cls`` (a config section), depth first in declaration order."""
    out: list[Key] = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        path = f"{prefix}{f.name}"
        tp = hints[f.name]
        if dataclasses.is_dataclass(tp):
            out += keys(tp, path + ".")
            continue
        if path in ITEMS:
            out += keys(ITEMS[path], path + "[].")
            continue
        doc = f.metadata.get("doc", "") or MEANINGS.get(path, "")
        out.append(Key(path, type_name(tp), _allowed(f.metadata), yaml_value(_default(f)), doc))
    return out


def sections() -> dict[str, tuple[type, ...]]:
    """Each section's name ("" for the top level) and the classes whose docstrings introduce it."""
    out: dict[str, tuple[type, ...]] = {"": (ScenarioConfig,)}
    for name, tp in typing.get_type_hints(ScenarioConfig).items():
        if dataclasses.is_dataclass(tp):
            out[name] = (tp, ArenaConfig, MoverConfig) if name == "geometry" else (tp,)
    return out


def markdown_doc(cls: type) -> str:
    """The docstring of ``cls`` as one markdown paragraph per paragraph (``x`` becomes `x`)."""
    paras = inspect.cleandoc(cls.__doc__ or "").split("\n\n")
    text = "\n\n".join(" ".join(ln.strip() for ln in p.splitlines()) for p in paras)
    return re.sub(r":\w+:`~?(?:[\w.]+\.)?(\w+)`", r"`\1`", text.replace("``", "`"))


def _cell(text: str) -> str:
    """Text safe inside a markdown table cell."""
    return text.replace("|", "\\|")


def keys_block() -> str:
    """One table per section: key, type, allowed, default, meaning."""
    rows = keys()
    out: list[str] = []
    for section, classes in sections().items():
        mine = [k for k in rows if (k.path.split(".")[0] if "." in k.path else "") == section]
        intro = [f"`{c.__name__}`: {markdown_doc(c)}" for c in classes]
        out += [f"### {section or 'top level'}", "", *[p for i in intro for p in (i, "")]]
        out += table(["key", "type", "allowed", "default", "meaning"], "lllll",
                     [(f"`{k.path}`", _cell(k.type), _cell(k.allowed), f"`{k.default}`", _cell(k.meaning))
                      for k in mine])
        out.append("")
    return "\n".join(out).rstrip("\n")


def template_block() -> str:
    """The commented template of a new scenario, as a YAML code block."""
    return f"```yaml\n{TEMPLATE.strip()}\n```"


def random_n_range() -> tuple[int, int]:
    """The N of ``random-N``: the range of ``n_robots``."""
    lo, hi = next(f for f in dataclasses.fields(ScenarioConfig) if f.name == "n_robots").metadata["range"]
    return int(lo), int(hi)


def gallery_names() -> list[str]:
    """The bundled scenarios with a picture (every bundled file; ``random`` drawn as ``random-4``)."""
    return [n if n != "random" else "random-4" for n in scenario_names()]


def gallery_block() -> str:
    """The gallery: one row per bundled scenario with its picture and description."""
    rows = []
    for name in gallery_names():
        cfg = load_scenario(name)
        rows.append((f"`{name}`", f"{cfg.n_robots} / {cfg.G}", _cell(cfg.description),
                     f"![{name}](scenarios/{name}.png)"))
    return "\n".join(table(["scenario", "robots / goals", "description", "plan"], "llll", rows))


def documents() -> dict[Path, str]:
    """``docs/scenarios.md`` with its three generated blocks regenerated."""
    return {DOC: splice_all(DOC, {"scenario-gallery": gallery_block(), "scenario-template": template_block(),
                                  "scenario-keys": keys_block()}, TOOL)}


def preview() -> str:
    """The key tables (what ``tools/scenario_doc.py`` prints without options)."""
    return keys_block()


def write_gallery(folder: Path = GALLERY, size_px: int = PICTURE_PX) -> list[Path]:
    """Draw the plan of every bundled scenario into ``folder``/<name>.png (seed 0)."""
    from mrtanav.env.world_plot import save_world

    folder.mkdir(parents=True, exist_ok=True)
    return [save_world(load_scenario(name), folder / f"{name}.png", 0, 0, size_px) for name in gallery_names()]


def missing_pictures(folder: Path = GALLERY) -> list[str]:
    """The bundled scenarios whose picture is not in ``folder``."""
    return [name for name in gallery_names() if not (folder / f"{name}.png").is_file()]
