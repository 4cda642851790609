"""PerfectPredictor: the paper's perfect estimator (Assumption 1)."""

from __future__ import annotations

import numpy as np

from vs_drake.systems.discrete_derivative import DiscreteDerivative
from vs_drake.systems.predictor_interface import TargetPredictor

__all__ = ["PerfectPredictor"]


class PerfectPredictor(TargetPredictor):
    r"""x̂_t(k) = x_t(k), read from the true target (Section 3.1, Assumption 1).

    .. math::

        \hat x_t(k) = x_t(k), \qquad
        \dot{\hat x}_t(k) = \mathrm{Der}(z)\,x_t(k) = \frac{x_t(k) - x_t(k-1)}{T_h}

    The velocity is the discrete derivative of the perfect position, i.e. E(z) = 1
    followed by Der(z) as in Eq. (31), so that the simulated loop is the linear
    system the paper analyses (an exact ẋ_t(t) would not be). x_t(−1) = x_t(0).

    Besides the :class:`TargetPredictor` ports it reads the oracle input
    ``true_target_position``; the delayed measurement is accepted and ignored.

    .. pydrake_system::

        name: PerfectPredictor
        input_ports:
        - delayed_target_position
        - measurement_valid
        - true_target_position
        output_ports:
        - predicted_target_position
        - predicted_target_velocity
        - prediction_variance
    """

    def __init__(self, *, period_s: float, size: int = 1):
        super().__init__(period_s=period_s, size=size)
        self._true_target_port = self.DeclareVectorInputPort("true_target_position", size)
        self._derivative = DiscreteDerivative(self, period_s=self.period_s, size=size)
        self.DeclarePeriodicDiscreteUpdateEvent(self.period_s, 0.0, self._update)

    def _calc_position(self, context, output):
        output.SetFromVector(self._true_target_port.Eval(context))

    def _calc_velocity(self, context, output):
        output.SetFromVector(
            self._derivative.derivative(context, self._true_target_port.Eval(context))
        )

    def _calc_variance(self, context, output):
        output.SetFromVector(np.zeros(self.size))

    def _update(self, context, discrete_state):
        self._derivative.store(discrete_state, self._true_target_port.Eval(context))
