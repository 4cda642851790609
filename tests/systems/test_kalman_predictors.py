"""Kalman CV, CA and Singer-jerk predictors: one step by hand, d-step propagation, exactness."""

import numpy as np
import pytest
from predictor_stepping import PERIOD, step_through

from vs_drake.estimation.motion_models import (
    constant_acceleration_model,
    constant_velocity_model,
    singer_jerk_model,
)
from vs_drake.estimation.steady_state_gains import alpha_beta_from_tracking_index
from vs_drake.systems.alpha_beta_predictors import AlphaBetaPredictor
from vs_drake.systems.kalman_predictors import (
    KalmanCAPredictor,
    KalmanCVPredictor,
    KalmanJerkPredictor,
)

SIGMA_Z = 2e-3
# predictor, its motion model, the model's parameters (the same keyword names in both)
CASES = {
    "cv": (KalmanCVPredictor, constant_velocity_model, {"acceleration_std_mps2": 1.5}),
    "ca": (
        KalmanCAPredictor,
        constant_acceleration_model,
        {"acceleration_increment_std_mps2": 0.3},
    ),
    "jerk": (
        KalmanJerkPredictor,
        singer_jerk_model,
        {"jerk_std_mps3": 4.0, "jerk_correlation_time_s": 0.3},
    ),
}


def _case(case):
    """(make(d, **options) -> predictor, its model)."""
    predictor_type, model, parameters = CASES[case]

    def make(d, **options):
        return predictor_type(
            period_s=PERIOD, delay_steps=d, measurement_std_m=SIGMA_Z, **parameters, **options
        )

    return make, model(period_s=PERIOD, **parameters)


def _hand_kalman_step(model, x, P, z):
    F, Q = model.transition, model.process_noise
    x_bar, P_bar = F @ x, F @ P @ F.T + Q
    K = P_bar[:, 0] / (P_bar[0, 0] + SIGMA_Z**2)
    x_new = x_bar + K * (z - x_bar[0])
    A = np.eye(len(x)) - np.outer(K, np.eye(len(x))[0])
    return x_new, A @ P_bar @ A.T + SIGMA_Z**2 * np.outer(K, K)


def _hand_propagation(model, x, P, d):
    for _ in range(d):
        x = model.transition @ x
        P = model.transition @ P @ model.transition.T + model.process_noise
    return x, P


@pytest.mark.parametrize("case", CASES)
def test_structure(case):
    make, model = _case(case)
    predictor = make(2, size=2)
    context = predictor.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 2  # status, posterior [x̂, P]
    n = model.order
    assert context.get_discrete_state(1).size() == 2 * (n + n * n)
    assert predictor.bank.num_components == 1 and predictor.bank.order == n


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("d", [0, 3])
def test_one_step_is_the_kalman_update_then_d_steps_of_the_model(case, d):
    make, model = _case(case)
    predictor = make(d)
    n = model.order
    rng = np.random.default_rng(11)
    x = rng.standard_normal(n)
    root = rng.standard_normal((n, n)) * 0.1
    P = root @ root.T + 1e-4 * np.eye(n)
    context = predictor.CreateDefaultContext()
    context.SetDiscreteState(0, [1.0, 0.0])
    context.SetDiscreteState(1, np.concatenate([x, P.ravel()]))
    predictor.GetInputPort("delayed_target_position").FixValue(context, [0.37])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])

    x_post, P_post = _hand_kalman_step(model, x, P, 0.37)
    x_ahead, P_ahead = _hand_propagation(model, x_post, P_post, d)
    output = {
        name: predictor.GetOutputPort(name).Eval(context)[0]
        for name in (
            "predicted_target_position",
            "predicted_target_velocity",
            "prediction_variance",
        )
    }
    assert output["predicted_target_position"] == pytest.approx(x_ahead[0], rel=1e-12, abs=1e-14)
    assert output["predicted_target_velocity"] == pytest.approx(x_ahead[1], rel=1e-12, abs=1e-14)
    assert output["prediction_variance"] == pytest.approx(P_ahead[0, 0], rel=1e-10)
    stored = predictor.EvalUniquePeriodicDiscreteUpdate(context).get_vector(1).get_value()
    np.testing.assert_allclose(stored[:n], x_post, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(stored[n:].reshape(n, n), P_post, rtol=1e-9, atol=1e-16)


@pytest.mark.parametrize("case", CASES)
def test_coasting_is_the_model_without_a_measurement(case):
    make, model = _case(case)
    predictor = make(2)
    rng = np.random.default_rng(12)
    n = model.order
    x, P = rng.standard_normal(n), np.eye(n) * 1e-3
    context = predictor.CreateDefaultContext()
    context.SetDiscreteState(0, [1.0, 3.0])
    context.SetDiscreteState(1, np.concatenate([x, P.ravel()]))
    predictor.GetInputPort("delayed_target_position").FixValue(context, [123.0])  # ignored
    predictor.GetInputPort("measurement_valid").FixValue(context, [0.0])
    x_ahead, P_ahead = _hand_propagation(model, x, P, 3)  # one coasting step, then d = 2
    position = predictor.GetOutputPort("predicted_target_position").Eval(context)[0]
    assert position == pytest.approx(x_ahead[0], rel=1e-12)
    variance = predictor.GetOutputPort("prediction_variance").Eval(context)[0]
    assert variance == pytest.approx(P_ahead[0, 0], rel=1e-10)
    update = predictor.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_array_equal(update.get_vector(0).get_value(), [1.0, 4.0])


def _delayed(signal, d, k):
    return signal((k - d) * PERIOD)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("d", [0, 2, 14])
def test_exact_on_a_ramp_after_the_transient(case, d):
    make, _ = _case(case)
    k = np.arange(250)  # 10 s
    ramp = lambda t: 0.2 - 0.8 * t  # noqa: E731
    logs, _ = step_through(make(d), _delayed(ramp, d, k))
    error = logs["predicted_target_position"][:, 0] - ramp(k * PERIOD)
    assert logs["predicted_target_velocity"][0, 0] == 0.0  # a start transient: at rest at k = 0
    np.testing.assert_allclose(error[-50:], 0.0, atol=1e-9)
    np.testing.assert_allclose(logs["predicted_target_velocity"][-50:, 0], -0.8, atol=1e-8)


@pytest.mark.parametrize("case", ["ca", "jerk"])
@pytest.mark.parametrize("d", [0, 2, 14])
def test_exact_on_a_parabola_after_the_transient(case, d):
    make, _ = _case(case)
    k = np.arange(300)
    parabola = lambda t: 1.0 + 0.5 * t - 0.9 * t**2  # noqa: E731
    logs, _ = step_through(make(d), _delayed(parabola, d, k))
    error = logs["predicted_target_position"][:, 0] - parabola(k * PERIOD)
    np.testing.assert_allclose(error[-50:], 0.0, atol=1e-9)


def test_constant_velocity_filter_is_not_exact_on_a_parabola():
    make, _ = _case("cv")
    k = np.arange(300)
    logs, _ = step_through(make(2), 0.9 * ((k - 2) * PERIOD) ** 2)
    error = logs["predicted_target_position"][:, 0] - 0.9 * (k * PERIOD) ** 2
    assert np.min(np.abs(error[-50:])) > 1e-3


def test_cv_kalman_filter_converges_to_the_alpha_beta_filter_of_its_tracking_index():
    rng = np.random.default_rng(13)
    z = np.cumsum(rng.standard_normal(600)) * 0.01
    kalman, _ = step_through(_case("cv")[0](3), z)
    index = 1.5 * PERIOD**2 / SIGMA_Z
    alpha, beta = alpha_beta_from_tracking_index(index)
    alpha_beta = AlphaBetaPredictor(
        period_s=PERIOD,
        delay_steps=3,
        alpha=alpha,
        beta=beta,
        measurement_std_m=SIGMA_Z,
        acceleration_std_mps2=1.5,
    )
    fixed, _ = step_through(alpha_beta, z)
    for port in kalman:
        np.testing.assert_allclose(kalman[port][-100:], fixed[port][-100:], rtol=1e-8, atol=1e-10)


@pytest.mark.parametrize(
    "predictor_type,option,value,message",
    [
        (KalmanCVPredictor, "acceleration_std_mps2", 0, "acceleration_std_mps2 must be > 0, got 0"),
        (KalmanCAPredictor, "acceleration_increment_std_mps2", -1, "must be > 0, got -1"),
        (KalmanJerkPredictor, "jerk_std_mps3", np.inf, "jerk_std_mps3 must be a finite number"),
        (KalmanJerkPredictor, "jerk_correlation_time_s", 0, "jerk_correlation_time_s must be > 0"),
        (KalmanCVPredictor, "initial_velocity_std_mps", 0, "initial_velocity_std_mps must be > 0"),
        (KalmanCAPredictor, "initial_acceleration_std_mps2", -2, "must be > 0, got -2"),
        (KalmanJerkPredictor, "initial_jerk_std_mps3", 0, "initial_jerk_std_mps3 must be > 0"),
    ],
)
def test_bad_arguments(predictor_type, option, value, message):
    with pytest.raises(ValueError, match=message):
        predictor_type(period_s=PERIOD, delay_steps=1, **{option: value})


def test_an_option_of_another_model_is_a_type_error():
    with pytest.raises(TypeError, match="jerk_std_mps3"):
        KalmanCVPredictor(period_s=PERIOD, delay_steps=1, jerk_std_mps3=1.0)
