"""Fixed-gain predictors: the α-β and α-β-γ filters, d-step prediction by the model."""

from __future__ import annotations

from collections.abc import Callable

from vs_drake.estimation.filter_bank import FilterComponent
from vs_drake.estimation.motion_models import (
    constant_acceleration_model,
    constant_velocity_model,
)
from vs_drake.estimation.steady_state_gains import (
    alpha_beta_from_tracking_index,
    alpha_beta_gain,
    alpha_beta_gamma_from_tracking_index,
    alpha_beta_gamma_gain,
    tracking_index,
)
from vs_drake.systems.kalman_predictors import (
    DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
    DEFAULT_ACCELERATION_STD_MPS2,
)
from vs_drake.systems.state_space_predictor import StateSpacePredictor

__all__ = [
    "AlphaBetaPredictor",
    "AlphaBetaGammaPredictor",
    "alpha_beta_component",
    "alpha_beta_gamma_component",
]


class AlphaBetaPredictor(StateSpacePredictor):
    r"""The α-β filter (steady-state CV Kalman filter), predicting d samples ahead.

    With z(k) = x_t(k−d) and ν = z(k) − (x̂(k−1) + T v̂(k−1)):

    .. math::

        \hat x(k) = \hat x(k-1) + T\hat v(k-1) + α ν, \qquad
        \hat v(k) = \hat v(k-1) + \frac{β}{T} ν, \qquad
        \hat x_t(k) = \hat x(k) + d T \hat v(k), \quad \dot{\hat x}_t(k) = \hat v(k)

    Gains, in order of precedence: ``alpha`` and ``beta`` given directly (in the
    stability region 0 < α < 2, 0 < β < 4 − 2α); a ``tracking_index`` λ; by default
    λ = σ_a T²/σ_z, which makes it the steady state of :class:`KalmanCVPredictor` with
    the same noise. As a filter from z to x̂_t it is LTI:

    .. math::

        \frac{\hat X_t}{Z} = \frac{(α + dβ) + (β - α - dβ) z^{-1}}
                                  {1 + (α + β - 2) z^{-1} + (1 - α) z^{-2}}

    so on a parabola of acceleration a its steady-state prediction error is
    −a T² [(1 − α)/β + d(α/β − 1/2) + d²/2] (the classic lag (1 − α) a T²/β at d = 0),
    and on a sinusoid it is the frequency response of the error filter above minus z^d.
    The variance output is the Joseph-form covariance of the fixed-gain filter under the
    CV model (σ_a, σ_z), grown by coasting like the Kalman filter's.

    Ports: the :class:`~vs_drake.systems.predictor_interface.TargetPredictor` interface.

    Args:
        alpha, beta: the gains, both or neither.
        tracking_index: λ > 0, instead of alpha and beta.
        acceleration_std_mps2: σ_a (m/s²) of the CV model (variance, default λ).
        (the common arguments of StateSpacePredictor)
    """

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        alpha: float | None = None,
        beta: float | None = None,
        tracking_index: float | None = None,
        acceleration_std_mps2: float = DEFAULT_ACCELERATION_STD_MPS2,
    ):
        gains = {"alpha": alpha, "beta": beta}
        return [
            alpha_beta_component(
                period_s,
                acceleration_std_mps2,
                measurement_std_m,
                gains=gains,
                index=tracking_index,
            )
        ]


class AlphaBetaGammaPredictor(StateSpacePredictor):
    r"""The α-β-γ filter (steady-state CA Kalman filter), predicting d samples ahead.

    With the CA model's F and ν = z(k) − [F x̂(k−1)]_0, the update is
    x̂(k) = F x̂(k−1) + [α, β/T, γ/(2T²)]ᵀ ν, and
    x̂_t(k) = x̂(k) + dT v̂(k) + (dT)² â(k)/2, ẋ̂_t(k) = v̂(k) + dT â(k). Exact on a
    parabola after the start transient.

    Gains, in order of precedence: ``alpha``, ``beta``, ``gamma`` given directly (the
    error dynamics (I − K H) F must be stable); a ``tracking_index`` λ; by default
    λ = σ_Δa T²/σ_z, which makes it the steady state of :class:`KalmanCAPredictor`
    with the same noise. The variance output is the Joseph-form covariance under the
    CA model (σ_Δa, σ_z).

    Ports: the TargetPredictor interface.

    Args:
        alpha, beta, gamma: the gains, all three or none.
        tracking_index: λ > 0, instead of the gains.
        acceleration_increment_std_mps2: σ_Δa (m/s² per period) of the CA model.
        (the common arguments of StateSpacePredictor)
    """

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        alpha: float | None = None,
        beta: float | None = None,
        gamma: float | None = None,
        tracking_index: float | None = None,
        acceleration_increment_std_mps2: float = DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
    ):
        gains = {"alpha": alpha, "beta": beta, "gamma": gamma}
        return [
            alpha_beta_gamma_component(
                period_s,
                acceleration_increment_std_mps2,
                measurement_std_m,
                gains=gains,
                index=tracking_index,
            )
        ]


def alpha_beta_component(
    period_s: float,
    acceleration_std_mps2: float,
    measurement_std_m: float,
    *,
    gains: dict | None = None,
    index: float | None = None,
) -> FilterComponent:
    """The α-β filter on the CV model; gains as :class:`AlphaBetaPredictor` resolves them."""
    model = constant_velocity_model(period_s=period_s, acceleration_std_mps2=acceleration_std_mps2)
    alpha, beta = _resolve_gains(
        gains or {},
        index,
        alpha_beta_from_tracking_index,
        lambda: tracking_index(
            period_s=period_s,
            process_std_mps2=acceleration_std_mps2,
            measurement_std_m=measurement_std_m,
        ),
    )
    return FilterComponent(model, alpha_beta_gain(period_s=period_s, alpha=alpha, beta=beta))


def alpha_beta_gamma_component(
    period_s: float,
    acceleration_increment_std_mps2: float,
    measurement_std_m: float,
    *,
    gains: dict | None = None,
    index: float | None = None,
) -> FilterComponent:
    """The α-β-γ filter on the CA model; gains as :class:`AlphaBetaGammaPredictor` resolves them."""
    model = constant_acceleration_model(
        period_s=period_s, acceleration_increment_std_mps2=acceleration_increment_std_mps2
    )
    alpha, beta, gamma = _resolve_gains(
        gains or {},
        index,
        alpha_beta_gamma_from_tracking_index,
        lambda: tracking_index(
            period_s=period_s,
            process_std_mps2=acceleration_increment_std_mps2,
            measurement_std_m=measurement_std_m,
        ),
    )
    gain = alpha_beta_gamma_gain(period_s=period_s, alpha=alpha, beta=beta, gamma=gamma)
    return FilterComponent(model, gain)


def _resolve_gains(
    gains: dict, index: float | None, from_index: Callable, default_index: Callable
) -> tuple:
    given = {name: value for name, value in gains.items() if value is not None}
    if given:
        missing = [name for name in gains if name not in given]
        if missing:
            raise ValueError(
                f"{missing[0]} must be given with {', '.join(given)} (all gains or none), got None"
            )
        if index is not None:
            raise ValueError(f"tracking_index must be None when the gains are given, got {index!r}")
        return tuple(given[name] for name in gains)
    return from_index(default_index() if index is None else index)
