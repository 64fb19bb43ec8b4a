"""The base of every bus message: checks and JSON derived from the fields' annotations.

A message type is a frozen dataclass deriving from :class:`Message`; subclassing registers it
in :data:`MESSAGE_TYPES` under its class name, which is also its ``"type"`` in JSON.  The first
time a type is built, its annotations are compiled (:mod:`.fields`) and cached in ``_SPECS``, so
building a small message costs a few microseconds.  Every problem is a
:class:`~rosa.engine.errors.MessageError` naming the type and the field, in one sentence, e.g.
``Attention.score: expected a number from 0 to 1, got 1.5``; bad input never becomes None.
"""

from __future__ import annotations

import dataclasses
import json
import typing
from collections.abc import Mapping
from typing import Any, NoReturn, Self

from ..errors import MessageError
from .fields import Invalid, kind, show

MESSAGE_TYPES: dict[str, type[Message]] = {}
"""Every message type by class name, filled in by subclassing :class:`Message`."""


def _error(type_name: str, path: str, detail: str) -> MessageError:
    """One sentence naming the type and the field; the parts stay readable on the error."""
    err = MessageError(f"{type_name}.{path}: {detail}" if path else f"{type_name}: {detail}")
    err.type_name, err.field, err.detail = type_name, path, detail  # type: ignore[attr-defined]
    return err


class _Spec:
    """A message type's compiled fields."""

    __slots__ = ("checks", "dumps", "loads", "required", "validate")

    def __init__(self, cls: type[Message]) -> None:
        params = getattr(cls, "__dataclass_params__", None)
        if params is None or not params.frozen:
            raise TypeError(f"message type {cls.__name__} must be a frozen dataclass")
        hints = typing.get_type_hints(cls)
        fields = dataclasses.fields(typing.cast(Any, cls))  # a dataclass: checked above
        kinds = {f.name: kind(hints[f.name], f.metadata) for f in fields}
        if "type" in kinds:
            raise TypeError(f"message type {cls.__name__} may not have a field called 'type'")
        self.checks = tuple((name, k.check) for name, k in kinds.items())
        self.loads = {name: k.load for name, k in kinds.items()}
        self.dumps = tuple((name, k.dump) for name, k in kinds.items())
        self.required = frozenset(f.name for f in fields if f.default is dataclasses.MISSING
                                  and f.default_factory is dataclasses.MISSING)
        own = cls._validate
        self.validate = None if own is Message._validate else own


_SPECS: dict[type, _Spec] = {}


def _spec(cls: type[Message]) -> _Spec:
    spec = _SPECS.get(cls)
    if spec is None:
        spec = _SPECS[cls] = _Spec(cls)
    return spec


class Message:
    """Base of every typed bus message; subclasses are ``@dataclass(frozen=True, slots=True)``.

    A field's annotation says what it takes; ``field(metadata=...)`` can add ``range: (lo,
    hi)`` (either end None), ``nonempty: True`` for strings, or ``valid: (predicate, words)``.
    Lists become tuples, ints become floats where floats are due, and mappings become
    :class:`FrozenDict`.  Override :meth:`_validate` for checks that span fields.
    """

    __slots__ = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        old = MESSAGE_TYPES.get(cls.__name__)
        if old is not None and old.__module__ != cls.__module__:  # the JSON "type" would clash
            raise TypeError(f"message type {cls.__name__} is already defined in {old.__module__}")
        MESSAGE_TYPES[cls.__name__] = cls  # dataclass(slots=True) re-registers its new class

    def __post_init__(self) -> None:
        cls = type(self)
        spec = _SPECS.get(cls) or _spec(cls)
        for name, check in spec.checks:
            value = getattr(self, name)
            try:
                new = check(value)
            except Invalid as e:
                raise _error(cls.__name__, name + e.path, e.detail) from None
            if new is not value:
                object.__setattr__(self, name, new)
        if spec.validate is not None:
            spec.validate(self)

    def _validate(self) -> None:
        """Checks between fields, run after each field's own; call :meth:`_reject` to fail."""

    def _reject(self, field: str, detail: str) -> NoReturn:
        raise _error(type(self).__name__, field, detail)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able dict of every field, tuples as lists, with the type name under "type"."""
        out: dict[str, Any] = {"type": type(self).__name__}
        for name, dump in _spec(type(self)).dumps:
            value = getattr(self, name)
            out[name] = value if dump is None or value is None else dump(value)
        return out

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), ensure_ascii=False, allow_nan=False,
                          separators=(",", ":"))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Self:
        """Build the message ``data`` describes; on Message itself "type" picks the class."""
        target = cls._target(data)
        spec, name = _spec(target), target.__name__
        kwargs: dict[str, Any] = {}
        for key, value in data.items():
            if key == "type":
                continue
            if key not in spec.loads:
                raise _error(name, "", f"unknown field {show(key)}")
            load = spec.loads[key]
            if load is not None:
                try:
                    value = load(value)
                except Invalid as e:
                    raise _error(name, key + e.path, e.detail) from None
            kwargs[key] = value
        missing = sorted(spec.required - kwargs.keys())
        if missing:
            raise _error(name, "", "missing field" + ("s " if len(missing) > 1 else " ")
                         + ", ".join(map(repr, missing)))
        return target(**kwargs)

    @classmethod
    def _target(cls, data: Any) -> type[Self]:
        if not isinstance(data, Mapping):
            raise _error(cls.__name__, "", f"expected a mapping of fields, got {show(data)}")
        tname = data.get("type")
        found = MESSAGE_TYPES.get(tname) if type(tname) is str else None
        if cls is Message:
            if tname is None:
                raise _error("Message", "", "missing field 'type'")
            if found is None:
                raise _error("Message", "type", f"expected a known message type, got {show(tname)}")
            return found  # type: ignore[return-value]
        if tname is None or tname == cls.__name__:
            return cls
        if found is not None and issubclass(found, cls):
            return found
        raise _error(cls.__name__, "type", f"expected {cls.__name__!r}, got {show(tname)}")

    @classmethod
    def from_json(cls, text: str | bytes) -> Self:
        """Parse one JSON object and build it as :meth:`from_dict` does."""
        try:
            data = json.loads(text)
        except (ValueError, TypeError) as e:  # JSONDecodeError and bad bytes are ValueErrors
            raise _error(cls.__name__, "", f"malformed JSON ({e})") from None
        return cls.from_dict(data)
