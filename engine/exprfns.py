"""What a compiled expression runs: the closures the parser composes, with the null rules
of :mod:`.expr` and the bounds of :mod:`.limits` on what an operator may build.

Chains of one operator (``a and b and c``, ``a + b - c``, ``a.b[i].c``) run in a loop rather
than as nested closures, so that evaluating an expression recurses only as deep as its
brackets, which the parser bounds.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping
from typing import Any, cast

from .limits import MAX_EXPR_ITEMS, MAX_INT_BITS, MAX_ROUND_DIGITS

Scope = Mapping[str, Any]
Fn = Callable[[Scope], Any]

COMPARE = {"==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le,
           ">": operator.gt, ">=": operator.ge}
ARITH = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
         "%": operator.mod}
SEQUENCES = (str, list, tuple)


class TooLarge(ValueError):
    """A value over a bound of :mod:`.limits`; refused before it is built."""


def or_null(func: Callable[[Any], Any]) -> Callable[[Any], Any]:
    return lambda value: None if value is None else func(value)


def bounded_round(number: Any, ndigits: Any = None) -> Any:
    if isinstance(ndigits, int) and abs(ndigits) > MAX_ROUND_DIGITS:  # round(5, -10**7): seconds
        raise TooLarge(f"ndigits {ndigits} is over the limit of {MAX_ROUND_DIGITS}")
    return round(number) if ndigits is None else round(number, ndigits)


def const(value: Any) -> Fn:
    def fn(s: Scope) -> Any:
        return value
    fn.constant = True  # type: ignore[attr-defined]  # see expr._Parser.checked
    return fn


def constant(fn: Fn) -> bool:
    return getattr(fn, "constant", False)


def list_of(items: list[Fn]) -> Fn:
    def fn(s: Scope) -> list[Any]:
        return [f(s) for f in items]
    fn.constant = all(map(constant, items))  # type: ignore[attr-defined]
    return fn


def name_of(name: str) -> Fn:
    return lambda s: s.get(name)


def attribute(obj: Any, name: str) -> Any:
    if obj is None:
        return None
    if isinstance(obj, (dict, Mapping)):  # dict first: a quick check for the usual case
        return obj.get(name)
    return getattr(obj, name, None)


def index(obj: Any, k: Any) -> Any:
    if obj is None or k is None:
        return None
    if isinstance(obj, (dict, Mapping)):
        return obj.get(k)
    try:
        return obj[k]
    except (IndexError, KeyError):
        return None


def postfix(inner: Fn, steps: list[tuple[str | None, Fn | None]]) -> Fn:
    """``inner.a[k].b``: each step an attribute name or an index closure, applied in a loop."""
    def fn(s: Scope) -> Any:
        obj = inner(s)
        for name, key in steps:  # (name, None) or (None, key)
            obj = index(obj, key(s)) if key is not None else attribute(obj, cast(str, name))
        return obj
    return fn




def unary(op: str, inner: Fn) -> Fn:
    if op == "not":
        return lambda s: not inner(s)
    def negate(s: Scope) -> Any:
        v = inner(s)
        return None if v is None else -v
    return negate


def either(operands: list[Fn]) -> Fn:
    """``a or b or c``: the first true operand, else the last, as in Python."""
    def fn(s: Scope) -> Any:
        for operand in operands:
            value = operand(s)
            if value:
                return value
        return value
    return fn


def both(operands: list[Fn]) -> Fn:
    """``a and b and c``: the first false operand, else the last, as in Python."""
    def fn(s: Scope) -> Any:
        for operand in operands:
            value = operand(s)
            if not value:
                return value
        return value
    return fn


def arith(op: str, a: Any, b: Any) -> Any:
    """``a op b`` with the null rule; a result over the bounds of :mod:`.limits` is refused
    before it is built."""
    if a is None or b is None:
        return None
    if op == "*":
        if isinstance(a, int) and isinstance(b, int):
            if a.bit_length() + b.bit_length() > MAX_INT_BITS:
                raise TooLarge(f"the product would be an integer over the limit of "
                                f"{MAX_INT_BITS} bits")
        elif isinstance(b, int) and isinstance(a, SEQUENCES) and len(a) * b > MAX_EXPR_ITEMS \
                or isinstance(a, int) and isinstance(b, SEQUENCES) and len(b) * a > MAX_EXPR_ITEMS:
            raise TooLarge(f"the result would be over the limit of {MAX_EXPR_ITEMS} items")
    elif op == "+":
        if isinstance(a, SEQUENCES) and isinstance(b, SEQUENCES) \
                and len(a) + len(b) > MAX_EXPR_ITEMS:
            raise TooLarge(f"the result would be over the limit of {MAX_EXPR_ITEMS} items")
    elif op == "%" and isinstance(a, (str, bytes)):
        raise TooLarge("'%' is for numbers, not for formatting a string")
    return ARITH[op](a, b)


def arith_chain(first: Fn, rest: list[tuple[str, Fn]]) -> Fn:
    """``a + b - c``, left to right in a loop; every operand is evaluated, as before."""
    def fn(s: Scope) -> Any:
        value = first(s)
        for op, operand in rest:
            value = arith(op, value, operand(s))
        return value
    return fn


def comparison(op: str, left: Fn, right: Fn) -> Fn:
    """The closure for comparison ``left op right``, with the null rules of the docstring."""
    if op in ("in", "not in"):
        negated = op == "not in"
        def member(s: Scope) -> bool:
            item, box = left(s), right(s)
            return negated if box is None else (item in box) is not negated
        return member
    if op in ("==", "!="):
        eq = COMPARE[op]
        return lambda s: eq(left(s), right(s))
    order = COMPARE[op]
    def ordered(s: Scope) -> Any:
        a, b = left(s), right(s)
        return a is not None and b is not None and order(a, b)
    return ordered
