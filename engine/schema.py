"""A small JSON Schema validator whose errors name the file, the line and the YAML path.

The schemas of every file kind (:mod:`rosa.engine.schemas`) and of every plugin's config are
plain JSON Schema dicts: ``rosa-engine schema`` writes them out for editors, and this module
checks YAML against the very same dicts.  It understands the subset those schemas use:
``type``, ``properties``, ``required``, ``additionalProperties``, ``patternProperties``,
``propertyNames``, ``enum``, ``const``, ``items``, ``minItems``/``maxItems``,
``minimum``/``maximum``, ``exclusiveMinimum``, ``minLength``, ``pattern``, ``anyOf``/``oneOf``
and local ``$ref``.  This is the first, shape-only stage of loading; the second stage (every
state, action, condition and file reference resolves) belongs to each loader.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Callable
from typing import Any

from .errors import ConfigError, Where
from .yamlfile import line_of

_TYPES: dict[str, tuple[type, ...]] = {
    "string": (str,),
    "integer": (int,),
    "number": (int, float),
    "boolean": (bool,),
    "object": (dict,),
    "array": (list,),
    "null": (type(None),),
}
_NAMES = {
    "string": "a string",
    "integer": "a whole number",
    "number": "a number",
    "boolean": "true or false",
    "object": "a mapping",
    "array": "a list",
    "null": "nothing",
}


def _is(value: Any, type_name: str) -> bool:
    if isinstance(value, bool) and type_name in ("integer", "number"):
        return False
    return isinstance(value, _TYPES[type_name])


def describe(value: Any) -> str:
    """How a YAML value reads in an error message."""
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if value is None:
        return "nothing"
    return repr(value)


def suggest(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(str(word), choices, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


class Validator:
    """Validates values against one root schema (which holds the ``$defs``)."""

    def __init__(self, root: dict, accept: Callable[[Any], bool] | None = None):
        self.root = root
        # Values for which ``accept`` is true fit any schema: ``=expr`` arguments, whose
        # type is only known when they are evaluated.
        self.accept = accept

    def validate(self, value: Any, where: Where, schema: dict | None = None) -> None:
        """Raise ConfigError at the first place ``value`` does not fit ``schema``."""
        self._check(value, self.root if schema is None else schema, where)

    # -- internals ------------------------------------------------------------------
    def _resolve(self, schema: dict) -> dict:
        while "$ref" in schema:
            ref = schema["$ref"]
            if not ref.startswith("#/"):
                raise ValueError(f"only local $ref is supported, got {ref}")
            node: Any = self.root
            for part in ref[2:].split("/"):
                node = node[part]
            schema = node
        return schema

    def _expected(self, schema: dict) -> str:
        schema = self._resolve(schema)
        if "x-expected" in schema:
            return schema["x-expected"]
        if "enum" in schema:
            return "one of " + ", ".join(repr(v) for v in schema["enum"])
        if "const" in schema:
            return repr(schema["const"])
        kinds = schema.get("type")
        if isinstance(kinds, str):
            return _NAMES[kinds]
        if isinstance(kinds, list):
            return " or ".join(_NAMES[k] for k in kinds)
        alts = schema.get("anyOf") or schema.get("oneOf")
        if alts:
            return " or ".join(self._expected(a) for a in alts)
        return "a value"

    def _check(self, value: Any, schema: dict, where: Where) -> None:
        if self.accept is not None and self.accept(value):
            return
        schema = self._resolve(schema)
        alts = schema.get("anyOf") or schema.get("oneOf")
        if alts:
            self._check_alternatives(value, alts, where, schema)
            return
        kinds = schema.get("type")
        if kinds is not None:
            names = [kinds] if isinstance(kinds, str) else kinds
            if not any(_is(value, k) for k in names):
                raise ConfigError(where, f"expected {self._expected(schema)}, got {describe(value)}")
        if "enum" in schema and value not in schema["enum"]:
            choices = [str(v) for v in schema["enum"]]
            raise ConfigError(
                where,
                f"expected one of {', '.join(choices)}, got {describe(value)}"
                + suggest(str(value), choices),
            )
        if "const" in schema and value != schema["const"]:
            raise ConfigError(where, f"expected {schema['const']!r}, got {describe(value)}")
        if isinstance(value, str):
            if len(value) < schema.get("minLength", 0):
                raise ConfigError(where, "expected a non-empty string")
            pattern = schema.get("pattern")
            if pattern and not re.search(pattern, value):
                raise ConfigError(where, f"expected {self._expected(schema)}, got {value!r}")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if "minimum" in schema and value < schema["minimum"]:
                raise ConfigError(where, f"expected at least {schema['minimum']}, got {value}")
            if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
                raise ConfigError(
                    where, f"expected more than {schema['exclusiveMinimum']}, got {value}"
                )
            if "maximum" in schema and value > schema["maximum"]:
                raise ConfigError(where, f"expected at most {schema['maximum']}, got {value}")
        if isinstance(value, dict):
            self._check_object(value, schema, where)
        elif isinstance(value, list):
            self._check_array(value, schema, where)

    def _check_alternatives(self, value: Any, alts: list, where: Where, schema: dict) -> None:
        # Mappings with a single key are told apart by that key (behaviour-tree nodes,
        # actions): report errors inside the chosen alternative, not "matched none".
        if isinstance(value, dict) and len(value) == 1:
            key = next(iter(value))
            keyed = [self._resolve(a).get("required") for a in alts]
            for alt, req in zip(alts, keyed):
                if req == [key]:
                    self._check(value, alt, where)
                    return
            if all(req and len(req) == 1 for req in keyed):
                kinds = [req[0] for req in keyed if req]
                raise ConfigError(
                    where.child(str(key), line_of(value, key, where.line)),
                    f"unknown {schema.get('x-kind', 'entry')} '{key}'{suggest(str(key), kinds)}; "
                    f"expected one of: {', '.join(kinds)}",
                )
        errors = []
        for alt in alts:
            try:
                self._check(value, alt, where)
                return
            except ConfigError as exc:
                errors.append(exc)
        # Prefer the alternative of the right type: its error says more.
        for alt, err in zip(alts, errors):
            types = self._resolve(alt).get("type")
            names = [types] if isinstance(types, str) else (types or [])
            if any(_is(value, k) for k in names) and err.where.path != where.path:
                raise err
        raise ConfigError(where, f"expected {self._expected(schema)}, got {describe(value)}")

    def _check_object(self, value: dict, schema: dict, where: Where) -> None:
        props: dict = schema.get("properties", {})
        patterns: dict = schema.get("patternProperties", {})
        extra = schema.get("additionalProperties", True)
        for key in schema.get("required", []):
            if key not in value:
                raise ConfigError(where, f"missing required key '{key}'")
        names = schema.get("propertyNames")
        for key, item in value.items():
            at = where.child(str(key), line_of(value, key, where.line))
            if names is not None:
                self._check(key, names, at)
            if key in props:
                self._check(item, props[key], at)
                continue
            matched = False
            for pattern, sub in patterns.items():
                if re.search(pattern, str(key)):
                    self._check(item, sub, at)
                    matched = True
                    break
            if matched:
                continue
            if extra is False:
                known = list(props)
                listing = ", ".join(known) if known else "none"
                raise ConfigError(
                    at, f"unknown key '{key}'{suggest(str(key), known)}; expected one of: {listing}"
                )
            if isinstance(extra, dict):
                self._check(item, extra, at)
        if len(value) < schema.get("minProperties", 0):
            raise ConfigError(where, f"expected at least {schema['minProperties']} entries")
        if "maxProperties" in schema and len(value) > schema["maxProperties"]:
            raise ConfigError(
                where, f"expected at most {schema['maxProperties']} entries, got {len(value)}"
            )

    def _check_array(self, value: list, schema: dict, where: Where) -> None:
        if len(value) < schema.get("minItems", 0):
            raise ConfigError(where, f"expected at least {schema['minItems']} items, got {len(value)}")
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            raise ConfigError(where, f"expected at most {schema['maxItems']} items, got {len(value)}")
        items = schema.get("items")
        if isinstance(items, dict):
            for i, item in enumerate(value):
                self._check(item, items, where.child(i, line_of(value, i, where.line)))
