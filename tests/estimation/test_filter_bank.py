"""FilterBank: one step against the Kalman equations written out, padding, fixed gains."""

import numpy as np
import pytest
import scipy.linalg

from vs_drake.estimation.filter_bank import FilterBank, FilterComponent
from vs_drake.estimation.motion_models import (
    constant_acceleration_model,
    constant_velocity_model,
    singer_jerk_model,
)

T = 0.04
R = 1e-3**2
CV = constant_velocity_model(period_s=T, acceleration_std_mps2=1.5)
CA = constant_acceleration_model(period_s=T, acceleration_increment_std_mps2=0.3)
JERK = singer_jerk_model(period_s=T, jerk_std_mps3=4.0, jerk_correlation_time_s=0.3)
FIXED_CV_GAIN = np.array([0.6, 0.25 / T])


def _bank(components, d=3, size=2):
    return FilterBank(
        components,
        measurement_std_m=1e-3,
        initial_rate_stds=(2.0, 5.0, 10.0),
        delay_steps=d,
        size=size,
    )


def _random_posterior(rng, order):
    x = rng.standard_normal(order)
    a = rng.standard_normal((order, order))
    return x, a @ a.T + np.eye(order)


def _hand_step(model, gain, x, P, z):
    """One Kalman / fixed-gain step, as in any textbook (Joseph form)."""
    F, Q = model.transition, model.process_noise
    h = np.zeros((1, model.order))
    h[0, 0] = 1.0
    x_bar, P_bar = F @ x, F @ P @ F.T + Q
    S = (h @ P_bar @ h.T)[0, 0] + R
    K = (P_bar @ h.T).ravel() / S if gain is None else gain
    x_new = x_bar + K * (z - x_bar[0])
    A = np.eye(model.order) - np.outer(K, h)
    return x_new, A @ P_bar @ A.T + R * np.outer(K, K)


def test_one_step_of_a_mixed_bank_is_the_textbook_filter():
    components = [FilterComponent(CV), FilterComponent(JERK), FilterComponent(CV, FIXED_CV_GAIN)]
    bank = _bank(components)
    rng = np.random.default_rng(1)
    estimate, covariance = np.zeros(bank.state_shape), np.zeros(bank.covariance_shape)
    expected = {}
    z = np.array([0.7, -1.2])
    for c, component in enumerate(components):
        for axis in range(2):
            n = component.model.order
            x, P = _random_posterior(rng, n)
            estimate[c, axis, :n], covariance[c, axis, :n, :n] = x, P
            expected[c, axis] = _hand_step(component.model, component.fixed_gain, x, P, z[axis])
    new_estimate, new_covariance = bank.correct(*bank.predict(estimate, covariance), z)
    for (c, axis), (x, P) in expected.items():
        n = components[c].model.order
        np.testing.assert_allclose(new_estimate[c, axis, :n], x, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(new_covariance[c, axis, :n, :n], P, rtol=1e-10, atol=1e-14)
        # The padding stays exactly zero.
        assert not np.any(new_estimate[c, axis, n:])
        assert not np.any(new_covariance[c, axis, n:, :]) and not np.any(
            new_covariance[c, axis, :, n:]
        )


def test_kalman_covariance_is_also_the_short_form():
    bank = _bank([FilterComponent(CA)], size=1)
    rng = np.random.default_rng(2)
    x, P = _random_posterior(rng, 3)
    predicted, P_bar = bank.predict(x[None, None], P[None, None])
    _, corrected = bank.correct(predicted, P_bar, np.array([0.1]))
    P_bar = P_bar[0, 0]
    K = P_bar[:, 0] / (P_bar[0, 0] + R)
    np.testing.assert_allclose(
        corrected[0, 0], P_bar - np.outer(K, P_bar[0]), rtol=1e-9, atol=1e-15
    )


def test_fixed_steady_state_gain_converges_to_the_riccati_covariance():
    sigma = 1.5
    index = sigma * T**2 / 1e-3
    root = np.sqrt(index**2 + 8 * index)
    alpha = -(index**2 + 8 * index - (index + 4) * root) / 8
    beta = (index**2 + 4 * index - index * root) / 4
    bank = _bank([FilterComponent(CV, np.array([alpha, beta / T]))], size=1)
    x, P = bank.start(np.array([0.0]))
    for _ in range(400):
        x, P = bank.correct(*bank.predict(x, P), np.array([0.0]))
    h = np.array([[1.0, 0.0]])
    prior = scipy.linalg.solve_discrete_are(CV.transition.T, h.T, CV.process_noise, np.array([[R]]))
    posterior = prior - prior @ h.T @ h @ prior / (prior[0, 0] + R)
    np.testing.assert_allclose(P[0, 0], posterior, rtol=1e-7)


def test_start_is_the_diffuse_position_prior():
    bank = _bank([FilterComponent(CV), FilterComponent(JERK)], size=2)
    x, P = bank.start(np.array([1.5, -2.0]))
    np.testing.assert_array_equal(x[:, :, 0], [[1.5, -2.0], [1.5, -2.0]])
    assert not np.any(x[:, :, 1:])
    np.testing.assert_array_equal(P[0, 1], np.diag([R, 4.0, 0.0, 0.0]))
    np.testing.assert_array_equal(P[1, 0], np.diag([R, 4.0, 25.0, 100.0]))


def test_prediction_ahead_is_the_model_propagated_d_steps():
    d = 4
    bank = _bank([FilterComponent(CA), FilterComponent(CV)], d=d, size=1)
    rng = np.random.default_rng(3)
    estimate, covariance = np.zeros(bank.state_shape), np.zeros(bank.covariance_shape)
    x_ca, P_ca = _random_posterior(rng, 3)
    x_cv, P_cv = _random_posterior(rng, 2)
    estimate[0, 0], covariance[0, 0] = x_ca, P_ca
    estimate[1, 0, :2], covariance[1, 0, :2, :2] = x_cv, P_cv
    prediction = bank.predict_ahead(estimate, covariance)
    h = d * T
    # CA: p + hv + h²a/2, v + ha; CV: p + hv, v.
    assert prediction.position[0, 0] == pytest.approx(x_ca[0] + h * x_ca[1] + h * h * x_ca[2] / 2)
    assert prediction.velocity[0, 0] == pytest.approx(x_ca[1] + h * x_ca[2])
    assert prediction.position[1, 0] == pytest.approx(x_cv[0] + h * x_cv[1])
    assert prediction.velocity[1, 0] == pytest.approx(x_cv[1])
    # Variance: propagate (x, P) d times by hand, read P[0, 0].
    P = P_cv
    for _ in range(d):
        P = CV.transition @ P @ CV.transition.T + CV.process_noise
    assert prediction.variance[1, 0] == pytest.approx(P[0, 0], rel=1e-12)


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda: _bank([]), "components must be a non-empty list"),
        (
            lambda: _bank(
                [
                    FilterComponent(CV),
                    FilterComponent(
                        constant_velocity_model(period_s=0.02, acceleration_std_mps2=1)
                    ),
                ]
            ),
            "components must share one period",
        ),
        (
            lambda: _bank([FilterComponent(CA, np.array([0.5, 0.1]))]),
            "fixed_gain must have 3 values",
        ),
        (lambda: _bank([FilterComponent(CV)], d=-1), "delay_steps must be an integer >= 0"),
        (lambda: _bank([FilterComponent(CV)], size=0), "size must be an integer >= 1"),
        (
            lambda: FilterBank(
                [FilterComponent(JERK)],
                measurement_std_m=1e-3,
                initial_rate_stds=(1.0,),
                delay_steps=1,
            ),
            "initial_rate_stds must have 3 values",
        ),
        (
            lambda: FilterBank(
                [FilterComponent(CV)],
                measurement_std_m=0.0,
                initial_rate_stds=(1.0,),
                delay_steps=1,
            ),
            "measurement_std_m must be > 0",
        ),
    ],
)
def test_bad_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()
