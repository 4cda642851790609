"""The low-level robot model of Section 3 as plain numbers (no Drake).

R_Ts(z) = T_s/(z − 1)·N(z)/D(z) (Eq. 35 by default): a unit-gain velocity response
N(z)/D(z) followed by the position integrator, at the low-level period T_s. Both the
Drake robot model (:mod:`vs_drake.systems.robot_models`) and the pydrake-free analysis
(:mod:`vs_drake.analysis`) build it from :func:`position_realization`, so the diagram
and the transfer functions describe the same state space.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["EQ35_NUMERATOR", "EQ35_DENOMINATOR", "position_realization"]

# Eq. (35): the unit-gain second-order velocity response (20 % overshoot, settling in
# 20·T_s) of the low-level loop, as polynomials in z (highest power first).
EQ35_NUMERATOR = (0.125, 0.1057)
EQ35_DENOMINATOR = (1.0, -1.3758, 0.6065)


def position_realization(period_s: float, numerator: Sequence[float], denominator: Sequence[float]):
    r"""State space (A, B, C) of x(z)/u(z) = T/(z − 1)·N(z)/D(z).

    The state is [p, s_v]: p the position, s_v the controllable-canonical state of the
    velocity response G(z) = N(z)/D(z) (proper: deg N <= deg D), so that "at rest at
    p0" is simply [p0, 0]:

    .. math::

        v(j) = C_v s_v(j) + D_v u(j), \quad s_v(j+1) = A_v s_v(j) + B_v u(j), \quad
        p(j+1) = p(j) + T\,v(j).
    """
    num = np.trim_zeros(np.asarray(numerator, dtype=float), "f")
    den = np.trim_zeros(np.asarray(denominator, dtype=float), "f")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ValueError(
            f"numerator and denominator must be finite, got {list(numerator)}, {list(denominator)}"
        )
    if den.size == 0:
        raise ValueError(f"denominator must have a non-zero coefficient, got {list(denominator)}")
    if num.size == 0:
        raise ValueError(f"numerator must have a non-zero coefficient, got {list(numerator)}")
    if num.size > den.size:
        raise ValueError(
            f"numerator {list(numerator)} has a higher degree than denominator"
            f" {list(denominator)}: the velocity response must be proper"
        )
    num = np.concatenate([np.zeros(den.size - num.size), num]) / den[0]
    den = den / den[0]
    order = den.size - 1
    d_v = num[0]
    c_v = num[1:] - d_v * den[1:]
    a_v = np.zeros((order, order))
    if order:
        a_v[0, :] = -den[1:]
        a_v[1:, :-1] = np.eye(order - 1)
    b_v = np.zeros((order, 1))
    if order:
        b_v[0, 0] = 1.0
    a = np.zeros((order + 1, order + 1))
    a[0, 0] = 1.0
    a[0, 1:] = period_s * c_v
    a[1:, 1:] = a_v
    b = np.vstack([[[period_s * d_v]], b_v])
    c = np.zeros((1, order + 1))
    c[0, 0] = 1.0
    return a, b, c
