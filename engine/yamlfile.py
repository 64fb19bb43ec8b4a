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
from .limits import MAX_FILE_BYTES, MAX_INT_BITS, MAX_YAML_DEPTH, MAX_YAML_NODES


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
    """SafeLoader with lines on every value, and the nesting and expansion bounds of limits."""

    file_name = "<input>"

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.depth = 0
        self.aliased = False
        self.sizes: dict[int, int] = {}  # id(node) -> values in it, aliases expanded

    def compose_node(self, parent, index):  # type: ignore[override]
        event = self.peek_event()
        line = event.start_mark.line + 1
        if isinstance(event, yaml.AliasEvent):
            node = super().compose_node(parent, index)
            if id(node) not in self.sizes:  # still being composed: the alias is inside it
                raise ConfigError(Where(self.file_name, line),
                                  f"the alias *{event.anchor} is used inside the value it names")
            self.aliased = True
            return node
        self.depth += 1
        if self.depth > MAX_YAML_DEPTH:
            raise ConfigError(Where(self.file_name, line),
                              f"the YAML is nested more than {MAX_YAML_DEPTH} levels deep")
        node = super().compose_node(parent, index)
        self.depth -= 1
        if isinstance(node, yaml.MappingNode):
            size = 1 + sum(self.sizes[id(k)] + self.sizes[id(v)] for k, v in node.value)
        elif isinstance(node, yaml.SequenceNode):
            size = 1 + sum(self.sizes[id(item)] for item in node.value)
        else:
            size = 1
        if size > MAX_YAML_NODES:
            expanded = " once its aliases are expanded (an alias bomb?)" if self.aliased else ""
            raise ConfigError(Where(self.file_name, line),
                              f"this value holds more than {MAX_YAML_NODES} values{expanded}")
        self.sizes[id(node)] = size
        return node

    def construct_yaml_int(self, node):  # type: ignore[override]
        value = super().construct_yaml_int(node)
        if abs(value).bit_length() > MAX_INT_BITS:
            raise ConfigError(Where(self.file_name, node.start_mark.line + 1),
                              f"the number {_excerpt(node)} is too large")
        return value

    def construct_object(self, node, deep=False):  # type: ignore[override]
        try:
            return super().construct_object(node, deep)
        except (ValueError, TypeError, OverflowError) as exc:  # 2001-13-45, a 5000-digit int
            raise ConfigError(Where(self.file_name, node.start_mark.line + 1),
                              f"cannot read the value {_excerpt(node)}: {exc}") from None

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
_Loader.add_constructor("tag:yaml.org,2002:int", _Loader.construct_yaml_int)
# Merge keys ("<<") are left unsupported on purpose: they hide where a value came from.


def parse_yaml(text: str, file_name: str = "<input>") -> Any:
    """Parse YAML text; anything wrong with it becomes one ConfigError naming file and line.

    The text is bounded by :mod:`.limits` (size, nesting, values after alias expansion), so
    that a hostile or broken file is refused quickly instead of hanging or crashing the loop.
    """
    if len(text) > MAX_FILE_BYTES:
        raise ConfigError(Where(file_name), _too_big(len(text), "characters"))
    loader = None
    try:
        loader = _Loader(text)  # the reader refuses a NUL or a control character right here
        loader.file_name = file_name
        return loader.get_single_data()
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, exc.position) + 1
        column = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        raise ConfigError(Where(file_name, line),
                          f"the character {_show(exc.character)} at column {column} is not "
                          "allowed in YAML (a NUL or control character: is this a text "
                          "file?)") from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 0
        problem = exc.problem or exc.context or "invalid YAML"
        raise ConfigError(Where(file_name, line), f"YAML syntax error: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(Where(file_name), f"YAML syntax error: {exc}") from None
    except RecursionError:  # the depth limit is checked first; this is the last resort
        raise ConfigError(Where(file_name), "the YAML is nested too deeply to read") from None
    except MemoryError:
        raise ConfigError(Where(file_name), "the YAML needs more memory than there is") from None
    finally:
        if loader is not None:
            loader.dispose()


def read_yaml(path: str | Path) -> Any:
    """Read and parse a YAML file; a missing, unreadable or oversized file is a ConfigError."""
    path = Path(path)
    try:
        with open(path, "rb") as file:  # read at most one byte past the limit, even from a pipe
            data = file.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise ConfigError(Where(str(path)), "file not found") from None
    except OSError as exc:
        raise ConfigError(Where(str(path)), f"cannot read the file: {exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise ConfigError(Where(str(path)), _too_big(_size(path), "bytes"))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(Where(str(path), line),
                          f"the file is not UTF-8 text (byte {data[exc.start]:#04x} at byte "
                          f"{exc.start + 1})") from None
    return parse_yaml(text, str(path))


def _size(path: Path) -> int | None:
    try:
        return path.stat().st_size
    except OSError:
        return None


def _too_big(size: int | None, unit: str) -> str:
    told = f"{size} {unit}" if size else f"over {MAX_FILE_BYTES} {unit}"
    return f"the file is too big to read ({told}; the limit is {MAX_FILE_BYTES} bytes)"


def _excerpt(node) -> str:
    if isinstance(node, yaml.ScalarNode):
        value = node.value if len(node.value) <= 40 else node.value[:37] + "..."
        return repr(value)
    return f"at column {node.start_mark.column + 1}"


def _show(char: int | str) -> str:
    return f"#x{char if isinstance(char, int) else ord(char):04x}"
