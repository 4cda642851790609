"""FuzzyMixer: the rule weights written out, the centre average, which filter dominates."""

import math

import numpy as np
import pytest

from vs_drake.estimation.fuzzy_mixing import COMPONENTS, FuzzyMixer


def _mixer(width=0.5):
    return FuzzyMixer(acceleration_scale_mps2=2.0, jerk_scale_mps3=5.0, width=width)


def _mu(x, c, w=0.5):
    return math.exp(-(((x - c) / w) ** 2))


def test_weights_are_the_rule_products():
    upsilon, a, j = 0.3, np.array([1.0, -7.0]), np.array([-2.0, 0.5])
    weights = _mixer().weights(upsilon, a, j)
    assert weights.shape == (5, 2)
    for axis in range(2):
        x_a = min(abs(a[axis]) / 2.0, 1.0)
        x_j = min(abs(j[axis]) / 5.0, 1.0)
        inside, outside = _mu(upsilon, 0), _mu(upsilon, 1)
        velocity = _mu(x_a, 0) * _mu(x_j, 0)
        accelerating = _mu(x_a, 1) * _mu(x_j, 0)
        expected = [
            inside * velocity,
            inside * accelerating,
            inside * _mu(x_j, 1),
            outside * velocity,
            outside * accelerating,
        ]
        np.testing.assert_allclose(weights[:, axis], expected, rtol=1e-14)


def test_mix_is_the_centre_average_and_the_mixture_variance():
    mixer = _mixer()
    rng = np.random.default_rng(6)
    position, velocity = rng.standard_normal((5, 2)), rng.standard_normal((5, 2))
    variance = rng.uniform(0.1, 1.0, (5, 2))
    a, j = np.array([0.4, 3.0]), np.array([1.0, 0.0])
    mixed_position, mixed_velocity, mixed_variance = mixer.mix(
        0.6, a, j, position, velocity, variance
    )
    w = mixer.weights(0.6, a, j)
    expected_position = (w * position).sum(0) / w.sum(0)
    np.testing.assert_allclose(mixed_position, expected_position, rtol=1e-13)
    np.testing.assert_allclose(mixed_velocity, (w * velocity).sum(0) / w.sum(0), rtol=1e-13)
    spread = variance + (position - expected_position) ** 2
    np.testing.assert_allclose(mixed_variance, (w * spread).sum(0) / w.sum(0), rtol=1e-13)


@pytest.mark.parametrize(
    "upsilon,a,j,winner",
    [
        (0.0, 0.0, 0.0, "kalman_cv"),
        (0.0, 2.5, 0.0, "kalman_ca"),
        (0.0, 0.0, 9.0, "kalman_jerk"),
        (1.0, 0.1, 0.0, "alpha_beta"),
        (0.95, -4.0, 0.2, "alpha_beta_gamma"),
    ],
)
def test_each_rule_wins_in_its_regime(upsilon, a, j, winner):
    weights = _mixer().weights(upsilon, np.array([a]), np.array([j]))[:, 0]
    assert COMPONENTS[int(np.argmax(weights))] == winner


def test_inputs_saturate_at_their_scale():
    mixer = _mixer()
    np.testing.assert_array_equal(
        mixer.weights(0.2, np.array([2.0]), np.array([5.0])),
        mixer.weights(0.2, np.array([200.0]), np.array([-50.0])),
    )


def test_weights_stay_positive_at_the_narrowest_width():
    weights = _mixer(width=0.1).weights(0.5, np.array([2.0]), np.array([0.0]))
    assert weights.sum() > 0


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"width": 0.05}, "fuzzy_width must be a number >= 0.1, got 0.05"),
        ({"width": math.nan}, "fuzzy_width must be a number >= 0.1"),
        ({"acceleration_scale_mps2": 0.0}, "fuzzy_acceleration_scale_mps2 must be > 0"),
        ({"jerk_scale_mps3": -1.0}, "fuzzy_jerk_scale_mps3 must be > 0"),
    ],
)
def test_bad_arguments(kwargs, message):
    options = dict(acceleration_scale_mps2=2.0, jerk_scale_mps3=5.0, width=0.5) | kwargs
    with pytest.raises(ValueError, match=message):
        FuzzyMixer(**options)
