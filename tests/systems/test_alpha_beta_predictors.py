"""α-β and α-β-γ predictors: the recursion by hand, the known steady-state lags, exactness."""

import cmath
import math

import numpy as np
import pytest
from predictor_stepping import PERIOD, step_through

from vs_drake.estimation.steady_state_gains import (
    alpha_beta_from_tracking_index,
    alpha_beta_gamma_from_tracking_index,
)
from vs_drake.systems.alpha_beta_predictors import AlphaBetaGammaPredictor, AlphaBetaPredictor

T = PERIOD


def _alpha_beta(d, **options):
    return AlphaBetaPredictor(period_s=T, delay_steps=d, **options)


def _alpha_beta_gamma(d, **options):
    return AlphaBetaGammaPredictor(period_s=T, delay_steps=d, **options)


def _context(predictor, state, z):
    context = predictor.CreateDefaultContext()
    context.SetDiscreteState(0, [1.0, 0.0])
    n = len(state)
    covariance = np.eye(n) * 1e-4
    context.SetDiscreteState(1, np.concatenate([state, covariance.ravel()]))
    predictor.GetInputPort("delayed_target_position").FixValue(context, [z])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    return context


def test_structure():
    for predictor, n in ((_alpha_beta(1, size=2), 2), (_alpha_beta_gamma(1, size=2), 3)):
        context = predictor.CreateDefaultContext()
        assert context.num_discrete_state_groups() == 2
        assert context.get_discrete_state(1).size() == 2 * (n + n * n)


def test_alpha_beta_one_step_by_hand():
    alpha, beta, d = 0.6, 0.3, 4
    predictor = _alpha_beta(d, alpha=alpha, beta=beta)
    x, v, z = 1.0, 0.5, 1.05
    context = _context(predictor, [x, v], z)
    innovation = z - (x + T * v)
    x_new = x + T * v + alpha * innovation
    v_new = v + beta / T * innovation
    position = predictor.GetOutputPort("predicted_target_position").Eval(context)[0]
    assert position == pytest.approx(x_new + d * T * v_new, rel=1e-14)
    velocity = predictor.GetOutputPort("predicted_target_velocity").Eval(context)[0]
    assert velocity == pytest.approx(v_new, rel=1e-14)
    stored = predictor.EvalUniquePeriodicDiscreteUpdate(context).get_vector(1).get_value()
    np.testing.assert_allclose(stored[:2], [x_new, v_new], rtol=1e-14)


def test_alpha_beta_gamma_one_step_by_hand():
    alpha, beta, gamma, d = 0.7, 0.4, 0.05, 3
    predictor = _alpha_beta_gamma(d, alpha=alpha, beta=beta, gamma=gamma)
    x, v, a, z = 1.0, 0.5, -0.3, 1.01
    context = _context(predictor, [x, v, a], z)
    x_bar, v_bar = x + T * v + T * T * a / 2, v + T * a
    innovation = z - x_bar
    x_new = x_bar + alpha * innovation
    v_new = v_bar + beta / T * innovation
    a_new = a + gamma / (2 * T * T) * innovation
    h = d * T
    position = predictor.GetOutputPort("predicted_target_position").Eval(context)[0]
    assert position == pytest.approx(x_new + h * v_new + h * h * a_new / 2, rel=1e-13)
    velocity = predictor.GetOutputPort("predicted_target_velocity").Eval(context)[0]
    assert velocity == pytest.approx(v_new + h * a_new, rel=1e-13)


@pytest.mark.parametrize("d", [0, 2, 5])
def test_alpha_beta_steady_state_lag_on_a_parabola(d):
    """Steady state on x_t = a t²/2: x̂_t − x_t = −a T² [(1−α)/β + d(α/β − 1/2) + d²/2].

    Derivation: with constant biases b_x, b_v of x̂ and v̂ the innovation is ν = aT²/2
    + b_x + T b_v; the updates give b_x = (1 − α) ν and ν = a T²/β, so
    b_v = a T (α/β − 1/2), and x̂ + dT v̂ misses x_t(k) by −b_x − dT b_v − a(dT)²/2.
    """
    alpha, beta, a = 0.5, 0.2, 1.6
    k = np.arange(400)
    logs, _ = step_through(_alpha_beta(d, alpha=alpha, beta=beta), a * ((k - d) * T) ** 2 / 2)
    error = logs["predicted_target_position"][:, 0] - a * (k * T) ** 2 / 2
    lag = -a * T**2 * ((1 - alpha) / beta + d * (alpha / beta - 0.5) + d * d / 2)
    np.testing.assert_allclose(error[-50:], lag, rtol=1e-9)
    # At d = 0 this is the classic (1 − α) a T²/β of the tracking literature.
    assert lag == pytest.approx(-(1 - alpha) * a * T**2 / beta) or d != 0


@pytest.mark.parametrize("d", [0, 2, 14])
def test_alpha_beta_steady_state_lag_on_a_sinusoid(d):
    """x̂_t(k) − x_t(k) = Im(A (H(e^{jωT}) e^{−jωdT} − 1) e^{jωkT}) in steady state.

    H(z) = ((α + dβ) + (β − α − dβ) z⁻¹) / (1 + (α + β − 2) z⁻¹ + (1 − α) z⁻²) is the
    α-β filter from z(k) = x_t(k−d) to x̂_t(k) (derived in AlphaBetaPredictor's docstring).
    """
    alpha, beta = 0.8, 0.45
    amplitude, omega = 0.3, 2 * math.pi / 2.5  # the turntable's ω
    k = np.arange(600)
    z = amplitude * np.sin(omega * (k - d) * T)
    logs, _ = step_through(_alpha_beta(d, alpha=alpha, beta=beta), z)
    q = cmath.exp(-1j * omega * T)  # z⁻¹ on the unit circle
    response = ((alpha + d * beta) + (beta - alpha - d * beta) * q) / (
        1 + (alpha + beta - 2) * q + (1 - alpha) * q * q
    )
    factor = response * cmath.exp(-1j * omega * d * T) - 1
    expected = np.imag(amplitude * factor * np.exp(1j * omega * k * T))
    error = logs["predicted_target_position"][:, 0] - amplitude * np.sin(omega * k * T)
    np.testing.assert_allclose(error[-100:], expected[-100:], rtol=0, atol=1e-10)
    assert abs(factor) * amplitude > 1e-3  # a real lag, not zero


@pytest.mark.parametrize("d", [0, 3, 14])
def test_alpha_beta_gamma_is_exact_on_a_parabola(d):
    k = np.arange(300)
    parabola = lambda t: -0.4 + 1.2 * t + 0.75 * t**2  # noqa: E731
    logs, _ = step_through(_alpha_beta_gamma(d), parabola((k - d) * T))
    error = logs["predicted_target_position"][:, 0] - parabola(k * T)
    np.testing.assert_allclose(error[-50:], 0.0, atol=1e-9)
    np.testing.assert_allclose(
        logs["predicted_target_velocity"][-50:, 0], 1.2 + 1.5 * k[-50:] * T, rtol=1e-9
    )


def test_alpha_beta_is_exact_on_a_ramp():
    k = np.arange(200)
    logs, _ = step_through(_alpha_beta(4), 2.0 * (k - 4) * T)
    np.testing.assert_allclose(
        logs["predicted_target_position"][-50:, 0], 2.0 * k[-50:] * T, atol=1e-10
    )


def _gain(predictor):
    """The fixed gain, read back from one update of a zero state with z = 1 (ν = 1)."""
    context = predictor.CreateDefaultContext()
    n = predictor.bank.order
    context.SetDiscreteState(0, [1.0, 0.0])
    context.SetDiscreteState(1, np.zeros(n + n * n))
    predictor.GetInputPort("delayed_target_position").FixValue(context, [1.0])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    return predictor.EvalUniquePeriodicDiscreteUpdate(context).get_vector(1).get_value()[:n]


def test_gains_from_a_tracking_index_and_by_default_from_the_noise():
    alpha, beta = alpha_beta_from_tracking_index(0.7)
    np.testing.assert_allclose(_gain(_alpha_beta(1, tracking_index=0.7)), [alpha, beta / T])
    default_index = 2.0 * T**2 / 5e-3  # σ_a T²/σ_z
    alpha, beta = alpha_beta_from_tracking_index(default_index)
    np.testing.assert_allclose(
        _gain(_alpha_beta(1, acceleration_std_mps2=2.0, measurement_std_m=5e-3)), [alpha, beta / T]
    )
    alpha, beta, gamma = alpha_beta_gamma_from_tracking_index(0.2)
    np.testing.assert_allclose(
        _gain(_alpha_beta_gamma(1, tracking_index=0.2)), [alpha, beta / T, gamma / (2 * T * T)]
    )
    np.testing.assert_allclose(_gain(_alpha_beta(1, alpha=0.3, beta=0.1)), [0.3, 0.1 / T])


def test_variance_grows_while_coasting():
    valid = np.ones(40)
    valid[30:] = 0
    logs, _ = step_through(_alpha_beta_gamma(2), np.zeros(40), valid)
    assert np.all(np.diff(logs["prediction_variance"][29:, 0]) > 0)


@pytest.mark.parametrize(
    "make,message",
    [
        (lambda: _alpha_beta(1, alpha=0.5), "beta must be given with alpha"),
        (lambda: _alpha_beta(1, beta=0.5), "alpha must be given with beta"),
        (
            lambda: _alpha_beta(1, alpha=0.5, beta=0.2, tracking_index=1.0),
            "tracking_index must be None when the gains are given, got 1.0",
        ),
        (lambda: _alpha_beta(1, alpha=2.5, beta=0.2), r"alpha must be in \(0, 2\)"),
        (lambda: _alpha_beta(1, alpha=1.0, beta=2.5), "beta must be in"),
        (lambda: _alpha_beta(1, tracking_index=-1.0), "tracking_index must be > 0"),
        (lambda: _alpha_beta_gamma(1, alpha=0.5, beta=0.2), "gamma must be given with alpha, beta"),
        (
            lambda: _alpha_beta_gamma(1, alpha=0.5, beta=0.2, gamma=3.0),
            "gamma must make the α-β-γ filter stable",
        ),
        (lambda: _alpha_beta_gamma(1, alpha="x", beta=0.2, gamma=0.1), "alpha must be a finite"),
    ],
)
def test_bad_arguments(make, message):
    with pytest.raises(ValueError, match=message):
        make()
