"""The discrete derivator Der(z) = (z − 1)/(T·z) as state inside a LeafSystem."""

from __future__ import annotations

import numpy as np

__all__ = ["DiscreteDerivative"]


class DiscreteDerivative:
    r"""Der(z) = (z − 1)/(T z) (Table 1): ẏ(k) = (y(k) − y(k−1)) / T.

    Declares, in ``system``, a discrete state group for y(k−1) and one for a
    "started" flag. Until the first update the signal is taken to have been at rest
    (y(−1) = y(0)), so the derivative at k = 0 is 0 (PAPER-NOTES, "Conventions").
    The owning system must call :meth:`store` from its periodic update at period T.
    """

    def __init__(self, system, *, period_s: float, size: int):
        self._period_s = period_s
        self._previous = system.DeclareDiscreteState(size)
        self._started = system.DeclareDiscreteState(1)

    def derivative(self, context, current: np.ndarray) -> np.ndarray:
        """(y(k) − y(k−1))/T for the step-k value ``current``."""
        if not context.get_discrete_state(self._started).get_value()[0]:
            return np.zeros_like(current)
        previous = context.get_discrete_state(self._previous).get_value()
        return (current - previous) / self._period_s

    def store(self, discrete_state, current: np.ndarray) -> None:
        """Remembers y(k) as the next step's y(k−1)."""
        discrete_state.set_value(self._previous, current)
        discrete_state.set_value(self._started, [1.0])
