"""Signals of time written as text, parsed by a whitelist grammar (never ``eval``).

Scenarios give the target trajectory x_t(t) and the reference Δx_Ref(t) as text such
as ``2*cos(pi/2*t)``, ``2*t`` or ``2*sin(pi/2*t) - 2*t``. The grammar accepts only:

- numbers (``2``, ``0.5``, ``1e-3``), the variable ``t`` (seconds) and the constant ``pi``;
- ``+ - * / **`` and parentheses, with Python's precedence (``**`` binds tighter than
  unary minus and is right-associative);
- the functions ``sin cos tan exp log sqrt abs`` of one argument.

Anything else raises :class:`ExpressionError`, whose message names the offending
text and its position. Parsing builds a tree of closures; evaluating it calls numpy
functions and nothing else, so no text a user typed is ever executed.

    >>> f = parse_expression("2*cos(pi/2*t)")
    >>> float(f(0.0))
    2.0
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["Expression", "ExpressionError", "parse_expression", "MAX_LENGTH", "MAX_DEPTH"]

MAX_LENGTH = 500  # characters; longer text is rejected before parsing
MAX_DEPTH = 64  # nesting of parentheses, functions and operators

_FUNCTIONS: dict[str, Callable] = {
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "exp": np.exp,
    "log": np.log,
    "sqrt": np.sqrt,
    "abs": np.abs,
}
_CONSTANTS = {"pi": math.pi}

_TOKEN = re.compile(
    r"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z_0-9]*)"
    r"|(?P<op>\*\*|[-+*/()]))"
)


class ExpressionError(ValueError):
    """The text is not an expression of the whitelist grammar."""


@dataclass(frozen=True)
class Expression:
    """A parsed signal f(t); call it with a float or a numpy array of times (s)."""

    text: str
    _evaluate: Callable[[np.ndarray], np.ndarray]
    uses_time: bool  # False: a constant (no t in the text)

    def __call__(self, t):
        with np.errstate(all="ignore"):
            return self._evaluate(np.asarray(t, dtype=float))

    def __str__(self) -> str:
        return self.text


def parse_expression(text: str) -> Expression:
    """Parses ``text`` into an :class:`Expression`, or raises :class:`ExpressionError`."""
    if not isinstance(text, str):
        raise ExpressionError(f"expression must be text, got {type(text).__name__} {text!r}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    parser = _Parser(text)
    evaluate = parser.parse()
    return Expression(text, evaluate, parser.uses_time)


class _Parser:
    """Recursive descent over the token list; each rule returns a closure of t."""

    def __init__(self, text: str):
        self._text = text
        self._tokens = self._tokenize(text)
        self._pos = 0
        self.uses_time = False
        self._depth = 0

    def _tokenize(self, text: str) -> list[tuple[str, str, int]]:
        tokens = []
        pos = 0
        while pos < len(text):
            if text[pos:].isspace():
                break
            match = _TOKEN.match(text, pos)
            if match is None or match.end() == pos:
                # Reported when the parser reaches it, so that an earlier mistake (an
                # unknown name, say) is the one named.
                bad = text[pos:].lstrip()[:1]
                where = len(text) - len(text[pos:].lstrip())
                message = f"unexpected character {bad!r} at position {where} in {text!r}"
                tokens.append(("error", message, where))
                break
            kind = match.lastgroup
            tokens.append((kind, match.group(kind), match.start(kind)))
            pos = match.end()
        if not tokens:
            raise ExpressionError("expression is empty")
        return tokens

    def parse(self):
        node = self._sum()
        token = self._peek()
        if token is not None:
            _, value, where = token
            raise ExpressionError(f"unexpected {value!r} at position {where} in {self._text!r}")
        return node

    # -- token helpers ---------------------------------------------------------------
    def _peek(self) -> tuple[str, str, int] | None:
        token = self._tokens[self._pos] if self._pos < len(self._tokens) else None
        if token is not None and token[0] == "error":
            raise ExpressionError(token[1])
        return token

    def _take(self, value: str) -> bool:
        token = self._peek()
        if token is not None and token[0] == "op" and token[1] == value:
            self._pos += 1
            return True
        return False

    def _enter(self):
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise ExpressionError(f"expression nested deeper than {MAX_DEPTH} levels")

    # -- grammar ---------------------------------------------------------------------
    def _sum(self):
        self._enter()
        node = self._product()
        while True:
            if self._take("+"):
                node = _binary(np.add, node, self._product())
            elif self._take("-"):
                node = _binary(np.subtract, node, self._product())
            else:
                break
        self._depth -= 1
        return node

    def _product(self):
        node = self._unary()
        while True:
            if self._take("*"):
                node = _binary(np.multiply, node, self._unary())
            elif self._take("/"):
                node = _binary(np.divide, node, self._unary())
            else:
                return node

    def _unary(self):
        self._enter()
        if self._take("-"):
            operand = self._unary()
            node = lambda t: np.negative(operand(t))  # noqa: E731
        elif self._take("+"):
            node = self._unary()
        else:
            node = self._power()
        self._depth -= 1
        return node

    def _power(self):
        base = self._atom()
        if self._take("**"):
            return _binary(np.power, base, self._unary())
        return base

    def _atom(self):
        token = self._peek()
        if token is None:
            raise ExpressionError(f"expression ends unexpectedly: {self._text!r}")
        kind, value, where = token
        self._pos += 1
        if kind == "number":
            number = float(value)
            return lambda t: np.full_like(t, number) if np.ndim(t) else np.float64(number)
        if kind == "name":
            if value == "t":
                self.uses_time = True
                return lambda t: t
            if value in _CONSTANTS:
                constant = _CONSTANTS[value]
                return lambda t: np.full_like(t, constant) if np.ndim(t) else np.float64(constant)
            if value in _FUNCTIONS:
                function = _FUNCTIONS[value]
                if not self._take("("):
                    raise ExpressionError(f"{value} needs '(' at position {where + len(value)}")
                argument = self._sum()
                if not self._take(")"):
                    raise ExpressionError(
                        f"missing ')' after the argument of {value} in {self._text!r}"
                    )
                return lambda t: function(argument(t))
            raise ExpressionError(
                f"unknown name {value!r} at position {where} in {self._text!r}"
                f" (allowed: t, pi, {', '.join(_FUNCTIONS)})"
            )
        if value == "(":
            node = self._sum()
            if not self._take(")"):
                raise ExpressionError(f"missing ')' for '(' at position {where} in {self._text!r}")
            return node
        raise ExpressionError(f"unexpected {value!r} at position {where} in {self._text!r}")


def _binary(op, left, right):
    return lambda t: op(left(t), right(t))
