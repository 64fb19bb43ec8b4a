"""The guard/condition expression language: grammar, null rules, functions and errors."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from rosa.engine.errors import ConfigError, RosaError, Where
from rosa.engine.expr import BUILTINS, Expr, ExprError, compile_expr, parse_duration

WHERE = Where("b.yaml", 7, "states.idle.on.face[0].guard")


def ev(text: str, **scope):
    return compile_expr(text).eval(scope)


def syntax_error(text: str, **kwargs) -> str:
    with pytest.raises(ConfigError) as info:
        compile_expr(text, WHERE, **kwargs)
    assert info.value.where == WHERE
    message = str(info.value)
    assert message.startswith("b.yaml:7: states.idle.on.face[0].guard: in expression ")
    assert f"'{text}'" in message
    return message


# --- literals -----------------------------------------------------------------------------


@pytest.mark.parametrize("text, value", [
    ("42", 42), ("0", 0), ("2.5", 2.5), (".5", 0.5), ("1e3", 1000.0), ("2.", 2.0),
    ("true", True), ("True", True), ("false", False), ("False", False),
    ("null", None), ("None", None),
    ("'single'", "single"), ('"double"', "double"), ("''", ""),
    ("[]", []), ("[1, 'a', null]", [1, "a", None]), ("[1, 2,]", [1, 2]), ("[[1], []]", [[1], []]),
])
def test_literals(text, value):
    result = ev(text)
    assert result == value and type(result) is type(value)


@pytest.mark.parametrize("text, seconds", [
    ("2.5s", 2.5), ("300ms", 0.3), ("1min", 60.0), ("2s", 2.0), ("0ms", 0.0), ("1.5min", 90.0),
])
def test_durations_are_float_seconds(text, seconds):
    result = ev(text)
    assert isinstance(result, float) and result == pytest.approx(seconds)


def test_duration_in_arithmetic_and_comparison():
    assert ev("elapsed > 2.5s", elapsed=3.0) is True
    assert ev("elapsed > 300ms", elapsed=0.2) is False
    assert ev("2 * 500ms") == pytest.approx(1.0)


@pytest.mark.parametrize("text, value", [
    (r"'a\'b'", "a'b"), (r'"a\"b"', 'a"b'), (r"'back\\slash'", "back\\slash"),
    (r"'tab\there'", "tab\there"), (r"'line\nbreak'", "line\nbreak"), (r"'\r\0'", "\r\0"),
    ("'say \"hi\"'", 'say "hi"'), ('"it\'s"', "it's"),
])
def test_strings_with_escapes(text, value):
    assert ev(text) == value


# --- operators and precedence -------------------------------------------------------------


@pytest.mark.parametrize("text, value", [
    ("1 + 2", 3), ("5 - 7", -2), ("3 * 4", 12), ("7 / 2", 3.5), ("7 % 3", 1), ("-3", -3),
    ("- -3", 3), ("'a' + 'b'", "ab"),
    ("1 == 1", True), ("1 == 2", False), ("1 != 2", True), ("'a' != 'a'", False),
    ("1 < 2", True), ("2 < 1", False), ("2 <= 2", True), ("3 <= 2", False),
    ("3 > 2", True), ("2 > 3", False), ("2 >= 2", True), ("1 >= 2", False),
    ("2 in [1, 2]", True), ("3 in [1, 2]", False), ("3 not in [1, 2]", True),
    ("2 not in [1, 2]", False), ("'ell' in 'hello'", True),
    ("not true", False), ("not 0", True), ("not null", True),
    ("true and false", False), ("true or false", True),
])
def test_every_operator(text, value):
    assert ev(text) == value


@pytest.mark.parametrize("text, value", [
    ("1 + 2 * 3", 7), ("(1 + 2) * 3", 9), ("10 - 4 - 3", 3), ("12 / 2 / 3", 2.0),
    ("2 * 3 % 4", 2), ("-2 * 3", -6), ("-(2 + 3)", -5), ("1 + 2 == 3", True),
    ("not 1 == 2", True), ("not true and false", False), ("not (true and false)", True),
    ("true or false and false", True), ("(true or false) and false", False),
    ("false and true or true", True), ("1 + 1 in [2]", True), ("not 3 in [1]", True),
])
def test_precedence(text, value):
    assert ev(text) == value


def test_and_or_short_circuit_and_return_operands():
    assert ev("a or 'default'", a="") == "default"
    assert ev("a or 'default'", a="set") == "set"
    assert ev("a and a.b", a=None) is None
    assert ev("a and b", a=0, b=1) == 0
    assert ev("a and b", a=1, b=[]) == []
    # the right side is not evaluated when the left decides: 1/0 would raise
    assert ev("false and 1 / 0 > 0") is False
    assert ev("true or 1 / 0 > 0") is True


# --- names, attributes, indexing and the null rules ----------------------------------------


def test_missing_root_name_is_null():
    assert ev("face") is None
    assert ev("face == null") is True


def test_dict_key_access():
    scope = {"face": {"identity": 3, "box": {"w": 10}}, "words": {"yes": 1}}
    assert compile_expr("face.identity").eval(scope) == 3
    assert compile_expr("face.box.w * 2").eval(scope) == 20
    assert compile_expr("face.missing").eval(scope) is None
    assert compile_expr("words['yes']").eval(scope) == 1
    assert compile_expr("words['no']").eval(scope) is None
    assert compile_expr("face['box']['w']").eval(scope) == 10


def test_object_attribute_access():
    face = SimpleNamespace(identity=4, box=SimpleNamespace(w=2))
    assert ev("face.identity", face=face) == 4
    assert ev("face.box.w", face=face) == 2
    assert ev("face.missing", face=face) is None


def test_indexing_lists():
    assert ev("xs[0]", xs=[5, 6]) == 5
    assert ev("xs[-1]", xs=[5, 6]) == 6
    assert ev("xs[1 + 0]", xs=[5, 6]) == 6
    assert ev("xs[2]", xs=[5, 6]) is None  # out of range is null, like a missing key
    assert ev("faces[0].identity", faces=[{"identity": 9}]) == 9
    assert ev("faces[0].identity", faces=[]) is None
    assert ev("'abc'[1]") == "b"


def test_safe_navigation_on_null():
    assert ev("face.identity") is None
    assert ev("face.box.w") is None
    assert ev("face[0]") is None
    assert ev("face.tags[0].name") is None
    assert ev("xs[i]", xs=[1], i=None) is None
    assert ev("face.identity", face=None) is None


def test_ordering_with_null_is_false():
    for op in ("<", "<=", ">", ">="):
        assert ev(f"face.identity {op} 0") is False
        assert ev(f"0 {op} face.identity") is False
        assert ev(f"a {op} b") is False
    assert ev("not (face.identity >= 0)") is True


def test_equality_with_null_is_python():
    assert ev("a == null") is True
    assert ev("a != null") is False
    assert ev("a == 0") is False
    assert ev("a != 0") is True
    assert ev("a == b") is True


def test_arithmetic_with_null_is_null():
    for op in ("+", "-", "*", "/", "%"):
        assert ev(f"a {op} 1") is None
        assert ev(f"1 {op} a") is None
    assert ev("-a") is None
    assert ev("a / 0") is None


def test_in_with_null():
    assert ev("1 in xs") is False
    assert ev("1 not in xs") is True
    assert ev("x in [null, 1]") is True
    assert ev("'k' in d", d={"k": 1}) is True
    assert ev("'k' not in d", d={"k": 1}) is False


def test_guard_from_the_design():
    guard = compile_expr("attention.attentive and face.identity >= 0")
    assert guard.eval({"attention": {"attentive": True}, "face": {"identity": 0}}) is True
    assert guard.eval({"attention": {"attentive": True}, "face": None}) is False
    assert guard.eval({"attention": {"attentive": False}, "face": {"identity": 0}}) is False
    assert guard.eval({}) is None  # `and` returns its falsy operand, as in Python


# --- functions -----------------------------------------------------------------------------


@pytest.mark.parametrize("text, value", [
    ("len(xs)", 3), ("len('abc')", 3), ("abs(-2)", 2), ("min(3, 1, 2)", 1), ("max(xs)", 3),
    ("round(2.567, 2)", 2.57), ("round(2.5)", 2), ("int('42')", 42), ("int(2.9)", 2),
    ("float('1.5')", 1.5), ("str(12)", "12"), ("bool(0)", False), ("bool('x')", True),
    ("any([false, 1])", True), ("all([true, 0])", False), ("all([])", True),
    ("lower('YES')", "yes"), ("upper('yes')", "YES"), ("lower(null)", None),
    ("len(xs) > 2 and max(xs) == 3", True), ("lower(word) in ['yes', 'sure']", True),
])
def test_builtin_functions(text, value):
    assert ev(text, xs=[1, 2, 3], word="Sure") == value


def test_builtins_table_names():
    assert set(BUILTINS) == {"len", "abs", "min", "max", "round", "int", "float", "str", "bool",
                             "any", "all", "lower", "upper"}


def test_injected_functions_extend_and_override():
    functions = {"near": lambda d, limit=1.0: d is not None and d < limit, "len": lambda x: -1}
    expr = compile_expr("near(person.distance) and len('abc') == -1", functions=functions)
    assert expr.eval({"person": {"distance": 0.5}}) is True
    assert expr.eval({"person": {"distance": 2.0}}) is False
    assert compile_expr("near(d, 3)", functions=functions).eval({"d": 2.0}) is True


def test_function_names_are_not_in_names():
    expr = compile_expr("len(faces) > 0 and lower(speech.text) == 'yes'")
    assert expr.names == frozenset({"faces", "speech"})


def test_unknown_function_lists_the_known_ones():
    message = syntax_error("near(d)")
    assert "expected a function (" in message and "at column 1, found 'near'" in message
    for name in BUILTINS:
        assert name in message
    message = syntax_error("frob(1)", functions={"near": abs})
    assert "near" in message and "len" in message


def test_only_functions_can_be_called():
    message = syntax_error("face.identity(1)")
    assert "at column 14, found '('" in message


# --- .names, .text, repr ------------------------------------------------------------------


def test_names_are_the_root_names():
    expr = compile_expr("attention.attentive and face.identity >= 0")
    assert expr.names == frozenset({"attention", "face"})
    assert compile_expr("xs[i].name + other").names == frozenset({"xs", "i", "other"})
    assert compile_expr("1 + 2 and 'a' and true and null").names == frozenset()
    assert compile_expr("a.in.not").names == frozenset({"a"})  # attribute names may be keywords


def test_text_and_repr():
    expr = compile_expr("a  and b")
    assert isinstance(expr, Expr)
    assert expr.text == "a  and b"
    assert repr(expr) == "Expr('a  and b')"


# --- syntax errors ------------------------------------------------------------------------


@pytest.mark.parametrize("text, expected", [
    ("", "expected a value at column 1, found end of expression"),
    ("1 +", "expected a value at column 4, found end of expression"),
    ("a b", "expected an operator or end of expression at column 3, found 'b'"),
    ("(a", "expected ')' at column 3, found end of expression"),
    ("a)", "expected an operator or end of expression at column 2, found ')'"),
    ("xs[0", "expected ']' at column 5, found end of expression"),
    ("[1 2]", "expected ',' or ']' at column 4, found '2'"),
    ("len(1 2)", "expected ',' or ')' at column 7, found '2'"),
    ("a = 1", "expected '==' at column 3, found '='"),
    ("a && b", "expected 'and' at column 3, found '&'"),
    ("a.", "expected an attribute name at column 3, found end of expression"),
    ("a.1", "expected an operator or end of expression at column 2, found '.1'"),
    ("'open", "expected a closing \"'\" at column 6, found end of expression"),
    (r"'bad\q'", "expected an escape such as \\n, \\\\ or \\' at column 5, found '\\q'"),
    ("a and", "expected a value at column 6, found end of expression"),
    ("not", "expected a value at column 4, found end of expression"),
    ("in", "expected a value at column 1, found 'in'"),
    ("2x", "expected an operator or end of expression at column 2, found 'x'"),
    ("a not b", "expected an operator or end of expression at column 3, found 'not'"),
    ("a $ b", "expected a value or an operator at column 3, found '$'"),
])
def test_syntax_errors_name_file_line_path_and_column(text, expected):
    message = syntax_error(text)
    assert message.endswith(expected), message
    assert message.count(":") >= 3


def test_syntax_error_message_is_one_sentence():
    message = syntax_error("face.identity >= ")
    assert message == ("b.yaml:7: states.idle.on.face[0].guard: in expression "
                       "'face.identity >= ': expected a value at column 18, "
                       "found end of expression")


def test_chained_comparison_is_rejected():
    message = syntax_error("a < b < c")
    assert "comparisons cannot be chained" in message and "at column 7, found '<'" in message
    syntax_error("a == b == c")
    syntax_error("a in b not in c")
    assert ev("a < b and b < c", a=1, b=2, c=3) is True
    assert ev("(a < b) == true", a=1, b=2) is True


@pytest.mark.parametrize("text", ["a._x", "a.__class__", "a.b.__dict__", "xs[0]._private"])
def test_private_attributes_are_rejected(text):
    message = syntax_error(text)
    assert "expected a public attribute name (not starting with '_')" in message


def test_default_where_and_non_text():
    with pytest.raises(ConfigError, match=r"^<input>: in expression '1 \+'"):
        compile_expr("1 +")
    with pytest.raises(ConfigError, match="expected an expression as text, got 3"):
        compile_expr(3, WHERE)  # type: ignore[arg-type]


# --- evaluation errors --------------------------------------------------------------------


@pytest.mark.parametrize("text, fragment", [
    ("1 / 0", "division by zero"),
    ("x % 0", "modulo by zero"),
    ("len(x)", "len() failed: object of type 'int' has no len()"),
    ("int('abc')", "int() failed: invalid literal"),
    ("'a' + x", "can only concatenate str"),
    ("'a' < x", "'<' not supported"),
    ("x[0]", "'int' object is not subscriptable"),
    ("1 in x", "argument of type 'int' is not"),
    ("-'a'", "bad operand type for unary -"),
])
def test_evaluation_errors_are_expr_errors(text, fragment):
    expr = compile_expr(text)
    with pytest.raises(ExprError) as info:
        expr.eval({"x": 3})
    assert isinstance(info.value, RosaError)
    assert str(info.value).startswith(f"in expression '{text}': ")
    assert fragment in str(info.value)


def test_evaluation_error_names_where_it_was_written():
    expr = compile_expr("len(n) > 0", WHERE)
    with pytest.raises(ExprError) as info:
        expr.eval({"n": 5})
    assert info.value.where == WHERE
    assert str(info.value) == ("b.yaml:7: states.idle.on.face[0].guard: in expression "
                               "'len(n) > 0': len() failed: object of type 'int' has no len()")


def test_a_raising_plugin_function_is_an_expr_error():
    def boom(x):
        raise RuntimeError("sensor offline")

    expr = compile_expr("boom(1)", functions={"boom": boom})
    with pytest.raises(ExprError, match=r"in expression 'boom\(1\)': boom\(\) failed: sensor"):
        expr.eval({})


# --- parse_duration -----------------------------------------------------------------------


@pytest.mark.parametrize("value, seconds", [
    (3, 3.0), (2.5, 2.5), (0, 0.0), ("2.5s", 2.5), ("300ms", 0.3), ("1min", 60.0),
    ("0.5 s", 0.5), (" 10s ", 10.0), ("1.5min", 90.0),
])
def test_parse_duration(value, seconds):
    result = parse_duration(value, WHERE)
    assert isinstance(result, float) and result == pytest.approx(seconds)


@pytest.mark.parametrize("value", ["3", "soon", "2.5 h", "-1s", "s", -1, True, None, [1],
                                   float("inf"), float("nan")])
def test_parse_duration_rejects(value):
    with pytest.raises(ConfigError) as info:
        parse_duration(value, WHERE)
    assert str(info.value) == ("b.yaml:7: states.idle.on.face[0].guard: expected a duration "
                               f"such as 2.5s or 300ms, got {value!r}")


# --- bounds (engine/limits.py) --------------------------------------------------------------


@pytest.mark.parametrize("text, fragment", [
    ("x * 'ab'", "the result would be over the limit of 100000 items"),
    ("[0] * x", "the result would be over the limit of 100000 items"),
    ("s + s", "the result would be over the limit of 100000 items"),
    ("x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x *"
     " x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x * x",
     "the product would be an integer over the limit of 1024 bits"),
    ("s % 1", "'%' is for numbers, not for formatting a string"),
    ("round(5, -x)", "round() failed: ndigits -100000000 is over the limit of 400"),
])
def test_results_over_a_bound_are_refused_when_evaluated(text, fragment):
    expr = compile_expr(text, WHERE)
    with pytest.raises(ExprError) as info:
        expr.eval({"x": 100_000_000, "s": "%0999d" + "y" * 60_000})
    assert str(info.value).startswith("b.yaml:7: states.idle.on.face[0].guard: in expression ")
    assert fragment in str(info.value)


@pytest.mark.parametrize("text, fragment", [
    ("'x' * 100000000", "the result would be over the limit of 100000 items"),
    ("('ab' * 1000) * 1000", "the result would be over the limit of 100000 items"),
    ("['x'] * -(-100000000)", "the result would be over the limit of 100000 items"),
    ("'%0999999999d' % 1", "'%' is for numbers"),
    ("10**10**10", "there is no power operator '**' (column 3); write x * x"),
    ("(" * 51 + "1" + ")" * 51, "nested more than 50 levels deep at column 51"),
    ("not " * 51 + "x", "nested more than 50 levels deep"),
    ("f(" * 51 + ")" * 51, "nested more than 50 levels deep"),
])
def test_constants_over_a_bound_are_refused_when_loading(text, fragment):
    with pytest.raises(ConfigError) as info:
        compile_expr(text, WHERE, functions={"f": min})
    message = str(info.value)
    assert message.startswith("b.yaml:7: states.idle.on.face[0].guard: in expression ")
    assert fragment in message and "\n" not in message


def test_5000_nested_parentheses_are_refused_without_a_traceback():
    with pytest.raises(ConfigError, match=r"^b\.yaml:7: .*an expression of 10001 characters is "
                                          r"over the limit of 10000$"):
        compile_expr("(" * 5000 + "x" + ")" * 5000, WHERE)


def test_nesting_within_the_bound_and_long_chains_evaluate():
    assert ev("(" * 49 + "1" + ")" * 49) == 1
    assert ev("+".join(["1"] * 3000)) == 3000                   # evaluated in a loop
    assert ev(" or ".join(["x"] * 1500 + ["1"]), x=0) == 1
    assert ev(".".join(["a"] * 3000), a={"a": None}) is None
    assert ev("'ab' * 3 + 'c' * 2") == "abababcc"


def test_a_long_expression_is_shown_cut_in_its_message():
    with pytest.raises(ConfigError) as info:
        compile_expr("x + " * 50 + "+", WHERE)
    assert "in expression 'x + x + " in str(info.value) and "...':" in str(info.value)
