"""R(z): the robot seen from the kinematic loop at T_h (Section 3.1, Fig. 3, Eq. 35).

- ``integrator``: the discrete kinematic framework, R(z) = Int(z) = T_h/(z − 1);
- ``continuous_integrator``: 1/s behind the ZOH at T_h and sampled at T_h, which is
  the same Int(z) at the samples;
- ``transfer_function``: R_Ts(z) = T_s/(z − 1)·N(z)/D(z) at T_s = T_h/n (Eq. 35 by
  default) driven by the command held over n fast periods (ZOH_Th) and sampled every
  n fast periods (the sampler at T_h). :func:`zoh_resample` is that exact
  resampling, Matlab's ``d2d(sys, T_h, 'zoh')`` for integer n, which python-control
  does not provide.

The fast model is :func:`vs_drake.low_level_model.position_realization`, the state
space the Drake robot model simulates.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR, position_realization

__all__ = ["ROBOTS", "zoh_resample", "state_space_polynomials", "robot_polynomials"]

ROBOTS = ("integrator", "continuous_integrator", "transfer_function")


def zoh_resample(a, b, c, n: int):
    r"""The exact slow model of x(j+1) = A x(j) + B u(j), y = C x at n times the period.

    With u held constant over the n fast steps of each slow period and y sampled at
    the slow instants:

    .. math::

        A_n = A^n, \qquad B_n = \sum_{i=0}^{n-1} A^i B, \qquad C_n = C,

    computed as one matrix power of [[A, B], [0, I]] (whose top-right block is B_n).
    """
    a, b, c = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (a, b, c))
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    order, inputs = b.shape
    augmented = np.zeros((order + inputs, order + inputs))
    augmented[:order, :order] = a
    augmented[:order, order:] = b
    augmented[order:, order:] = np.eye(inputs)
    power = np.linalg.matrix_power(augmented, int(n))
    return power[:order, :order], power[:order, order:], c.copy()


def state_space_polynomials(a, b, c, *, denominator=None):
    """(num, den) of C (zI − A)^-1 B (single input, single output), same length.

    ``den`` is the characteristic polynomial of A unless given (it must be, up to
    rounding); ``num`` follows from the Markov parameters h_i = C A^(i−1) B:
    num_i = Σ_{j<i} den_j h_(i−j), so it matches ``den`` exactly even where the
    realization is not minimal.
    """
    a, b, c = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (a, b, c))
    order = a.shape[0]
    den = np.poly(a) if denominator is None else np.asarray(denominator, dtype=float)
    markov = np.zeros(order + 1)
    vector = b[:, 0]
    for i in range(1, order + 1):
        markov[i] = float(c[0] @ vector)
        vector = a @ vector
    num = np.zeros(order + 1)
    for i in range(1, order + 1):
        num[i] = float(np.dot(den[:i], markov[i:0:-1]))
    return num, np.real(den).astype(float)


def robot_polynomials(
    robot: str,
    *,
    Th: float,
    n: int = 1,
    numerator: Sequence[float] = EQ35_NUMERATOR,
    denominator: Sequence[float] = EQ35_DENOMINATOR,
):
    """(num, den) of R(z) at T_h, highest power first, same length; den has the factor z − 1.

    ``n`` and the low-level polynomials are used by ``transfer_function`` only.
    """
    if robot not in ROBOTS:
        raise ValueError(f"robot must be one of {' | '.join(ROBOTS)}, got {robot!r}")
    if robot != "transfer_function":
        return np.array([0.0, Th]), np.array([1.0, -1.0])
    a, b, c = position_realization(Th / n, numerator, denominator)
    a_n, b_n, c_n = zoh_resample(a, b, c, n)
    # position_realization is block triangular with the integrator first: the poles
    # are z = 1 and the n-th powers of the velocity poles, and den keeps z − 1 exact.
    velocity_poles = np.poly(a_n[1:, 1:]) if a_n.shape[0] > 1 else np.ones(1)
    den = np.convolve([1.0, -1.0], np.real(velocity_poles))
    return state_space_polynomials(a_n, b_n, c_n, denominator=den)
