"""Linear extrapolation: the two-point formula and the least-squares line with its variance."""

import numpy as np
import pytest

from vs_drake.estimation.line_fit import extrapolate_line

T = 0.04


def test_two_points_without_gap_is_the_classic_extrapolation():
    d = 3
    values = np.array([[2.0, -1.0], [1.5, -0.5]])  # z(k), z(k−1) for two axes
    position, velocity, variance = extrapolate_line(
        np.array([0.0, 1.0]), values, horizon_steps=d, period_s=T, measurement_variance=1.0
    )
    np.testing.assert_allclose(position, values[0] + d * (values[0] - values[1]), rtol=1e-15)
    np.testing.assert_allclose(velocity, (values[0] - values[1]) / T, rtol=1e-15)
    # var(z0 + d (z0 − z1)) = (1 + d)² + d² for unit-variance samples.
    assert variance == pytest.approx((1 + d) ** 2 + d**2, rel=1e-14)


def test_uneven_window_is_the_least_squares_line():
    ages = np.array([0.0, 3.0, 4.0, 7.0])  # a gap between ages 0 and 3
    rng = np.random.default_rng(4)
    values = rng.standard_normal((4, 1))
    h = 2.0
    position, velocity, variance = extrapolate_line(
        ages, values, horizon_steps=h, period_s=T, measurement_variance=0.25
    )
    slope, intercept = np.polyfit(-ages, values[:, 0], 1)
    assert position[0] == pytest.approx(intercept + slope * h, rel=1e-12)
    assert velocity[0] == pytest.approx(slope / T, rel=1e-12)
    # var(a + b h) = σ² [1, h] (AᵀA)⁻¹ [1, h]ᵀ, A = [1, τ_i].
    design = np.column_stack([np.ones(4), -ages])
    expected = 0.25 * np.array([1, h]) @ np.linalg.inv(design.T @ design) @ np.array([1, h])
    assert variance == pytest.approx(expected, rel=1e-12)


def test_exact_on_a_line_with_gaps():
    ages = np.array([0.0, 5.0, 6.0])
    values = (3.0 - 0.7 * ages)[:, None]  # y = 3 + 0.7 τ, τ = −age
    position, velocity, _ = extrapolate_line(
        ages, values, horizon_steps=4, period_s=T, measurement_variance=1.0
    )
    assert position[0] == pytest.approx(3.0 + 0.7 * 4, rel=1e-14)
    assert velocity[0] == pytest.approx(0.7 / T, rel=1e-14)
