r"""Closed-loop poles, spectral radius and the stability limit K_max (Eq. 32, Fig. 5).

The characteristic polynomial of every scheme is affine in the gain,
P(z; K) = P0(z) + K·P1(z) (:meth:`LoopSpec.characteristic`), so

- the closed-loop poles are the roots of P(z; K), the spectral radius their largest
  modulus, and the loop is stable iff it is < 1;
- a pole can only cross the unit circle at a z = e^{jθ} where K = −P0(z)/P1(z) is
  real and positive, i.e. where Im(P0(e^{jθ}) conj P1(e^{jθ})) = 0. That is a sine
  polynomial Σ g_m sin(mθ) = sin θ · Σ g_m U_{m−1}(cos θ) (Chebyshev polynomials of the
  second kind), whose roots in x = cos θ ∈ [−1, 1] are found as the eigenvalues of a
  colleague matrix, plus θ = π. θ = 0 (z = 1) is the robot's integrator, where K = 0.

K_max, the supremum of the K such that every gain in (0, K) is stable, is then the
smallest positive crossing gain K_c, provided the spectral radius at K_c/2 is < 1
(nothing crosses in (0, K_c), so that one gain stands for the whole interval); it is
``math.inf`` when no crossing exists and the loop is stable, and 0.0 when the loop is
unstable for every small K. This is exact up to rounding: no grid, no bisection, and
a stable band above an unstable one cannot be mistaken for the first.

The work is vectorised over many loops (:func:`k_max_table`): the crossing and pole
computations are batched eigenvalue problems, grouped by polynomial degree.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from vs_drake.analysis.loops import LoopSpec

__all__ = [
    "closed_loop_poles",
    "spectral_radius",
    "k_max",
    "k_max_table",
    "k_max_of",
    "k_max_of_polynomials",
    "crossing_gains",
]

# A computed root x = cos θ counts as real when |Im x| is below this; a double root
# (a locus touching the circle) splits into x ± i·O(1e-8).
_REAL_ROOT_ATOL = 1e-6
# A crossing gain K = −P0/P1 counts as real when |Im K| <= this·|K|.
_REAL_GAIN_RTOL = 1e-6
# Sine-series coefficients below this relative to the largest are zero (their roots
# would lie far outside [−1, 1]).
_TRIM_RTOL = 1e-13


def closed_loop_poles(scheme: str, *, K: float, **loop) -> np.ndarray:
    """The roots of P0 + K·P1, sorted by decreasing modulus (then angle).

    ``loop``: the keyword arguments of :func:`k_max` (Th, d, n, robot, numerator,
    denominator, Kd, kv). These are the eigenvalues of the loop's one-period map at
    T_h; the Drake diagram's map has these and extra eigenvalues 0 (memories outside
    the loop).
    """
    return LoopSpec(scheme, **loop).poles(K)


def spectral_radius(scheme: str, *, K: float, **loop) -> float:
    """max |pole| of :func:`closed_loop_poles`; the loop is stable iff it is < 1."""
    return LoopSpec(scheme, **loop).spectral_radius(K)


def k_max(
    scheme: str,
    *,
    Th: float,
    d: int,
    n: int = 1,
    robot: str = "integrator",
    numerator=(0.125, 0.1057),
    denominator=(1.0, -1.3758, 0.6065),
    Kd: float = 0.0,
    kv: float = 1.0,
) -> float:
    """The supremum of K such that every K in (0, K) gives a stable closed loop (1/s).

    ``math.inf`` if there is no upper limit, 0.0 if no K > 0 is stable. Discrete
    kinematic framework, d = 2: 2/T_h for the proposed scheme (Eq. 32) and
    2 sin(π/10)/T_h = 0.618/T_h for Corke's (Fig. 5c); in general
    2 sin(π/(4d + 2))/T_h for Corke's.
    """
    spec = LoopSpec(scheme, Th, d, n, robot, numerator, denominator, Kd, kv)
    return k_max_of(spec)


def k_max_of(spec: LoopSpec) -> float:
    """:func:`k_max` of a :class:`LoopSpec`."""
    return float(k_max_of_polynomials([spec.characteristic()])[0])


def k_max_table(
    scheme: str,
    *,
    d: Sequence[int] | np.ndarray | int,
    n: Sequence[int] | np.ndarray | int = 1,
    **loop,
) -> np.ndarray:
    """:func:`k_max` for every (d, n) of ``np.broadcast(d, n)``, as an array of that shape.

    ``loop``: the other keyword arguments of :func:`k_max` (Th, robot, numerator,
    denominator, Kd, kv).

    E.g. ``k_max_table("corke", Th=0.04, d=np.arange(16)[:, None], n=np.arange(1, 201),
    robot="transfer_function")`` is a 16 × 200 table. One batch per delay: the robots
    R(z) of every n, then the crossings and the spectral radii of all of them at once.
    """
    d_grid, n_grid = np.broadcast_arrays(np.asarray(d), np.asarray(n))
    d_values, n_values = d_grid.ravel().tolist(), n_grid.ravel().tolist()
    result = np.empty(len(d_values))

    def spec(d_value, n_value):
        return LoopSpec(scheme, d=d_value, n=n_value, **loop)

    robots = {n_value: spec(0, n_value).robot_polynomials for n_value in dict.fromkeys(n_values)}
    for d_value in dict.fromkeys(d_values):
        indices = [i for i, value in enumerate(d_values) if value == d_value]
        rows = [robots[n_values[i]] for i in indices]
        p0, p1 = spec(d_value, n_values[indices[0]]).characteristic_rows(
            np.stack([num for num, _ in rows]), np.stack([den for _, den in rows])
        )
        result[indices] = _k_max_batch(p0, p1)
    return result.reshape(d_grid.shape)


# -- the batched core: rows of polynomials of one length ---------------------------------
def k_max_of_polynomials(characteristics) -> np.ndarray:
    """K_max of each (P0, P1) pair (highest power first, same length), as an array."""
    result = np.empty(len(characteristics))
    by_length: dict[int, list[int]] = {}
    for index, (p0, _) in enumerate(characteristics):
        by_length.setdefault(np.size(p0), []).append(index)
    for indices in by_length.values():
        p0 = np.stack([np.asarray(characteristics[i][0], dtype=float) for i in indices])
        p1 = np.stack([np.asarray(characteristics[i][1], dtype=float) for i in indices])
        result[indices] = _k_max_batch(p0, p1)
    return result


def crossing_gains(p0, p1) -> np.ndarray:
    """The sorted gains K > 0 at which a root of P0 + K·P1 lies on |z| = 1."""
    gains = _crossing_gains(
        np.atleast_2d(np.asarray(p0, float)), np.atleast_2d(np.asarray(p1, float))
    )
    return np.unique(gains[np.isfinite(gains)])


def _k_max_batch(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    gains = _crossing_gains(p0, p1)
    first = np.min(np.where(np.isfinite(gains), gains, np.inf), axis=1)
    probe = np.where(np.isfinite(first), first / 2, _gain_scale(p0, p1))
    radius = _spectral_radii(p0 + probe[:, None] * p1)
    return np.where(radius < 1.0, first, 0.0)


def _gain_scale(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """A typical size of K per row: max|P0 coefficient| / max|P1 coefficient|."""
    top = np.max(np.abs(p1), axis=1)
    return np.max(np.abs(p0), axis=1) / np.where(top > 0, top, 1.0)


def _crossing_gains(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """(B, M) gains K > 0 with a root of P0 + K·P1 on |z| = 1 (nan where a slot is unused)."""
    theta = np.concatenate(
        [_crossing_angles(_sine_series(p0, p1)), np.full((p0.shape[0], 1), math.pi)], axis=1
    )
    z = np.exp(1j * np.nan_to_num(theta))
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = -_polyval_rows(p0, z) / _polyval_rows(p1, z)
    floor = 1e-12 * _gain_scale(p0, p1)[:, None]
    real = np.isfinite(gain) & (np.abs(gain.imag) <= _REAL_GAIN_RTOL * np.abs(gain))
    real &= (gain.real > floor) & ~np.isnan(theta)
    return np.where(real, gain.real, np.nan)


def _polyval_rows(p: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Row i of p evaluated at every entry of row i of z (Horner)."""
    value = np.zeros(z.shape, dtype=complex)
    for column in range(p.shape[1]):
        value = value * z + p[:, column, None]
    return value


def _sine_series(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """(B, L−1) Chebyshev-T coefficients of S(x): Im(P0 conj P1)(θ) = sin θ · S(cos θ)."""
    a, b = p0[:, ::-1], p1[:, ::-1]  # ascending powers
    length = a.shape[1]
    products = a[:, :, None] * b[:, None, :]  # [i, j] = a_i b_j, frequency i − j
    # Im(P0 conj P1) = Σ_{m>=1} g_m sin(mθ), g_m = Σ_{i−j=m} a_i b_j − Σ_{i−j=−m} a_i b_j
    g = np.stack(
        [
            np.diagonal(products, -m, 1, 2).sum(-1) - np.diagonal(products, m, 1, 2).sum(-1)
            for m in range(1, length)
        ],
        axis=1,
    )
    return g @ _sine_to_chebyshev_t(length - 1).T


_CONVERSIONS: dict[int, np.ndarray] = {}


def _sine_to_chebyshev_t(size: int) -> np.ndarray:
    """M with (M g)_j = T-coefficients of Σ_m g_m U_(m−1): U_k = 2 Σ T_(k−2i) (T_0 once)."""
    if size not in _CONVERSIONS:
        matrix = np.zeros((size, size))
        for k in range(size):  # U_k, from g_(k+1)
            for j in range(k % 2, k + 1, 2):
                matrix[j, k] = 1.0 if j == 0 else 2.0
        _CONVERSIONS[size] = matrix
    return _CONVERSIONS[size]


def _crossing_angles(series: np.ndarray) -> np.ndarray:
    """(B, L−2) θ = arccos x of the real roots x ∈ [−1, 1] of each row's series (nan: none)."""
    rows, width = series.shape
    angles = np.full((rows, max(width - 1, 0)), np.nan)
    top = np.max(np.abs(series), axis=1, keepdims=True) if width else np.zeros((rows, 1))
    significant = np.abs(series) > _TRIM_RTOL * top
    degree = np.where(
        significant.any(axis=1), width - 1 - np.argmax(significant[:, ::-1], axis=1), 0
    )
    for value in np.unique(degree):
        if value < 1:
            continue
        members = np.flatnonzero(degree == value)
        x = np.linalg.eigvals(_colleague_matrices(series[members, : value + 1]))
        real = (np.abs(x.imag) <= _REAL_ROOT_ATOL) & (np.abs(x.real) <= 1 + 1e-9)
        theta = np.where(real, np.arccos(np.clip(x.real, -1.0, 1.0)), np.nan)
        angles[members[:, None], np.arange(value)] = _polish_angles(
            series[members, : value + 1], theta
        )
    return angles


def _polish_angles(series: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Newton steps on S(cos θ) = Σ c_k cos(kθ) = 0 from the colleague roots θ (B, R).

    The eigenvalues lose digits when the series has coefficients near the trim level
    (round-off left by the characteristic polynomial's construction): an angle off by
    1e-6 rad gives a crossing gain with a relative imaginary part of 1e-6, read as
    complex, and a missed crossing. A step is kept only where it is small (a root near
    a double one converges slowly, and must not wander to another root)."""
    k = np.arange(series.shape[1])
    polished = theta.copy()
    for _ in range(3):
        phase = polished[:, :, None] * k  # (B, R, K)
        value = np.einsum("bk,brk->br", series, np.cos(phase))
        slope = -np.einsum("bk,brk->br", series * k, np.sin(phase))
        with np.errstate(divide="ignore", invalid="ignore"):
            step = value / slope
        usable = np.isfinite(step) & (np.abs(step) < 1e-4)
        polished = np.where(usable, polished - step, polished)
    return np.where(np.isnan(theta), np.nan, np.clip(polished, 0.0, math.pi))


def _colleague_matrices(c: np.ndarray) -> np.ndarray:
    """Batched colleague matrices (numpy's chebcompanion) of Chebyshev series c (B, N+1)."""
    size = c.shape[1] - 1
    batch = c.shape[0]
    matrix = np.zeros((batch, size, size))
    if size == 1:
        matrix[:, 0, 0] = -c[:, 0] / c[:, 1]
        return matrix
    scale = np.array([1.0] + [math.sqrt(0.5)] * (size - 1))
    off = np.full(size - 1, 0.5)
    off[0] = math.sqrt(0.5)
    index = np.arange(size - 1)
    matrix[:, index, index + 1] = off
    matrix[:, index + 1, index] = off
    matrix[:, :, -1] -= (c[:, :-1] / c[:, -1:]) * (scale / scale[-1]) * 0.5
    return matrix


def _spectral_radii(p: np.ndarray) -> np.ndarray:
    """max |root| of each row (highest power first, leading coefficient non-zero)."""
    size = p.shape[1] - 1
    if size < 1:
        return np.zeros(p.shape[0])
    companion = np.zeros((p.shape[0], size, size))
    companion[:, 0, :] = -p[:, 1:] / p[:, :1]
    index = np.arange(size - 1)
    companion[:, index + 1, index] = 1.0
    return np.max(np.abs(np.linalg.eigvals(companion)), axis=1)
