"""Reading YAML config files strictly: one clear line naming the file for every way a file is bad.

:func:`read_yaml_file` refuses (with :class:`~mrtanav.utils.config.ConfigError`) a missing path, a
folder, a file that is not UTF-8, a YAML syntax error, a tag that would build a Python object
(only plain YAML is read: ``yaml.SafeLoader``), a key given twice in one mapping, aliases
(``*name``: the way "billion laughs" files grow without bound; the message never expands them),
an empty file and a top level that is not a mapping.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.constructor import ConstructorError
from yaml.nodes import MappingNode

from mrtanav.utils.config import ConfigError

MAX_BYTES = 1 << 20  # a config or scenario file is a few KB; anything above 1 MiB is refused unread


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


def parse_yaml(text: str, where: str) -> Any:
    """Parse ``text`` strictly; errors name ``where`` and the line."""
    try:
        return yaml.load(text, Loader=StrictLoader)  # noqa: S506 - StrictLoader is a SafeLoader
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
    if path.stat().st_size > MAX_BYTES:
        raise ConfigError(f"{what} file {path}: {path.stat().st_size:,} bytes; config files are limited to "
                          f"{MAX_BYTES:,}")
    try:
        text = path.read_bytes().decode("utf-8")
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
