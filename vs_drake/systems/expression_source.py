"""ExpressionSource: a signal of time given as text (x_t(t), Δx_Ref(t))."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.expressions import Expression, parse_expression

__all__ = ["ExpressionSource"]


class ExpressionSource(LeafSystem):
    r"""Outputs y(t) = [f_1(t), …, f_m(t)], each f_i parsed by :mod:`vs_drake.expressions`.

    The output is a continuous function of the context time, evaluated exactly at
    every sample instant; nothing is sampled or held here.

    .. pydrake_system::

        name: ExpressionSource
        output_ports:
        - signal

    Args:
        expressions: one expression text (or parsed :class:`Expression`) per axis.
    """

    def __init__(self, *, expressions: Sequence[str | Expression]):
        super().__init__()
        if isinstance(expressions, str | Expression) or len(expressions) == 0:
            raise ValueError(f"expressions must be a non-empty list, got {expressions!r}")
        self._functions = [
            e if isinstance(e, Expression) else parse_expression(e) for e in expressions
        ]
        self._signal_port = self.DeclareVectorOutputPort(
            "signal",
            BasicVector(len(self._functions)),
            self._calc_signal,
            prerequisites_of_calc={self.time_ticket()},
        )

    @property
    def expressions(self) -> list[str]:
        return [f.text for f in self._functions]

    def evaluate(self, t) -> np.ndarray:
        """The signal at time(s) t, shape (m,) for a scalar t or (m, len(t))."""
        return np.array([f(t) for f in self._functions], dtype=float)

    def _calc_signal(self, context, output):
        output.SetFromVector(self.evaluate(context.get_time()))
