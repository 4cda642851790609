"""R(z) at T_h: the exact ZOH resampling of the low level (Fig. 3, Eq. 35)."""

import numpy as np
import pytest
import scipy.signal
from reference_loops import _FastRobot

from vs_drake.analysis.robot_model import robot_polynomials, state_space_polynomials, zoh_resample

EQ35 = dict(numerator=(0.125, 0.1057), denominator=(1.0, -1.3758, 0.6065))


@pytest.mark.parametrize("n", [1, 2, 7, 10, 33])
def test_resampled_eq35_equals_the_fast_recursion_sampled_every_n(n):
    """The fast ARX recursion of tests/reference_loops.py, command held over n steps."""
    Th = 0.04
    commands = np.random.default_rng(n).normal(size=60)
    fast = _FastRobot(Th / n, EQ35["numerator"], EQ35["denominator"], 0.0)
    sampled = [0.0] + [fast.advance(u, n) for u in commands[:-1]]  # x_r(k), k = 0 … 59
    num, den = robot_polynomials("transfer_function", Th=Th, n=n, **EQ35)
    # x_r(k) = R(z) u(k): R is strictly proper, so lfilter of the delayed form.
    slow = scipy.signal.lfilter(num, den, commands)
    np.testing.assert_allclose(slow, sampled, rtol=0, atol=1e-12 * np.max(np.abs(sampled)))
    assert np.ptp(sampled) > 0.01


def test_zoh_resample_equals_n_fast_steps_with_the_input_held():
    rng = np.random.default_rng(3)
    a = rng.normal(size=(4, 4)) * 0.4
    b = rng.normal(size=(4, 1))
    c = rng.normal(size=(1, 4))
    a_n, b_n, c_n = zoh_resample(a, b, c, 5)
    x0, u = rng.normal(size=(4, 1)), 0.7
    x = x0.copy()
    for _ in range(5):
        x = a @ x + b * u
    np.testing.assert_allclose(a_n @ x0 + b_n * u, x, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(c_n, c)


def test_state_space_polynomials_match_scipy():
    rng = np.random.default_rng(4)
    a = rng.normal(size=(3, 3))
    b = rng.normal(size=(3, 1))
    c = rng.normal(size=(1, 3))
    num, den = state_space_polynomials(a, b, c)
    expected_num, expected_den = scipy.signal.ss2tf(a, b, c, np.zeros((1, 1)))
    np.testing.assert_allclose(den, expected_den, rtol=1e-12)
    np.testing.assert_allclose(num, expected_num[0], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("robot", ["integrator", "continuous_integrator"])
def test_kinematic_frameworks_are_the_discrete_integrator(robot):
    """Int(z) = T_h/(z − 1), Section 3.1; 1/s behind a ZOH is the same at the samples."""
    num, den = robot_polynomials(robot, Th=0.04, n=7)
    np.testing.assert_array_equal(num, [0.0, 0.04])
    np.testing.assert_array_equal(den, [1.0, -1.0])


@pytest.mark.parametrize("n", [1, 3, 10])
def test_an_instantaneous_low_level_resamples_to_int(n):
    num, den = robot_polynomials(
        "transfer_function", Th=0.04, n=n, numerator=[1.0], denominator=[1.0]
    )
    np.testing.assert_allclose(num, [0.0, 0.04], rtol=1e-14)
    np.testing.assert_array_equal(den, [1.0, -1.0])


@pytest.mark.parametrize("n", [1, 2, 10])
def test_poles_are_one_and_the_nth_powers_of_the_fast_poles(n):
    num, den = robot_polynomials("transfer_function", Th=0.04, n=n, **EQ35)
    fast_poles = np.roots(EQ35["denominator"])
    expected = np.sort_complex(np.concatenate([[1.0], fast_poles**n]))
    np.testing.assert_allclose(np.sort_complex(np.roots(den)), expected, atol=1e-12)
    # Unit static gain of N/D survives the hold: R(z)(z − 1) -> T_h at z = 1.
    residue = np.polyval(num, 1.0) / np.polyval(np.polydiv(den, [1.0, -1.0])[0], 1.0)
    assert residue == pytest.approx(0.04, rel=1e-12)


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="robot must be one of"):
        robot_polynomials("arm", Th=0.04)
    with pytest.raises(ValueError, match="n must be an integer >= 1, got 0"):
        zoh_resample(np.eye(1), np.ones((1, 1)), np.ones((1, 1)), 0)
    with pytest.raises(ValueError, match="n must be an integer >= 1, got 2.5"):
        zoh_resample(np.eye(1), np.ones((1, 1)), np.ones((1, 1)), 2.5)
