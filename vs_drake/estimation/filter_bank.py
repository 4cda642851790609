r"""Kalman and fixed-gain filters on linear motion models, several models × axes at once.

Every filter of the bank runs the same recursion on its own model (F, Q) with the
measurement z = H x + v, H = [1, 0, …], R = σ_z²:

.. math::

    \bar x = F \hat x, \qquad \bar P = F P F^T + Q                    \quad\text{(time update)}

    ν = z - H\bar x, \quad S = H \bar P H^T + R, \quad
    K = \bar P H^T / S \ \text{(Kalman) or the fixed gain (α-β, α-β-γ)}

    \hat x = \bar x + K ν, \qquad
    P = (I - K H)\bar P (I - K H)^T + R K K^T                         \quad\text{(Joseph form)}

and predicts d samples ahead with the model, (F^d x̂, F^d P F^{dT} + Q_d)
(:func:`~vs_drake.estimation.motion_models.propagation`). The Joseph form is the
covariance of the estimate for *any* gain, so a fixed-gain filter reports the true
error variance of its estimate under the model, and with the steady-state gain it
converges to the Kalman filter's.

A filter (re)starts from a measurement z with x̂ = [z, 0, 0, …] and
P = diag(σ_z², σ_v0², σ_a0², σ_j0²): the posterior of a prior that knows nothing of
the position and takes the target's derivatives to be zero-mean with stds σ_v0,
σ_a0, σ_j0 (at rest before t = 0, PAPER-NOTES' convention).

Shapes: C filters (``components``) × m axes, state dimension n = the largest model
order. A smaller model is padded with zero rows and columns of F, Q, P and gain,
which stay exactly zero, so the whole bank is updated by a handful of batched numpy
calls (a predictor's update must cost < 50 µs in Python).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vs_drake.estimation.motion_models import MotionModel, propagation
from vs_drake.validation import check_count, check_positive, check_size

__all__ = ["FilterComponent", "FilterBank", "Prediction"]


@dataclass(frozen=True, eq=False)
class FilterComponent:
    """One filter: a motion model and its gain (None: the time-varying Kalman gain)."""

    model: MotionModel
    fixed_gain: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Prediction:
    """d-step predictions of every filter, shape (C, m)."""

    position: np.ndarray
    velocity: np.ndarray
    variance: np.ndarray


class FilterBank:
    """C filters × m axes on one measurement stream per axis (see the module docstring).

    Args:
        components: the filters, each a :class:`FilterComponent` at the same period.
        measurement_std_m: σ_z (m), R = σ_z².
        initial_rate_stds: (σ_v0, σ_a0, σ_j0, …), the prior stds of the derivatives at a
            (re)start, as many as the largest model needs.
        delay_steps: d >= 0, the prediction horizon in samples.
        size: m, the number of axes.
    """

    def __init__(
        self,
        components: Sequence[FilterComponent],
        *,
        measurement_std_m: float,
        initial_rate_stds: Sequence[float],
        delay_steps: int,
        size: int = 1,
    ):
        if not components:
            raise ValueError(f"components must be a non-empty list, got {components!r}")
        periods = {c.model.period_s for c in components}
        if len(periods) != 1:
            raise ValueError(f"components must share one period, got {sorted(periods)}")
        self._size = check_size(size)
        self._delay_steps = check_count("delay_steps", delay_steps)
        self._variance_r = check_positive("measurement_std_m", measurement_std_m) ** 2
        n = max(c.model.order for c in components)
        if len(initial_rate_stds) < n - 1:
            raise ValueError(
                f"initial_rate_stds must have {n - 1} values, got {list(initial_rate_stds)!r}"
            )
        rate_stds = [check_positive("initial_rate_stds", s) for s in initial_rate_stds[: n - 1]]
        self._order = n
        C = len(components)
        self._components = tuple(components)
        transition = np.zeros((C, 1, n, n))
        noise = np.zeros((C, 1, n, n))
        fixed_gain = np.zeros((C, 1, n))
        uses_kalman_gain = np.zeros((C, 1, 1), dtype=bool)
        initial_covariance = np.zeros((C, 1, n, n))
        ahead = np.zeros((C, 1, 2, n))  # rows 0 and 1 of F^d
        ahead_noise = np.zeros((C, 1, 1, 1))
        for c, component in enumerate(components):
            order = component.model.order
            transition[c, 0, :order, :order] = component.model.transition
            noise[c, 0, :order, :order] = component.model.process_noise
            if component.fixed_gain is None:
                uses_kalman_gain[c] = True
            else:
                gain = np.asarray(component.fixed_gain, dtype=float)
                if gain.shape != (order,):
                    raise ValueError(f"fixed_gain must have {order} values, got {gain!r}")
                fixed_gain[c, 0, :order] = gain
            variances = [self._variance_r] + [s * s for s in rate_stds[: order - 1]]
            initial_covariance[c, 0, :order, :order] = np.diag(variances)
            power, accumulated = propagation(component.model, self._delay_steps)
            ahead[c, 0, :, :order] = power[:2]
            ahead_noise[c, 0] = accumulated[0, 0]
        self._transition = transition
        self._transition_t = np.swapaxes(transition, -1, -2).copy()
        self._noise = noise
        # K = c/S · mask + fixed gain, as columns (C, 1, n, 1): one expression for both kinds.
        self._kalman_mask = uses_kalman_gain[..., None].astype(float)
        self._fixed_gain = fixed_gain[..., None]
        self._initial_covariance = initial_covariance
        self._ahead = ahead
        self._ahead_position = ahead[:, :, :1, :].copy()
        self._ahead_position_t = np.swapaxes(self._ahead_position, -1, -2).copy()
        self._ahead_noise = ahead_noise

    # -- shapes ------------------------------------------------------------------------
    @property
    def num_components(self) -> int:
        return len(self._components)

    @property
    def order(self) -> int:
        """n, the (padded) state dimension."""
        return self._order

    @property
    def size(self) -> int:
        return self._size

    @property
    def delay_steps(self) -> int:
        return self._delay_steps

    @property
    def state_shape(self) -> tuple[int, int, int]:
        return (self.num_components, self._size, self._order)

    @property
    def covariance_shape(self) -> tuple[int, int, int, int]:
        return (self.num_components, self._size, self._order, self._order)

    # -- the recursion -----------------------------------------------------------------
    def start(self, measurement: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x̂, P) of every filter (re)started from ``measurement`` (one value per axis)."""
        estimate = np.zeros(self.state_shape)
        estimate[:, :, 0] = measurement
        covariance = np.broadcast_to(self._initial_covariance, self.covariance_shape).copy()
        return estimate, covariance

    def predict(self, estimate: np.ndarray, covariance: np.ndarray):
        """Time update (x̄, P̄) = (F x̂, F P Fᵀ + Q)."""
        predicted = (self._transition @ estimate[..., None])[..., 0]
        return predicted, self._transition @ covariance @ self._transition_t + self._noise

    def correct(self, predicted: np.ndarray, covariance: np.ndarray, measurement: np.ndarray):
        """Measurement update of (x̄, P̄) with z (one value per axis), Joseph form.

        With c = P̄ Hᵀ and S = H P̄ Hᵀ + R, the Joseph form expands to
        P = P̄ + K (S Kᵀ − cᵀ) − c Kᵀ (fewer numpy calls than forming I − K H).
        """
        innovation_variance = covariance[..., :1, :1] + self._variance_r  # S, (C, m, 1, 1)
        cross = covariance[..., :, :1]  # c = P̄ Hᵀ, (C, m, n, 1)
        gain = cross * (self._kalman_mask / innovation_variance) + self._fixed_gain
        innovation = measurement - predicted[..., 0]
        estimate = predicted + gain[..., 0] * innovation[..., None]
        gain_t = np.swapaxes(gain, -1, -2)
        corrected = (
            covariance
            + gain @ (gain_t * innovation_variance - np.swapaxes(cross, -1, -2))
            - cross @ gain_t
        )
        return estimate, corrected

    def predict_ahead(self, estimate: np.ndarray, covariance: np.ndarray) -> Prediction:
        """Positions, velocities and position variances d samples ahead, shape (C, m)."""
        motion = self._ahead @ estimate[..., None]  # (C, m, 2, 1): [F^d x̂]_0, [F^d x̂]_1
        variance = self._ahead_position @ covariance @ self._ahead_position_t + self._ahead_noise
        return Prediction(motion[..., 0, 0], motion[..., 1, 0], variance[..., 0, 0])
