"""Motion models: F and Q against the textbook formulas and an independent quadrature."""

import decimal
import math

import numpy as np
import pytest
import scipy.integrate

from vs_drake.estimation.motion_models import (
    MotionModel,
    constant_acceleration_model,
    constant_velocity_model,
    propagation,
    singer_jerk_model,
)

T = 0.04


def test_constant_velocity_is_the_dwna_model():
    model = constant_velocity_model(period_s=T, acceleration_std_mps2=3.0)
    np.testing.assert_array_equal(model.transition, [[1, T], [0, 1]])
    # Bar-Shalom et al. (2001) Eq. 6.3.2-4: Q = σ² [[T⁴/4, T³/2], [T³/2, T²]].
    expected = 9.0 * np.array([[T**4 / 4, T**3 / 2], [T**3 / 2, T**2]])
    np.testing.assert_allclose(model.process_noise, expected, rtol=1e-14)
    assert model.order == 2 and model.period_s == T


def test_constant_acceleration_is_the_dwpa_model():
    model = constant_acceleration_model(period_s=T, acceleration_increment_std_mps2=0.5)
    np.testing.assert_array_equal(model.transition, [[1, T, T**2 / 2], [0, 1, T], [0, 0, 1]])
    # Eq. 6.3.3-4: Q = σ² [[T⁴/4, T³/2, T²/2], [T³/2, T², T], [T²/2, T, 1]].
    expected = 0.25 * np.array(
        [[T**4 / 4, T**3 / 2, T**2 / 2], [T**3 / 2, T**2, T], [T**2 / 2, T, 1]]
    )
    np.testing.assert_allclose(model.process_noise, expected, rtol=1e-14)


def _jerk_column(alpha, tau):
    """[p₁, q₁, r₁, s₁](τ): the closed form of FKF-NOTES §1 (Mehrotra–Mahapatra).

    Evaluated with 40 decimal digits: p₁ cancels (αT)³ out of terms of order 1.
    """
    with decimal.localcontext() as context:
        context.prec = 40
        a, t = decimal.Decimal(alpha), decimal.Decimal(tau)
        e = (-a * t).exp()
        column = [
            (2 - 2 * a * t + a**2 * t**2 - 2 * e) / (2 * a**3),
            (e - 1 + a * t) / a**2,
            (1 - e) / a,
            e,
        ]
    return np.array([float(v) for v in column])


@pytest.mark.parametrize("tau_j", [0.05, 0.5, 20.0])
def test_singer_jerk_transition_is_the_closed_form(tau_j):
    model = singer_jerk_model(period_s=T, jerk_std_mps3=2.0, jerk_correlation_time_s=tau_j)
    alpha = 1 / tau_j
    expected = np.array(
        [[1, T, T**2 / 2, 0], [0, 1, T, 0], [0, 0, 1, 0], [0, 0, 0, 0]], dtype=float
    )
    expected[:, 3] = _jerk_column(alpha, T)
    np.testing.assert_allclose(model.transition, expected, rtol=1e-12, atol=1e-18)


@pytest.mark.parametrize("tau_j", [0.05, 0.5, 20.0])
def test_singer_jerk_noise_is_the_integral_of_the_jerk_column(tau_j):
    sigma = 2.0
    model = singer_jerk_model(period_s=T, jerk_std_mps3=sigma, jerk_correlation_time_s=tau_j)
    alpha = 1 / tau_j
    # Q = 2ασ_j² ∫₀ᵀ φ(τ) φ(τ)ᵀ dτ (FKF-NOTES §1), by adaptive quadrature.
    integral, _ = scipy.integrate.quad_vec(
        lambda tau: np.outer(_jerk_column(alpha, tau), _jerk_column(alpha, tau)),
        0.0,
        T,
        epsabs=0,
        epsrel=1e-12,
    )
    np.testing.assert_allclose(model.process_noise, 2 * alpha * sigma**2 * integral, rtol=1e-7)
    np.testing.assert_array_equal(model.process_noise, model.process_noise.T)
    assert np.all(np.linalg.eigvalsh(model.process_noise) > -1e-30)


def test_propagation_is_the_model_over_d_periods():
    model = constant_velocity_model(period_s=T, acceleration_std_mps2=2.0)
    d = 5
    power, noise = propagation(model, d)
    np.testing.assert_allclose(power, [[1, d * T], [0, 1]], rtol=1e-14)
    expected = sum(
        np.linalg.matrix_power(model.transition, i)
        @ model.process_noise
        @ np.linalg.matrix_power(model.transition, i).T
        for i in range(d)
    )
    np.testing.assert_allclose(noise, expected, rtol=1e-13)
    power, noise = propagation(model, 0)
    np.testing.assert_array_equal(power, np.eye(2))
    np.testing.assert_array_equal(noise, np.zeros((2, 2)))


def test_jerk_propagation_is_the_model_at_d_periods():
    d = 14
    one = singer_jerk_model(period_s=T, jerk_std_mps3=1.0, jerk_correlation_time_s=0.5)
    long = singer_jerk_model(period_s=d * T, jerk_std_mps3=1.0, jerk_correlation_time_s=0.5)
    power, noise = propagation(one, d)
    np.testing.assert_allclose(power, long.transition, rtol=1e-10, atol=1e-15)
    # d steps of white noise integrate to the noise of one long step.
    np.testing.assert_allclose(noise, long.process_noise, rtol=1e-8, atol=1e-20)


@pytest.mark.parametrize(
    "call,message",
    [
        (
            lambda: constant_velocity_model(period_s=0.0, acceleration_std_mps2=1.0),
            "period_s must be > 0",
        ),
        (
            lambda: constant_velocity_model(period_s=T, acceleration_std_mps2=-1.0),
            "acceleration_std_mps2 must be > 0, got -1.0",
        ),
        (
            lambda: constant_acceleration_model(
                period_s=T, acceleration_increment_std_mps2=math.nan
            ),
            "acceleration_increment_std_mps2 must be a finite number, got nan",
        ),
        (
            lambda: singer_jerk_model(period_s=T, jerk_std_mps3=0, jerk_correlation_time_s=1),
            "jerk_std_mps3 must be > 0, got 0",
        ),
        (
            lambda: singer_jerk_model(period_s=T, jerk_std_mps3=1, jerk_correlation_time_s=0),
            "jerk_correlation_time_s must be > 0, got 0",
        ),
        (
            lambda: singer_jerk_model(period_s=T, jerk_std_mps3=1, jerk_correlation_time_s=1e-300),
            "jerk_correlation_time_s gives a non-finite model",
        ),
        (
            lambda: propagation(constant_velocity_model(period_s=T, acceleration_std_mps2=1), -1),
            "steps must be an integer >= 0, got -1",
        ),
        (
            lambda: propagation(constant_velocity_model(period_s=T, acceleration_std_mps2=1), 2.0),
            "steps must be an integer >= 0, got 2.0",
        ),
        (
            lambda: propagation(
                MotionModel("unstable", T, np.array([[2.0]]), np.array([[1.0]])), 2000
            ),
            "steps gives a non-finite F",
        ),
    ],
)
def test_bad_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()
