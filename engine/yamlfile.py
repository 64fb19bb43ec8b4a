"""YAML reading that keeps the line of every key and item, and refuses duplicate keys.

Files are read with a SafeLoader subclass: nothing in them is ever run as code.  Mappings
come back as :class:`YDict` and sequences as :class:`YList`, plain ``dict``/``list``
subclasses that also know the line of each key or item, so that every later error can say
``ws1.yaml:12: states.signed_in.on[2].target: ...``.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError, Where


class YDict(dict):
    """A mapping read from YAML; ``line`` is its own line, ``key_lines`` each key's."""

    line: int = 0
    key_lines: dict

    def line_of(self, key: Any) -> int:
        return getattr(self, "key_lines", {}).get(key, self.line)


class YList(list):
    """A sequence read from YAML; ``line`` is its own line, ``item_lines`` each item's."""

    line: int = 0
    item_lines: list

    def line_of(self, index: int) -> int:
        lines = getattr(self, "item_lines", [])
        return lines[index] if index < len(lines) else self.line


def line_of(container: Any, key: Any, default: int = 0) -> int:
    """The line of ``container[key]`` if the container was read from YAML."""
    if isinstance(container, (YDict, YList)):
        return container.line_of(key)
    return default


class _Loader(yaml.SafeLoader):
    file_name = "<input>"

    def construct_yaml_map(self, node):  # type: ignore[override]
        data = YDict()
        data.line = node.start_mark.line + 1
        data.key_lines = {}
        yield data
        for key_node, value_node in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise ConfigError(
                    Where(self.file_name, key_node.start_mark.line + 1),
                    "a mapping key must be a plain value",
                ) from None
            if key in data:
                first = data.key_lines[key]
                raise ConfigError(
                    Where(self.file_name, key_node.start_mark.line + 1),
                    f"duplicate key {key!r} (first given on line {first})",
                )
            data[key] = self.construct_object(value_node, deep=True)
            data.key_lines[key] = key_node.start_mark.line + 1

    def construct_yaml_seq(self, node):  # type: ignore[override]
        data = YList()
        data.line = node.start_mark.line + 1
        data.item_lines = [item.start_mark.line + 1 for item in node.value]
        yield data
        data.extend(self.construct_object(item, deep=True) for item in node.value)


# YAML 1.2 booleans: only true/false.  YAML 1.1 also reads on/off/yes/no as booleans, which
# would turn a statechart's ``on:`` key into True and a spoken "yes" into a bool.
_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
    list("tTfF"),
)
_Loader.add_constructor("tag:yaml.org,2002:map", _Loader.construct_yaml_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _Loader.construct_yaml_seq)
# Merge keys ("<<") are left unsupported on purpose: they hide where a value came from.


def parse_yaml(text: str, file_name: str = "<input>") -> Any:
    """Parse YAML text; syntax errors become one ConfigError naming file and line."""
    loader = _Loader(text)
    loader.file_name = file_name
    try:
        return loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 0
        problem = exc.problem or exc.context or "invalid YAML"
        raise ConfigError(Where(file_name, line), f"YAML syntax error: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(Where(file_name), f"YAML syntax error: {exc}") from None
    finally:
        loader.dispose()


def read_yaml(path: str | Path) -> Any:
    """Read and parse a YAML file; a missing or unreadable file is a ConfigError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(Where(str(path)), "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(Where(str(path)), f"cannot read the file: {exc}") from None
    return parse_yaml(text, str(path))
