"""Polynomial helpers of the loop algebra."""

import math

import numpy as np
import pytest

from vs_drake.analysis.polynomials import (
    poly_add,
    root_multiplicity_at_one,
    strip_common_z,
    z_power,
)


def test_sum_of_different_lengths():
    np.testing.assert_array_equal(poly_add([1.0, 2.0, 3.0], [5.0], [1.0, 0.0]), [1.0, 3.0, 8.0])


def test_z_power():
    np.testing.assert_array_equal(z_power(3, 0.5), [0.5, 0.0, 0.0, 0.0])


def test_common_powers_of_z_are_divided_out_and_only_those():
    p, q = strip_common_z([1.0, 2.0, 0.0, 0.0], [3.0, 0.0, 0.0])  # z^2(z + 2), 3z^2
    np.testing.assert_array_equal(p, [1.0, 2.0])
    np.testing.assert_array_equal(q, [3.0])
    p, q = strip_common_z([1.0, 0.0], [1.0, 1.0])  # z, z + 1: nothing in common
    np.testing.assert_array_equal(p, [1.0, 0.0])


@pytest.mark.parametrize(
    "roots,multiplicity",
    [([1.0, 1.0, -2.0], 2), ([1.0, 0.5], 1), ([0.3, -2.0], 0), ([1.0, 1.0, 1.0], 3)],
)
def test_multiplicity_of_the_root_one(roots, multiplicity):
    p = 2.0 * np.poly(roots)
    q, rest = root_multiplicity_at_one(p)
    assert q == multiplicity
    others = [r for r in roots if r != 1.0]
    assert rest == pytest.approx(2.0 * np.prod([1.0 - r for r in others]), rel=1e-12)


def test_a_root_near_one_is_not_a_root():
    q, rest = root_multiplicity_at_one(np.poly([1.0 + 1e-6, 0.5]))
    assert q == 0 and rest == pytest.approx(-0.5e-6, rel=1e-6)


def test_zero_polynomial_has_every_root():
    assert root_multiplicity_at_one([0.0, 0.0]) == (math.inf, 0.0)
