"""ExtrapolationPredictor: the line through the last m valid samples, d samples ahead."""

import numpy as np
import pytest
from predictor_stepping import PERIOD, step_through

from vs_drake.systems.extrapolation_predictor import ExtrapolationPredictor

SIGMA = 2e-3


def _make(d=2, m=2, **options):
    return ExtrapolationPredictor(
        period_s=PERIOD, delay_steps=d, window_samples=m, measurement_std_m=SIGMA, **options
    )


def test_structure():
    predictor = _make(m=3, size=2)
    context = predictor.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 3  # status, window values, window ages
    assert context.get_discrete_state(1).size() == 3 * 2
    assert context.get_discrete_state(2).size() == 3
    assert predictor.window_samples == 3


def test_one_step_is_the_two_point_formula_and_shifts_the_window():
    d = 3
    predictor = _make(d=d)
    context = predictor.CreateDefaultContext()
    context.SetDiscreteState(0, [1.0, 0.0])
    context.SetDiscreteState(1, [0.9, 0.1])  # z(k−1), z(k−2)
    context.SetDiscreteState(2, [0.0, 1.0])  # their ages at k−1
    predictor.GetInputPort("delayed_target_position").FixValue(context, [1.2])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    position = predictor.GetOutputPort("predicted_target_position").Eval(context)[0]
    assert position == pytest.approx(1.2 + d * (1.2 - 0.9), rel=1e-14)
    velocity = predictor.GetOutputPort("predicted_target_velocity").Eval(context)[0]
    assert velocity == pytest.approx((1.2 - 0.9) / PERIOD, rel=1e-14)
    variance = predictor.GetOutputPort("prediction_variance").Eval(context)[0]
    assert variance == pytest.approx(SIGMA**2 * ((1 + d) ** 2 + d**2), rel=1e-13)
    update = predictor.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_array_equal(update.get_vector(1).get_value(), [1.2, 0.9])
    np.testing.assert_array_equal(update.get_vector(2).get_value(), [0.0, 1.0])
    np.testing.assert_array_equal(update.get_vector(0).get_value(), [1.0, 0.0])


@pytest.mark.parametrize("d", [0, 1, 5])
@pytest.mark.parametrize("m", [2, 4])
def test_exact_on_a_ramp_once_the_window_holds_real_samples(d, m):
    k = np.arange(30)
    truth = 0.3 + 1.7 * k * PERIOD  # x_t(k)
    logs, _ = step_through(_make(d=d, m=m), truth - 1.7 * d * PERIOD)  # z(k) = x_t(k−d)
    error = logs["predicted_target_position"][:, 0] - truth
    np.testing.assert_allclose(error[m - 1 :], 0.0, atol=1e-12)
    np.testing.assert_allclose(logs["predicted_target_velocity"][m - 1 :, 0], 1.7, rtol=1e-10)
    assert abs(error[0]) > 1e-3 or d == 0  # the start is at rest: not yet a ramp


def test_coasting_on_a_ramp_stays_on_it_and_the_variance_follows_the_line_fit():
    d, m = 2, 3
    k = np.arange(20)
    z = 0.5 * k * PERIOD
    valid = np.ones(20)
    valid[10:14] = 0
    logs, _ = step_through(_make(d=d, m=m), np.where(valid > 0, z, 7.0), valid)
    truth = z + 0.5 * d * PERIOD
    np.testing.assert_allclose(logs["predicted_target_position"][2:, 0], truth[2:], atol=1e-12)
    # Coasting g samples: the window (ages g, g+1, g+2) is fitted and read h = d + g after age 0.
    for step in range(10, 14):
        gap = step - 9
        ages = np.array([gap, gap + 1, gap + 2], dtype=float)
        tau = -ages
        expected = SIGMA**2 * (1 / m + (d - tau.mean()) ** 2 / np.sum((tau - tau.mean()) ** 2))
        assert logs["prediction_variance"][step, 0] == pytest.approx(expected, rel=1e-12)
    assert np.all(np.diff(logs["prediction_variance"][9:14, 0]) > 0)


def test_axes_are_independent():
    k = np.arange(10)
    z = np.column_stack([k * 0.1, -3 + k * 0.02])
    logs, _ = step_through(_make(size=2), z)
    alone, _ = step_through(_make(), z[:, 1])
    np.testing.assert_array_equal(
        logs["predicted_target_position"][:, 1], alone["predicted_target_position"][:, 0]
    )


@pytest.mark.parametrize(
    "window,message",
    [
        (1, "window_samples must be an integer >= 2, got 1"),
        (2.5, "window_samples must be an integer"),
    ],
)
def test_bad_arguments(window, message):
    with pytest.raises(ValueError, match=message):
        ExtrapolationPredictor(period_s=PERIOD, delay_steps=1, window_samples=window)
