"""The pydrake-free low-level model R_Ts(z) = T_s/(z − 1)·N(z)/D(z) (Eq. 35)."""

import numpy as np
import pytest

from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR, position_realization


def test_realization_has_the_transfer_function_of_eq_35():
    Ts = 0.004
    a, b, c = position_realization(Ts, EQ35_NUMERATOR, EQ35_DENOMINATOR)
    for z in (1.7, -0.3 + 0.8j, 2.0j, 0.95 + 0.1j):
        realized = (c @ np.linalg.solve(z * np.eye(a.shape[0]) - a, b))[0, 0]
        by_hand = Ts * (0.125 * z + 0.1057) / ((z - 1) * (z**2 - 1.3758 * z + 0.6065))
        assert realized == pytest.approx(by_hand, rel=1e-12)


def test_realization_of_a_biproper_velocity_response():
    a, b, c = position_realization(0.5, [2.0, 1.0], [1.0, 0.5])
    z = 1.3 + 0.2j
    realized = (c @ np.linalg.solve(z * np.eye(a.shape[0]) - a, b))[0, 0]
    assert realized == pytest.approx(0.5 * (2 * z + 1) / ((z - 1) * (z + 0.5)), rel=1e-12)


@pytest.mark.parametrize(
    "numerator,denominator,message",
    [
        ([1.0, 2.0, 3.0], [1.0, 0.5], "higher degree"),
        ([0.0], [1.0], "numerator must have a non-zero coefficient"),
        ([1.0], [0.0, 0.0], "denominator must have a non-zero coefficient"),
        ([float("nan")], [1.0], "must be finite"),
    ],
)
def test_bad_polynomials_are_rejected(numerator, denominator, message):
    with pytest.raises(ValueError, match=message):
        position_realization(0.01, numerator, denominator)
