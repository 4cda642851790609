"""Kalman-filter predictors: constant velocity, constant acceleration, Singer jerk."""

from __future__ import annotations

from vs_drake.estimation.filter_bank import FilterComponent
from vs_drake.estimation.motion_models import (
    constant_acceleration_model,
    constant_velocity_model,
    singer_jerk_model,
)
from vs_drake.systems.state_space_predictor import StateSpacePredictor

__all__ = [
    "KalmanCVPredictor",
    "KalmanCAPredictor",
    "KalmanJerkPredictor",
    "kalman_cv_component",
    "kalman_ca_component",
    "kalman_jerk_component",
    "DEFAULT_ACCELERATION_STD_MPS2",
    "DEFAULT_ACCELERATION_INCREMENT_STD_MPS2",
    "DEFAULT_JERK_STD_MPS3",
    "DEFAULT_JERK_CORRELATION_TIME_S",
]

# Process noise of the models (not from Ref. [20], whose values are not available):
# a CV model sees the target's acceleration as noise (Fig. 6d sine: up to 4.9 m/s²,
# turntable 1.1 m/s²); a CA model sees the jerk over a period (turntable:
# 2.8 m/s³ × 0.04 s = 0.11 m/s² per period); the jerk model's σ_j is the jerk's
# magnitude and τ_j ~ 1/ω of the turntable's ω = 2.5 rad/s.
DEFAULT_ACCELERATION_STD_MPS2 = 1.0
DEFAULT_ACCELERATION_INCREMENT_STD_MPS2 = 0.2
DEFAULT_JERK_STD_MPS3 = 5.0
DEFAULT_JERK_CORRELATION_TIME_S = 0.5


class KalmanCVPredictor(StateSpacePredictor):
    r"""Kalman filter on the constant-velocity model (DWNA), d-step prediction by F^d.

    x = [p, v], F = [[1, T], [0, 1]], Q = σ_a² Γ Γᵀ with Γ = [T²/2, T]
    (:func:`~vs_drake.estimation.motion_models.constant_velocity_model`); the recursion
    and timing are :class:`~vs_drake.systems.state_space_predictor.StateSpacePredictor`'s,
    the ports the :class:`~vs_drake.systems.predictor_interface.TargetPredictor`
    interface. Exact on a ramp once the start transient has decayed; its steady state
    is the α-β filter of tracking index σ_a T²/σ_z.

    Args:
        acceleration_std_mps2: σ_a (m/s²) > 0.
        (the common arguments of StateSpacePredictor)
    """

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        acceleration_std_mps2: float = DEFAULT_ACCELERATION_STD_MPS2,
    ):
        return [kalman_cv_component(period_s, acceleration_std_mps2)]


class KalmanCAPredictor(StateSpacePredictor):
    r"""Kalman filter on the constant-acceleration model (DWPA), d-step prediction by F^d.

    x = [p, v, a], F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], Q = σ_Δa² Γ Γᵀ with
    Γ = [T²/2, T, 1] (:func:`~vs_drake.estimation.motion_models.constant_acceleration_model`).
    Exact on a parabola once the start transient has decayed; its steady state is the
    α-β-γ filter of tracking index σ_Δa T²/σ_z. Ports: the TargetPredictor interface.

    Args:
        acceleration_increment_std_mps2: σ_Δa (m/s² per period) > 0.
        (the common arguments of StateSpacePredictor)
    """

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        acceleration_increment_std_mps2: float = DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
    ):
        return [kalman_ca_component(period_s, acceleration_increment_std_mps2)]


class KalmanJerkPredictor(StateSpacePredictor):
    r"""Kalman filter on the Singer-type jerk model (Mehrotra and Mahapatra 1997).

    x = [p, v, a, j] with dj/dt = −j/τ_j + w, E[j²] = σ_j²; F = exp(A T) and Q by Van
    Loan's method (:func:`~vs_drake.estimation.motion_models.singer_jerk_model`),
    d-step prediction by F^d = exp(A d T). It is the jerk model FKF-NOTES §0 says
    Ref. [20] uses, and the "Jerk" filter of the fuzzy predictor. A parabola (j = 0)
    is a noise-free trajectory of the model, so it is exact there after the start
    transient; as τ_j → 0 it tends to the CA filter, as τ_j → ∞ to constant jerk.
    Ports: the TargetPredictor interface.

    Args:
        jerk_std_mps3: σ_j (m/s³) > 0, the jerk's stationary std.
        jerk_correlation_time_s: τ_j = 1/α (s) > 0.
        (the common arguments of StateSpacePredictor)
    """

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        jerk_std_mps3: float = DEFAULT_JERK_STD_MPS3,
        jerk_correlation_time_s: float = DEFAULT_JERK_CORRELATION_TIME_S,
    ):
        return [kalman_jerk_component(period_s, jerk_std_mps3, jerk_correlation_time_s)]


def kalman_cv_component(period_s: float, acceleration_std_mps2: float) -> FilterComponent:
    """The time-varying Kalman filter on the CV model."""
    return FilterComponent(
        constant_velocity_model(period_s=period_s, acceleration_std_mps2=acceleration_std_mps2)
    )


def kalman_ca_component(period_s: float, acceleration_increment_std_mps2: float) -> FilterComponent:
    """The time-varying Kalman filter on the CA model."""
    return FilterComponent(
        constant_acceleration_model(
            period_s=period_s, acceleration_increment_std_mps2=acceleration_increment_std_mps2
        )
    )


def kalman_jerk_component(
    period_s: float, jerk_std_mps3: float, jerk_correlation_time_s: float
) -> FilterComponent:
    """The time-varying Kalman filter on the Singer-jerk model."""
    return FilterComponent(
        singer_jerk_model(
            period_s=period_s,
            jerk_std_mps3=jerk_std_mps3,
            jerk_correlation_time_s=jerk_correlation_time_s,
        )
    )
