"""FuzzyPredictor: the five filters run as standalone predictors, mixed by hand."""

import math

import numpy as np
import pytest
from predictor_stepping import PERIOD, step_through

from vs_drake.estimation.fuzzy_mixing import COMPONENTS
from vs_drake.systems.alpha_beta_predictors import AlphaBetaGammaPredictor, AlphaBetaPredictor
from vs_drake.systems.fuzzy_predictor import FuzzyPredictor
from vs_drake.systems.kalman_predictors import (
    KalmanCAPredictor,
    KalmanCVPredictor,
    KalmanJerkPredictor,
)

OPTIONS = dict(
    acceleration_std_mps2=1.2,
    acceleration_increment_std_mps2=0.25,
    jerk_std_mps3=4.0,
    jerk_correlation_time_s=0.4,
    measurement_std_m=2e-3,
    max_coast_steps=8,
)
FUZZY = dict(
    fuzzy_acceleration_scale_mps2=1.5,
    fuzzy_jerk_scale_mps3=4.0,
    fuzzy_width=0.6,
    fuzzy_visibility_memory=0.7,
)


def _fuzzy(d):
    return FuzzyPredictor(period_s=PERIOD, delay_steps=d, **OPTIONS, **FUZZY)


def _components(d):
    """The five filters of FKF-NOTES §2 as the standalone predictors, same noise."""
    common = dict(period_s=PERIOD, delay_steps=d, measurement_std_m=2e-3, max_coast_steps=8)
    return {
        "kalman_cv": KalmanCVPredictor(acceleration_std_mps2=1.2, **common),
        "kalman_ca": KalmanCAPredictor(acceleration_increment_std_mps2=0.25, **common),
        "kalman_jerk": KalmanJerkPredictor(
            jerk_std_mps3=4.0, jerk_correlation_time_s=0.4, **common
        ),
        "alpha_beta": AlphaBetaPredictor(acceleration_std_mps2=1.2, **common),
        "alpha_beta_gamma": AlphaBetaGammaPredictor(acceleration_increment_std_mps2=0.25, **common),
    }


def _mu(x, centre):
    return math.exp(-(((x - centre) / FUZZY["fuzzy_width"]) ** 2))


def test_structure():
    predictor = _fuzzy(2)
    context = predictor.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 3  # status, posterior of 5 filters, υ
    assert predictor.bank.num_components == 5 and predictor.bank.order == 4
    assert context.get_discrete_state(2).size() == 1


def test_output_is_the_hand_mix_of_the_five_standalone_filters():
    d = 3
    k = np.arange(120)
    t = (k - d) * PERIOD
    z = 0.2 * np.sin(2.5 * t) + 0.3 * t
    valid = np.ones(k.size)
    valid[60:66] = 0  # a gap the filters coast through (6 <= max_coast_steps)
    fuzzy, _ = step_through(_fuzzy(d), z, valid)
    standalone = {name: step_through(p, z, valid)[0] for name, p in _components(d).items()}

    # The jerk filter's posterior, step by step, for the regime inputs â, ĵ.
    jerk_filter = _components(d)["kalman_jerk"]
    context = jerk_filter.CreateDefaultContext()
    invisibility = 0.0
    lam = FUZZY["fuzzy_visibility_memory"]
    for step in range(k.size):
        _, context = step_through(jerk_filter, z[step : step + 1], valid[step : step + 1], context)
        posterior = context.get_discrete_state(1).get_value()
        invisibility = lam * invisibility + (1 - lam) * (1 - valid[step])
        x_a = min(abs(posterior[2]) / FUZZY["fuzzy_acceleration_scale_mps2"], 1)
        x_j = min(abs(posterior[3]) / FUZZY["fuzzy_jerk_scale_mps3"], 1)
        inside, outside = _mu(invisibility, 0), _mu(invisibility, 1)
        velocity, accelerating = _mu(x_a, 0) * _mu(x_j, 0), _mu(x_a, 1) * _mu(x_j, 0)
        weights = {
            "kalman_cv": inside * velocity,
            "kalman_ca": inside * accelerating,
            "kalman_jerk": inside * _mu(x_j, 1),
            "alpha_beta": outside * velocity,
            "alpha_beta_gamma": outside * accelerating,
        }
        total = sum(weights.values())
        for port in ("predicted_target_position", "predicted_target_velocity"):
            mixed = sum(w * standalone[n][port][step, 0] for n, w in weights.items()) / total
            assert fuzzy[port][step, 0] == pytest.approx(mixed, rel=1e-9, abs=1e-12), (port, step)
        position = fuzzy["predicted_target_position"][step, 0]
        spread = sum(
            w
            * (
                standalone[n]["prediction_variance"][step, 0]
                + (standalone[n]["predicted_target_position"][step, 0] - position) ** 2
            )
            for n, w in weights.items()
        )
        assert fuzzy["prediction_variance"][step, 0] == pytest.approx(spread / total, rel=1e-8)


def test_invisibility_follows_the_smoothed_invalid_flag():
    valid = np.array([1, 1, 0, 0, 0, 1, 1, 1], dtype=float)
    predictor = _fuzzy(1)
    context = predictor.CreateDefaultContext()
    lam, expected = FUZZY["fuzzy_visibility_memory"], 0.0
    for flag in valid:
        _, context = step_through(predictor, [0.5], [flag], context)
        expected = lam * expected + (1 - lam) * (1 - flag)
        assert context.get_discrete_state(2).get_value()[0] == pytest.approx(expected, rel=1e-15)


def test_the_steady_state_filters_lead_while_the_target_is_unseen():
    predictor = _fuzzy(2)
    valid = np.ones(60)
    valid[40:] = 0
    _, context = step_through(predictor, 0.5 * np.arange(60) * PERIOD, valid)
    memory = tuple(context.get_discrete_state(g).get_value() for g in (1, 2))
    weights = predictor.weights(memory)[:, 0]
    assert COMPONENTS[int(np.argmax(weights))] == "alpha_beta"  # a ramp, unseen for 20 samples
    _, context = step_through(predictor, np.full(5, 1.0), context=predictor.CreateDefaultContext())
    memory = tuple(context.get_discrete_state(g).get_value() for g in (1, 2))
    assert COMPONENTS[int(np.argmax(predictor.weights(memory)[:, 0]))] == "kalman_cv"


def test_exact_on_a_ramp_after_the_transient():
    d = 14
    k = np.arange(300)
    logs, _ = step_through(_fuzzy(d), 1.0 - 0.6 * (k - d) * PERIOD)
    np.testing.assert_allclose(
        logs["predicted_target_position"][-50:, 0], 1.0 - 0.6 * k[-50:] * PERIOD, atol=1e-9
    )


@pytest.mark.parametrize(
    "option,value,message",
    [
        ("fuzzy_visibility_memory", 1.0, r"fuzzy_visibility_memory must be in \[0, 1\), got 1.0"),
        ("fuzzy_visibility_memory", -0.1, "fuzzy_visibility_memory must be in"),
        ("fuzzy_width", 0.01, "fuzzy_width must be a number >= 0.1"),
        ("fuzzy_acceleration_scale_mps2", 0.0, "fuzzy_acceleration_scale_mps2 must be > 0"),
        ("fuzzy_jerk_scale_mps3", -3.0, "fuzzy_jerk_scale_mps3 must be > 0"),
        ("jerk_correlation_time_s", 0.0, "jerk_correlation_time_s must be > 0"),
        ("acceleration_std_mps2", -1.0, "acceleration_std_mps2 must be > 0"),
    ],
)
def test_bad_arguments(option, value, message):
    with pytest.raises(ValueError, match=message):
        FuzzyPredictor(period_s=PERIOD, delay_steps=2, **{option: value})
