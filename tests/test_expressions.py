"""The whitelist expression parser: values, errors, and fuzzing (it never runs code)."""

import builtins
import math
import re
from unittest import mock

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from vs_drake.expressions import (
    MAX_DEPTH,
    MAX_LENGTH,
    Expression,
    ExpressionError,
    parse_expression,
)


@pytest.mark.parametrize(
    "text,t,expected",
    [
        ("2*cos(pi/2*t)", 0.3, 2 * math.cos(math.pi / 2 * 0.3)),
        ("2*t", 1.25, 2.5),
        ("2*sin(pi/2*t) - 2*t", 0.7, 2 * math.sin(math.pi / 2 * 0.7) - 1.4),
        ("-2**2", 0.0, -4.0),  # ** binds tighter than unary minus, as in Python
        ("2**-1", 0.0, 0.5),
        ("2**3**2", 0.0, 512.0),  # right-associative
        ("1 - 2 - 3", 0.0, -4.0),  # left-associative
        ("8 / 4 / 2", 0.0, 1.0),
        ("(1 + 2) * 3", 0.0, 9.0),
        ("sqrt(abs(-t)) + exp(0) + log(1) + tan(0)", 4.0, 3.0),
        ("1e-3 + .5 + 2.", 0.0, 2.501),
        ("+t", 3.0, 3.0),
        ("  t  ", 3.0, 3.0),
    ],
)
def test_values_match_the_formula(text, t, expected):
    assert float(parse_expression(text)(t)) == pytest.approx(expected, rel=1e-15, abs=1e-15)


def test_vectorised_evaluation():
    f = parse_expression("2*t + 1")
    np.testing.assert_array_equal(f(np.array([0.0, 1.0, 2.0])), [1.0, 3.0, 5.0])
    np.testing.assert_array_equal(parse_expression("3")(np.array([0.0, 1.0])), [3.0, 3.0])


@pytest.mark.parametrize(
    "text,message",
    [
        ("", "expression is empty"),
        ("   ", "expression is empty"),
        ("x", "unknown name 'x'"),
        ("__import__", "unknown name '__import__'"),
        ("t.real", "unexpected character '.'"),
        ("'t'", 'unexpected character "\'"'),
        ("2t", "unexpected 't' at position 1"),
        ("sin t", "sin needs '('"),
        ("sin(t", "missing ')' after the argument of sin"),
        ("(t", "missing ')'"),
        ("t)", "unexpected ')'"),
        ("t +", "ends unexpectedly"),
        ("t ^ 2", "unexpected character '^'"),
        ("t // 2", "unexpected '/'"),
        ("max(t)", "unknown name 'max'"),
        ("max(t, 1)", "unknown name 'max'"),
        ("t, 1", "unexpected character ','"),
        ("'t'", "unexpected character"),
        ("(" * (MAX_DEPTH + 5) + "t" + ")" * (MAX_DEPTH + 5), "nested deeper"),
        ("-" * (MAX_DEPTH + 5) + "t", "nested deeper"),
        ("t+" * MAX_LENGTH + "t", "longer than"),
    ],
)
def test_malformed_or_unsafe_text_is_rejected(text, message):
    with pytest.raises(ExpressionError, match=re.escape(message)):
        parse_expression(text)


def test_not_text_is_rejected():
    with pytest.raises(ExpressionError, match="expression must be text"):
        parse_expression(3)


ALPHABET = "t0123456789.eE+-*/() _abcdefghijklmnopqrsuvwxyz'\"[]{}:;,=^!@#$%&|~`\\\n"


@given(st.text(alphabet=ALPHABET, max_size=80) | st.text(max_size=40))
def test_fuzz_any_text_parses_or_raises_expression_error_and_never_evaluates_code(text):
    forbidden = mock.Mock(side_effect=AssertionError("code was executed"))
    with (
        mock.patch.object(builtins, "eval", forbidden),
        mock.patch.object(builtins, "exec", forbidden),
        mock.patch.object(builtins, "compile", forbidden),
    ):
        try:
            expression = parse_expression(text)
        except ExpressionError:
            return
        assert isinstance(expression, Expression)
        value = expression(np.array([0.0, 0.5, 2.0]))
        assert np.shape(value) in ((), (3,))
    forbidden.assert_not_called()


# Random well-formed expressions, each built with its value so the check needs no eval.
_LEAVES = st.one_of(
    st.floats(min_value=0, max_value=100, allow_nan=False).map(
        lambda v: (repr(v), lambda t, v=v: v)
    ),
    st.just(("t", lambda t: t)),
    st.just(("pi", lambda t: math.pi)),
)


def _combine(children):
    def binary(pair, op):
        (a, fa), (b, fb) = pair
        symbol, fn = op
        return f"({a} {symbol} {b})", lambda t: fn(fa(t), fb(t))

    ops = st.sampled_from(
        [("+", lambda x, y: x + y), ("-", lambda x, y: x - y), ("*", lambda x, y: x * y)]
    )
    functions = st.sampled_from([("sin", math.sin), ("cos", math.cos), ("abs", abs)])
    return st.one_of(
        st.builds(binary, st.tuples(children, children), ops),
        st.builds(lambda c, f: (f"{f[0]}({c[0]})", lambda t: f[1](c[1](t))), children, functions),
        st.builds(lambda c: (f"-{c[0]}", lambda t: -c[1](t)), children),
    )


@given(st.recursive(_LEAVES, _combine, max_leaves=12), st.floats(min_value=-5, max_value=5))
def test_fuzz_well_formed_expressions_evaluate_like_the_tree_they_came_from(pair, t):
    text, reference = pair
    expected = reference(t)
    got = float(parse_expression(text)(t))
    assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)
