"""What a message field's annotation means: one check, one loader and one dumper per field.

:func:`kind` compiles an annotation (str, int, float, bool, Optional and unions, Literal,
fixed and variable tuples, ``dict[str, X]``, Any as "a JSON value", nested messages) once per
message type.  A check returns the value to store (lists become tuples, ints become floats where
floats are due, mappings become :class:`FrozenDict`) or raises :class:`Invalid`; a loader turns
the dicts of nested messages back into messages; a dumper makes the stored value JSON-able.
Checks of the common cases test ``type(v) is ...`` first so that they cost tens of nanoseconds.
"""

from __future__ import annotations

import numbers
import sys
import types
import typing
from collections.abc import Callable, Mapping
from typing import Any, Literal, NoReturn

from ..errors import MessageError

Fn = Callable[[Any], Any]
_MAX = sys.float_info.max  # with these bounds, one chained comparison also rejects inf and nan


class FrozenDict(dict):
    """A dict that cannot change and can be hashed: how mapping fields are stored."""

    __slots__ = ()

    def _frozen(self, *args: Any, **kwargs: Any) -> NoReturn:
        raise TypeError("message mappings are read-only; build a new message instead")

    __setitem__ = __delitem__ = __ior__ = _frozen  # type: ignore[assignment]
    clear = pop = popitem = setdefault = update = _frozen  # type: ignore[assignment]

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(frozenset(self.items()))

    def __reduce__(self) -> tuple[Any, ...]:
        return FrozenDict, (dict(self),)


class Invalid(Exception):
    """A check failed; ``path`` locates the bad part inside the field, e.g. ``[2].name``."""

    def __init__(self, detail: str, path: str = "") -> None:
        self.detail, self.path = detail, path

    def under(self, step: str) -> Invalid:
        self.path = step + self.path
        return self


class Kind:
    """One compiled annotation: check, loader and dumper (None: as is), and how to say it."""

    __slots__ = ("a", "all_ok", "check", "dump", "load", "many")

    def __init__(self, check: Fn, a: str, many: str, load: Fn | None = None,
                 dump: Fn | None = None) -> None:
        self.check, self.a, self.many, self.load, self.dump = check, a, many, load, dump
        self.all_ok: Callable[[tuple[Any, ...]], bool] | None = None  # a tuple's fast path


def show(value: Any) -> str:
    """The value as an error message quotes it, cut short if long (an embedding, say)."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _at(fn: Fn, step: Any, x: Any) -> Any:
    try:
        return fn(x)
    except Invalid as e:
        raise e.under(f"[{step!r}]") from None


def _same(x: Any) -> Any:
    return x


def _number(tp: type, meta: Mapping[str, Any]) -> Kind:
    lo, hi = meta.get("range", (None, None))
    words = (f" from {lo:g} to {hi:g}" if lo is not None and hi is not None
             else f" of at least {lo:g}" if lo is not None
             else f" of at most {hi:g}" if hi is not None else "")
    lo, hi = (-_MAX if lo is None else lo), (_MAX if hi is None else hi)
    a = ("an integer" if tp is int else "a number") + words
    exact, like = (int, numbers.Integral) if tp is int else (float, numbers.Real)

    def check(v: Any) -> Any:
        x = v
        if type(v) is not exact:
            if type(v) is bool or not isinstance(v, like):
                raise Invalid(f"expected {a}, got {show(v)}")
            x = tp(v)  # ints are taken for floats, numpy scalars for either
        if lo <= x <= hi:
            return x
        raise Invalid(f"expected {a if words else 'a finite number'}, got {show(v)}")

    def all_ok(t: tuple[Any, ...]) -> bool:  # a whole tuple at C speed (a face embedding)
        return (set(map(type, t)) == {exact} and -_MAX <= sum(t) <= _MAX
                and (not words or lo <= min(t) and max(t) <= hi))

    k = Kind(check, a, ("integers" if tp is int else "numbers") + words)
    k.all_ok = all_ok
    return k


def _string(meta: Mapping[str, Any]) -> Kind:
    nonempty = meta.get("nonempty", False)
    valid, a = meta.get("valid", (None, "a non-empty string" if nonempty else "a string"))

    def check(v: Any) -> Any:
        if type(v) is str and (v or not nonempty) and (valid is None or valid(v)):
            return v
        raise Invalid(f"expected {a}, got {show(v)}")

    return Kind(check, a, "strings")


def _boolean(v: Any) -> bool:
    if type(v) is bool:
        return v
    raise Invalid(f"expected True or False, got {show(v)}")


def _literal(choices: tuple[Any, ...]) -> Kind:
    pairs = frozenset((type(c), c) for c in choices)  # so that True is not taken for 1
    a = repr(choices[0]) if len(choices) == 1 else "one of " + ", ".join(map(repr, choices))

    def check(v: Any) -> Any:
        try:
            if (type(v), v) in pairs:
                return v
        except TypeError:  # unhashable, so no choice either
            pass
        raise Invalid(f"expected {a}, got {show(v)}")

    return Kind(check, a, a)


def json_value(v: Any) -> Any:
    """Check a JSON-able value, freezing lists into tuples and mappings into FrozenDicts."""
    if v is None or type(v) in (str, int, bool):
        return v
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        if not -_MAX <= v <= _MAX:  # type: ignore[operator]  # typeshed's Real lacks <=
            raise Invalid(f"expected a finite number, got {show(v)}")
        if type(v) is float:
            return v
        return int(v) if isinstance(v, numbers.Integral) else float(v)  # numpy scalars
    if isinstance(v, (list, tuple)):
        return tuple(_at(json_value, i, x) for i, x in enumerate(v))
    if isinstance(v, Mapping):
        return _freeze(v, json_value)
    raise Invalid("expected a JSON value (a string, number, boolean, None, list or mapping), "
                  f"got {show(v)}")


def _freeze(v: Mapping[Any, Any], check: Fn) -> FrozenDict:
    for k in v:
        if type(k) is not str:
            raise Invalid(f"expected names (strings) as keys, got {show(k)}")
    return FrozenDict({k: _at(check, k, x) for k, x in v.items()})


def dump_any(v: Any) -> Any:
    """Make a stored value JSON-able whatever it is: messages as dicts, tuples as lists."""
    if hasattr(v, "to_dict"):
        return v.to_dict()
    if isinstance(v, (list, tuple)):
        return [dump_any(x) for x in v]
    if isinstance(v, dict):
        return {k: dump_any(x) for k, x in v.items()}
    return v


def _as_tuple(v: Any, a: str) -> tuple[Any, ...]:
    if isinstance(v, (list, tuple)):
        return tuple(v)
    if hasattr(v, "tolist") and isinstance(listed := v.tolist(), list):  # a numpy array
        return tuple(listed)
    raise Invalid(f"expected {a}, got {show(v)}")


def _tuple(args: tuple[Any, ...], meta: Mapping[str, Any]) -> Kind:
    variable = len(args) == 2 and args[1] is Ellipsis
    kinds = [kind(t, meta) for t in (args[:1] if variable else args)]
    n = None if variable else len(args)
    if variable or all(t == args[0] for t in args):
        kinds = kinds[:1]  # every item is of one kind
        a = many = f"a list of {kinds[0].many}"
        if n is not None:
            a, many = f"{n} {kinds[0].many}", f"lists of {n} {kinds[0].many}"
    else:
        a = many = "a list of (" + ", ".join(k.a for k in kinds) + ")"
    checks, one = [k.check for k in kinds], len(kinds) == 1
    all_ok = kinds[0].all_ok if one else None
    loads = [k.load or _same for k in kinds]
    dumps = [k.dump or _same for k in kinds]

    def check(v: Any) -> Any:
        t = v if type(v) is tuple else _as_tuple(v, a)
        if n is not None and len(t) != n:
            raise Invalid(f"expected {a}, got {len(t)}")
        if all_ok is not None and len(t) > 8 and all_ok(t):
            return t
        try:
            return tuple(map(checks[0], t)) if one else tuple(f(x) for f, x in zip(checks, t))
        except Invalid:  # again one item at a time, to say which item is wrong
            for i, x in enumerate(t):
                _at(checks[0 if one else i], i, x)
            raise

    def load(v: Any) -> Any:
        if not isinstance(v, (list, tuple)) or (n is not None and len(v) != n):
            return v  # the check will say what is wrong with it
        return [_at(loads[0 if one else i], i, x) for i, x in enumerate(v)]

    def dump(v: Any) -> Any:
        return [dumps[0 if one else i](x) for i, x in enumerate(v)]

    return Kind(check, a, many, load if any(k.load for k in kinds) else None,
                dump if any(k.dump for k in kinds) else list)


def _mapping(args: tuple[Any, ...], meta: Mapping[str, Any]) -> Kind:
    value = kind(args[1] if len(args) == 2 else Any, meta)
    a, vload, vdump = f"a mapping of names to {value.many}", value.load, value.dump or _same

    def check(v: Any) -> Any:
        if type(v) is FrozenDict and not v:
            return v
        if not isinstance(v, Mapping):
            raise Invalid(f"expected {a}, got {show(v)}")
        return _freeze(v, value.check)

    def load(v: Any) -> Any:
        if not isinstance(v, Mapping) or vload is None:
            return v
        return {k: _at(vload, k, x) for k, x in v.items()}

    return Kind(check, a, "mappings", load if vload else None,
                lambda v: {k: vdump(x) for k, x in v.items()})


def _message(tp: Any) -> Kind:
    name = tp.__name__
    a = ("an " if name[0] in "AEIOU" else "a ") + name

    def check(v: Any) -> Any:
        if isinstance(v, tp):
            return v
        raise Invalid(f"expected {a}, got {show(v)}")

    def load(v: Any) -> Any:
        if not isinstance(v, Mapping):
            return v
        try:
            return tp.from_dict(v)
        except MessageError as e:  # re-said from the outer field: Body.joints[2].name: ...
            field = getattr(e, "field", "")
            path = "" if not field else field if field[0] == "[" else "." + field
            raise Invalid(getattr(e, "detail", str(e)), path) from None

    return Kind(check, a, f"{name} messages", load, lambda v: v.to_dict())


def _optional(k: Kind) -> Kind:
    check, load, dump = k.check, k.load, k.dump
    return Kind(lambda v: v if v is None else check(v), k.a, k.many,
                load and (lambda v: v if v is None else load(v)),
                dump and (lambda v: v if v is None else dump(v)))


def _union(args: tuple[Any, ...], meta: Mapping[str, Any]) -> Kind:
    kinds = [kind(t, meta) for t in args if t is not type(None)]
    optional = len(kinds) < len(args)
    if len(kinds) == 1:
        return _optional(kinds[0])
    a = ", ".join(k.a for k in kinds[:-1]) + " or " + kinds[-1].a
    loads = [k.load for k in kinds if k.load]

    def check(v: Any) -> Any:
        if v is None and optional:
            return v
        for k in kinds:
            try:
                return k.check(v)
            except Invalid:
                pass
        raise Invalid(f"expected {a}, got {show(v)}")

    return Kind(check, a, a, loads[0] if len(loads) == 1 else None, dump_any)


def kind(tp: Any, meta: Mapping[str, Any]) -> Kind:
    """Compile one annotation; ``meta`` (range, nonempty, valid) applies to its scalars."""
    from .base import Message  # base imports this module, so not at the top

    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Any:
        return Kind(json_value, "a JSON value", "JSON values", None, dump_any)
    if tp is bool:
        return Kind(_boolean, "True or False", "booleans")
    if tp in (int, float):
        return _number(tp, meta)
    if tp is str:
        return _string(meta)
    if isinstance(tp, type) and issubclass(tp, Message):
        return _message(tp)
    if origin is Literal:
        return _literal(args)
    if origin is typing.Union or origin is types.UnionType:
        return _union(args, meta)
    if origin is tuple or tp is tuple:
        return _tuple(args or (Any, ...), meta)
    if origin is dict or tp is dict:
        return _mapping(args, meta)
    raise TypeError(f"a message field cannot be of type {tp!r}")
