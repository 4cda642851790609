"""StateSpacePredictor: a bank of Kalman / fixed-gain filters predicting d samples ahead."""

from __future__ import annotations

import numpy as np

from vs_drake.estimation.filter_bank import FilterBank, FilterComponent, Prediction
from vs_drake.systems.recursive_predictor import COMMON_OPTIONS, RecursivePredictor
from vs_drake.validation import check_positive

__all__ = [
    "StateSpacePredictor",
    "DEFAULT_INITIAL_VELOCITY_STD_MPS",
    "DEFAULT_INITIAL_ACCELERATION_STD_MPS2",
    "DEFAULT_INITIAL_JERK_STD_MPS3",
]

# Prior stds of the derivatives at a (re)start, a little above the paper's targets:
# 2 m/s (Fig. 6 ramp), 4.9 m/s² and 7.8 m/s³ (Fig. 6d sine); the turntable needs
# 0.44 m/s, 1.1 m/s², 2.8 m/s³.
DEFAULT_INITIAL_VELOCITY_STD_MPS = 2.0
DEFAULT_INITIAL_ACCELERATION_STD_MPS2 = 5.0
DEFAULT_INITIAL_JERK_STD_MPS3 = 10.0


class StateSpacePredictor(RecursivePredictor):
    r"""Filters x_t(k−d) with one or more linear motion models, predicts d samples ahead.

    Each filter of its :class:`~vs_drake.estimation.filter_bank.FilterBank` keeps the
    posterior (x̂, P) through step k−1 in discrete state. At t_k (see
    :class:`~vs_drake.systems.recursive_predictor.RecursivePredictor` for the timing):

    .. math::

        \bar x = F \hat x(k-1), \quad \bar P = F P(k-1) F^T + Q, \qquad
        (\hat x(k), P(k)) = \text{update of } (\bar x, \bar P) \text{ with } z(k) = x_t(k-d)

        \hat x_t(k) = [F^d \hat x(k)]_0, \quad \dot{\hat x}_t(k) = [F^d \hat x(k)]_1, \quad
        \mathrm{var} = [F^d P(k) F^{dT} + Q_d]_{00}

    where Q_d = Σ_{i<d} F^i Q F^{iT}. Coasting keeps (x̄, P̄) without the update; a
    restart sets x̂ = [z, 0, …], P = diag(σ_z², σ_v0², σ_a0², σ_j0²).

    Subclasses name their filters in :meth:`_components`, whose keyword arguments
    (the model parameters) are the subclass's constructor arguments besides the
    common ones below. With one filter its prediction is the output; :meth:`_combine`
    (overridden by the fuzzy predictor) turns the bank's predictions into one.

    Args:
        initial_velocity_std_mps: σ_v0 (m/s) at a (re)start.
        initial_acceleration_std_mps2: σ_a0 (m/s²), for models with an acceleration state.
        initial_jerk_std_mps3: σ_j0 (m/s³), for models with a jerk state.
        options: those of :class:`~vs_drake.systems.recursive_predictor.RecursivePredictor`
            (:data:`~vs_drake.systems.recursive_predictor.COMMON_OPTIONS`), and the models'
            parameters, the keyword arguments of :meth:`_components`.
    """

    def __init__(
        self,
        *,
        initial_velocity_std_mps: float = DEFAULT_INITIAL_VELOCITY_STD_MPS,
        initial_acceleration_std_mps2: float = DEFAULT_INITIAL_ACCELERATION_STD_MPS2,
        initial_jerk_std_mps3: float = DEFAULT_INITIAL_JERK_STD_MPS3,
        **options,
    ):
        # The common options go to RecursivePredictor, the rest are the models'.
        common = {name: options.pop(name) for name in COMMON_OPTIONS if name in options}
        super().__init__(**common)
        rate_stds = (
            check_positive("initial_velocity_std_mps", initial_velocity_std_mps),
            check_positive("initial_acceleration_std_mps2", initial_acceleration_std_mps2),
            check_positive("initial_jerk_std_mps3", initial_jerk_std_mps3),
        )
        components = self._components(
            period_s=self.period_s, measurement_std_m=self.measurement_std_m, **options
        )
        self._bank = FilterBank(
            components,
            measurement_std_m=self.measurement_std_m,
            initial_rate_stds=rate_stds,
            delay_steps=self.delay_steps,
            size=self.size,
        )
        self._estimate_size = int(np.prod(self._bank.state_shape))
        (self._posterior,) = self._declare_memory(self._estimate_size * (1 + self._bank.order))

    @property
    def bank(self) -> FilterBank:
        return self._bank

    @staticmethod
    def _components(*, period_s: float, measurement_std_m: float) -> list[FilterComponent]:
        """The bank's filters for these model parameters (keyword arguments)."""
        raise NotImplementedError

    def posterior(self, memory: tuple) -> tuple[np.ndarray, np.ndarray]:
        """(x̂, P) of every filter, shapes (C, m, n) and (C, m, n, n), from the stored memory.

        The first memory group is the posterior [x̂, P], flattened in C order.
        """
        flat = memory[0]
        return (
            flat[: self._estimate_size].reshape(self._bank.state_shape),
            flat[self._estimate_size :].reshape(self._bank.covariance_shape),
        )

    def _start(self, memory, measurement):
        return self._flatten(*self._bank.start(measurement))

    def _advance(self, memory, measurement):
        predicted = self._bank.predict(*self.posterior(memory))
        return self._flatten(*self._bank.correct(*predicted, measurement))

    def _coast(self, memory):
        return self._flatten(*self._bank.predict(*self.posterior(memory)))

    def _predict(self, memory):
        estimate, covariance = self.posterior(memory)
        return self._combine(memory, estimate, self._bank.predict_ahead(estimate, covariance))

    def _combine(self, memory, estimate: np.ndarray, prediction: Prediction):
        """The outputs from the bank's per-filter predictions: here, the only filter's."""
        return prediction.position[0], prediction.velocity[0], prediction.variance[0]

    @staticmethod
    def _flatten(estimate, covariance):
        return (np.concatenate([estimate.ravel(), covariance.ravel()]),)
