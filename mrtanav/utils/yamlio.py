"""Reading YAML config files strictly: one clear line naming the file for every way a file is bad.

:func:`read_yaml_file` refuses (with :class:`~mrtanav.utils.config.ConfigError`) a missing path, a
folder, a file that is not UTF-8, a YAML syntax error, a tag that would build a Python object
(only plain YAML is read: ``yaml.SafeLoader``), a key given twice in one mapping, aliases
(``*name``: the way "billion laughs" files grow without bound; the message never expands them),
an empty file, a top level that is not a mapping, anything but a regular file (a FIFO or a
device would block or never end), more than 1 MiB, and nesting deeper than 32 levels.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.constructor import ConstructorError
from yaml.nodes import MappingNode

from mrtanav.utils.config import ConfigError

MAX_BYTES = 1 << 20  # a config or scenario file is a few KB; anything above 1 MiB is refused unread
MAX_DEPTH = 32  # mappings and lists nested deeper than this are refused (configs nest 3 levels)
MAX_NUMBER_CHARS = 100  # a number written with more characters is refused (Python's own limit is 4300 digits)


class StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate keys and aliases."""

    def compose_node(self, parent, index):  # noqa: ANN001, ANN201 - PyYAML's signature
        if self.check_event(yaml.events.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(None, None, "aliases (*name) are not allowed in config files", mark)
        return super().compose_node(parent, index)

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise ConstructorError(None, None, f"key {key!r} is given twice", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        """An integer, refused when written with more than :data:`MAX_NUMBER_CHARS` characters."""
        if len(node.value) > MAX_NUMBER_CHARS:
            raise ConstructorError(None, None, f"a number of {len(node.value)} characters; numbers in config files "
                                   f"are limited to {MAX_NUMBER_CHARS}", node.start_mark)
        return super().construct_yaml_int(node)


StrictLoader.add_constructor("tag:yaml.org,2002:int", StrictLoader.construct_yaml_int)


def _rough_nesting(text: str) -> int:
    """An upper bound, in one fast pass, of how deep ``text`` may nest: the deepest ``[``/``{``
    bracketing plus, per line, its indentation and its leading ``- `` markers. PyYAML's own parser
    takes minutes on a few thousand levels, so this runs first."""
    brackets = deepest = 0
    for ch in text:
        if ch in "[{":
            brackets += 1
            deepest = max(deepest, brackets)
        elif ch in "]}":
            brackets -= 1
    block = 0
    for line in text.splitlines():
        body = line.lstrip(" ")
        dashes = len(body) - len(body.lstrip("- "))
        block = max(block, len(line) - len(body) + dashes)
    return deepest + block


def _nesting(text: str) -> int:
    """The deepest nesting of collections in ``text``, from PyYAML's event stream (no objects built)."""
    rough = _rough_nesting(text)
    if rough > 4 * MAX_DEPTH:
        return rough
    depth = deepest = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                depth += 1
                deepest = max(deepest, depth)
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                depth -= 1
    except yaml.YAMLError:
        return deepest  # the syntax error is reported by the full parse, with its line
    return deepest


def parse_yaml(text: str, where: str) -> Any:
    """Parse ``text`` strictly; errors name ``where`` and the line."""
    depth = _nesting(text)
    if depth > MAX_DEPTH:
        raise ConfigError(f"{where}: nested {depth} levels deep; config files are limited to {MAX_DEPTH}")
    try:
        return yaml.load(text, Loader=StrictLoader)  # noqa: S506 - StrictLoader is a SafeLoader
    except RecursionError:
        raise ConfigError(f"{where}: nested too deeply to read") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
        at = f" (line {mark.line + 1})" if mark is not None else ""
        what = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ConfigError(f"{where}: not valid YAML{at}: {what}") from None


def read_yaml_file(path: str | Path, what: str = "config") -> dict[str, Any]:
    """The mapping in YAML file ``path`` (see the module doc for what is refused)."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{what} file {str(path)!r} does not exist")
    if path.is_dir():
        raise ConfigError(f"{what} {str(path)!r} is a folder, not a YAML file")
    if not path.is_file():  # a FIFO, a device (/dev/zero, /dev/stdin), a socket: reading could block or never end
        raise ConfigError(f"{what} {str(path)!r} is not a regular file")
    if path.stat().st_size > MAX_BYTES:
        raise ConfigError(f"{what} file {path}: {path.stat().st_size:,} bytes; config files are limited to "
                          f"{MAX_BYTES:,}")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)  # bounded even if the file grows after the check
        if len(raw) > MAX_BYTES:
            raise ConfigError(f"{what} file {path}: more than {MAX_BYTES:,} bytes; config files are limited to that")
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError(f"{what} file {path}: not UTF-8 text (byte {err.start})") from None
    except OSError as err:
        raise ConfigError(f"{what} file {path}: cannot be read ({err.strerror or err})") from None
    data = parse_yaml(text, f"{what} file {path}")
    if data is None:
        raise ConfigError(f"{what} file {path} is empty")
    if not isinstance(data, dict):
        raise ConfigError(f"{what} file {path}: expected a mapping at the top level, got {type(data).__name__}")
    return data
