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
from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR

__all__ = [
    "closed_loop_poles",
    "spectral_radius",
    "k_max",
    "k_max_table",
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


def closed_loop_poles(
    scheme: str,
    *,
    K: float,
    Th: float,
    d: int,
    n: int = 1,
    robot: str = "integrator",
    numerator=EQ35_NUMERATOR,
    denominator=EQ35_DENOMINATOR,
    Kd: float = 0.0,
    kv: float = 1.0,
) -> np.ndarray:
    """The roots of P0 + K·P1, sorted by decreasing modulus (then angle).

    They are the eigenvalues of the loop's one-period map at T_h; the Drake diagram's
    map has these and extra eigenvalues 0 (memories outside the loop).
    """
    return LoopSpec(scheme, Th, d, n, robot, numerator, denominator, Kd, kv).poles(K)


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
    return float(k_max_of_polynomials([spec.characteristic()])[0])


def k_max_table(
    scheme: str,
    *,
    Th: float,
    d: Sequence[int] | np.ndarray | int,
    n: Sequence[int] | np.ndarray | int = 1,
    robot: str = "integrator",
    numerator=EQ35_NUMERATOR,
    denominator=EQ35_DENOMINATOR,
    Kd: float = 0.0,
    kv: float = 1.0,
) -> np.ndarray:
    """:func:`k_max` for every (d, n) of ``np.broadcast(d, n)``, as an array of that shape.

    E.g. ``k_max_table("corke", Th=0.04, d=np.arange(16)[:, None], n=np.arange(1, 201),
    robot="transfer_function")`` is a 16 × 200 table.
    """
    d_grid, n_grid = np.broadcast_arrays(np.asarray(d), np.asarray(n))
    characteristics = [
        LoopSpec(
            scheme, Th, d_value, n_value, robot, numerator, denominator, Kd, kv
        ).characteristic()
        for d_value, n_value in zip(d_grid.ravel().tolist(), n_grid.ravel().tolist(), strict=True)
    ]
    return k_max_of_polynomials(characteristics).reshape(d_grid.shape)


# -- the batched core -------------------------------------------------------------------
def k_max_of_polynomials(characteristics) -> np.ndarray:
    """K_max of each (P0, P1) pair (highest power first, same length), as an array."""
    p0s = [np.asarray(p0, dtype=float) for p0, _ in characteristics]
    p1s = [np.asarray(p1, dtype=float) for _, p1 in characteristics]
    gains = crossing_gains(p0s, p1s)
    first = np.array([g[0] if g.size else math.inf for g in gains])
    scale = np.array([_gain_scale(p0, p1) for p0, p1 in zip(p0s, p1s, strict=True)])
    probe = np.where(np.isfinite(first), first / 2, scale)
    radius = _spectral_radii(p0s, p1s, probe)
    return np.where(radius < 1.0, first, 0.0)


def crossing_gains(p0s, p1s) -> list[np.ndarray]:
    """For each pair, the sorted gains K > 0 at which a root of P0 + K·P1 is on |z| = 1."""
    series = [_sine_series(p0, p1) for p0, p1 in zip(p0s, p1s, strict=True)]
    angles = _roots_in_unit_interval(series)
    result = []
    for p0, p1, theta in zip(p0s, p1s, angles, strict=True):
        theta = np.concatenate([theta, [math.pi]])
        z = np.exp(1j * theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            gain = -np.polyval(p0, z) / np.polyval(p1, z)
        floor = 1e-12 * _gain_scale(p0, p1)
        real = np.isfinite(gain) & (np.abs(gain.imag) <= _REAL_GAIN_RTOL * np.abs(gain))
        real &= gain.real > floor
        result.append(np.unique(gain.real[real]))
    return result


def _gain_scale(p0, p1) -> float:
    """A typical size of K: max|P0 coefficient| / max|P1 coefficient|."""
    top = float(np.max(np.abs(p1)))
    return float(np.max(np.abs(p0))) / top if top > 0 else 1.0


def _sine_series(p0, p1) -> np.ndarray:
    """Chebyshev-T coefficients of S(x), Im(P0 conj P1)(θ) = sin θ · S(cos θ)."""
    a, b = p0[::-1], p1[::-1]  # ascending powers
    length = max(a.size, b.size)
    a, b = np.pad(a, (0, length - a.size)), np.pad(b, (0, length - b.size))
    correlation = np.correlate(a, b, mode="full")  # index length−1+m: Σ_i a_i b_(i−m)
    middle = length - 1
    # Im(P0 conj P1) = Σ_{m>=1} g_m sin(mθ), g_m = c_m − c_(−m)
    g = correlation[middle + 1 :] - correlation[middle - 1 :: -1][: length - 1]
    if g.size == 0:
        return np.zeros(0)
    return _sine_to_chebyshev_t(g.size) @ g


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


def _roots_in_unit_interval(series) -> list[np.ndarray]:
    """θ = arccos x for the real roots x ∈ [−1, 1] of each Chebyshev series."""
    trimmed = []
    for s in series:
        top = float(np.max(np.abs(s))) if s.size else 0.0
        keep = np.flatnonzero(np.abs(s) > _TRIM_RTOL * top) if top > 0 else np.zeros(0, int)
        trimmed.append(s[: keep[-1] + 1] if keep.size else np.zeros(0))
    roots = _batched_eigenvalues(trimmed, _colleague_matrices)
    angles = []
    for x in roots:
        real = x[(np.abs(x.imag) <= _REAL_ROOT_ATOL) & (np.abs(x.real) <= 1 + 1e-9)].real
        angles.append(np.arccos(np.clip(real, -1.0, 1.0)))
    return angles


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


def _companion_matrices(p: np.ndarray) -> np.ndarray:
    """Batched companion matrices of polynomials p (B, N+1), highest power first."""
    size = p.shape[1] - 1
    matrix = np.zeros((p.shape[0], size, size))
    matrix[:, 0, :] = -p[:, 1:] / p[:, :1]
    index = np.arange(size - 1)
    matrix[:, index + 1, index] = 1.0
    return matrix


def _batched_eigenvalues(coefficients, build) -> list[np.ndarray]:
    """Roots of each coefficient array (any lengths), one batched eig per length."""
    result: list[np.ndarray] = [np.zeros(0, complex)] * len(coefficients)
    by_length: dict[int, list[int]] = {}
    for index, c in enumerate(coefficients):
        if c.size > 1:
            by_length.setdefault(c.size, []).append(index)
    for indices in by_length.values():
        stacked = np.stack([coefficients[i] for i in indices])
        values = np.linalg.eigvals(build(stacked))
        for row, index in enumerate(indices):
            result[index] = values[row]
    return result


def _spectral_radii(p0s, p1s, gains) -> np.ndarray:
    polynomials = []
    for p0, p1, K in zip(p0s, p1s, gains, strict=True):
        polynomials.append(np.trim_zeros(p0 + K * p1, "f"))
    roots = _batched_eigenvalues(polynomials, _companion_matrices)
    return np.array([float(np.max(np.abs(r))) if r.size else 0.0 for r in roots])
