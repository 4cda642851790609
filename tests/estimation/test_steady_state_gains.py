"""α-β(-γ) gains: the tracking-index formulas are the steady-state Kalman gains (Riccati)."""

import math

import numpy as np
import pytest
import scipy.linalg

from vs_drake.estimation.steady_state_gains import (
    alpha_beta_from_tracking_index,
    alpha_beta_gain,
    alpha_beta_gamma_from_tracking_index,
    alpha_beta_gamma_gain,
    error_spectral_radius,
    tracking_index,
)

T = 0.04
SIGMA_Z = 1e-3


def _steady_state_kalman_gain(transition, gamma, sigma):
    """K = P̄Hᵀ/(HP̄Hᵀ + R), P̄ the a-priori covariance of the DARE (scipy)."""
    n = transition.shape[0]
    h = np.zeros((1, n))
    h[0, 0] = 1.0
    noise = sigma**2 * np.outer(gamma, gamma)
    prior = scipy.linalg.solve_discrete_are(transition.T, h.T, noise, np.array([[SIGMA_Z**2]]))
    return (prior @ h.T / (h @ prior @ h.T + SIGMA_Z**2)).ravel()


@pytest.mark.parametrize("sigma", [0.05, 1.0, 20.0])
def test_alpha_beta_is_the_steady_state_cv_kalman_filter(sigma):
    index = tracking_index(period_s=T, process_std_mps2=sigma, measurement_std_m=SIGMA_Z)
    assert index == pytest.approx(sigma * T**2 / SIGMA_Z, rel=1e-15)
    alpha, beta = alpha_beta_from_tracking_index(index)
    kalman = _steady_state_kalman_gain(np.array([[1, T], [0, 1]]), np.array([T**2 / 2, T]), sigma)
    np.testing.assert_allclose([alpha, beta / T], kalman, rtol=1e-8)
    # Kalata's relations (FKF-NOTES §2).
    assert beta == pytest.approx(2 * (2 - alpha) - 4 * math.sqrt(1 - alpha), rel=1e-9, abs=1e-12)
    assert index**2 == pytest.approx(beta**2 / (1 - alpha), rel=1e-9)


@pytest.mark.parametrize("sigma", [0.01, 0.2, 5.0])
def test_alpha_beta_gamma_is_the_steady_state_ca_kalman_filter(sigma):
    index = tracking_index(period_s=T, process_std_mps2=sigma, measurement_std_m=SIGMA_Z)
    alpha, beta, gamma = alpha_beta_gamma_from_tracking_index(index)
    transition = np.array([[1, T, T**2 / 2], [0, 1, T], [0, 0, 1]])
    kalman = _steady_state_kalman_gain(transition, np.array([T**2 / 2, T, 1.0]), sigma)
    np.testing.assert_allclose([alpha, beta / T, gamma / (2 * T**2)], kalman, rtol=1e-7)


def test_the_cubic_has_one_root_in_the_unit_interval():
    for index in np.logspace(-4, 4, 400):
        roots = np.roots([1.0, index / 2 - 3, index / 2 + 3, -1.0])
        inside = [r for r in roots if abs(r.imag) < 1e-9 and 0 < r.real < 1]
        assert len(inside) == 1, index
        alpha, beta, gamma = alpha_beta_gamma_from_tracking_index(float(index))
        assert 0 < alpha < 1 and beta > 0 and gamma > 0


def test_jury_region_is_the_spectral_radius_test():
    transition = np.array([[1, T], [0, 1]])
    rng = np.random.default_rng(5)
    for alpha, beta in rng.uniform([-0.5, -0.5], [2.5, 4.5], size=(2000, 2)):
        jury = 0 < alpha < 2 and 0 < beta < 4 - 2 * alpha
        radius = error_spectral_radius(transition, np.array([alpha, beta / T]))
        if abs(radius - 1) > 1e-6:  # away from the boundary, where rounding decides
            assert jury == (radius < 1), (alpha, beta, radius)


def test_gain_vectors():
    np.testing.assert_allclose(
        alpha_beta_gain(period_s=T, alpha=0.5, beta=0.2), [0.5, 0.2 / T], rtol=1e-15
    )
    np.testing.assert_allclose(
        alpha_beta_gamma_gain(period_s=T, alpha=0.5, beta=0.2, gamma=0.02),
        [0.5, 0.2 / T, 0.02 / (2 * T**2)],
        rtol=1e-15,
    )


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda: alpha_beta_from_tracking_index(0.0), "tracking_index must be > 0, got 0.0"),
        (lambda: alpha_beta_gamma_from_tracking_index(-1), "tracking_index must be > 0"),
        (lambda: alpha_beta_gain(period_s=T, alpha=2.0, beta=0.1), r"alpha must be in \(0, 2\)"),
        (lambda: alpha_beta_gain(period_s=T, alpha=0.0, beta=0.1), r"alpha must be in \(0, 2\)"),
        (
            lambda: alpha_beta_gain(period_s=T, alpha=1.5, beta=1.0),
            r"beta must be in \(0, 4 - 2\*alpha\) = \(0, 1\)",
        ),
        (lambda: alpha_beta_gain(period_s=T, alpha=0.5, beta=0.0), "beta must be in"),
        (lambda: alpha_beta_gain(period_s=T, alpha=True, beta=0.1), "alpha must be a finite"),
        (lambda: alpha_beta_gain(period_s=T, alpha=0.5, beta=math.inf), "beta must be a finite"),
        (
            lambda: alpha_beta_gamma_gain(period_s=T, alpha=0.5, beta=0.2, gamma=5.0),
            "gamma must make the α-β-γ filter stable with alpha=0.5, beta=0.2",
        ),
        (
            lambda: alpha_beta_gamma_gain(period_s=T, alpha=0.5, beta=0.2, gamma=-0.01),
            "gamma must make the α-β-γ filter stable",
        ),
        (lambda: tracking_index(period_s=T, process_std_mps2=1, measurement_std_m=0), "> 0"),
    ],
)
def test_bad_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()
