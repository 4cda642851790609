"""Polynomials in z as numpy coefficient arrays, highest power first (as numpy and control).

Only the few operations the loop algebra needs: sums of different lengths, powers of
z, removal of a factor z^m common to several polynomials, and the multiplicity of
the root z = 1 (the final-value theorem). Products are ``np.convolve``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "poly_add",
    "z_power",
    "strip_common_z",
    "root_multiplicity_at_one",
    "pad_to",
]

# A remainder below this, relative to the sum of |coefficients|, is a root at z = 1.
# Coefficients come from sums and products of O(1) numbers and matrix powers, so a
# true root leaves ~1e-16 and a structural non-root leaves far more than 1e-9.
ROOT_AT_ONE_RTOL = 1e-9


def pad_to(p, length: int) -> np.ndarray:
    """``p`` with leading zeros up to ``length`` coefficients."""
    p = np.asarray(p, dtype=float)
    return np.concatenate([np.zeros(length - p.size), p])


def poly_add(*polynomials) -> np.ndarray:
    """Sum of polynomials of any lengths."""
    length = max(np.size(p) for p in polynomials)
    return np.sum([pad_to(p, length) for p in polynomials], axis=0)


def z_power(m: int, scale: float = 1.0) -> np.ndarray:
    """scale·z^m."""
    p = np.zeros(m + 1)
    p[0] = scale
    return p


def strip_common_z(*polynomials) -> list[np.ndarray]:
    """Divides every polynomial by the largest z^m that divides all of them exactly.

    z^m divides p when its m lowest coefficients are exactly zero, as they are when
    the factor comes from a delay z^-d or from Der(z) = (z − 1)/(T z): the cancelled
    roots z = 0 belong to memories that do not change the result.
    """
    arrays = [np.atleast_1d(np.asarray(p, dtype=float)) for p in polynomials]
    common = min(_trailing_zeros(p) for p in arrays)
    return [p[: p.size - common] if common else p.copy() for p in arrays]


def _trailing_zeros(p: np.ndarray) -> int:
    nonzero = np.flatnonzero(p)
    return p.size if nonzero.size == 0 else p.size - 1 - int(nonzero[-1])


def root_multiplicity_at_one(p) -> tuple[float, float]:
    """(q, r): z = 1 is a root of multiplicity q of ``p``; r = [p(z)/(z − 1)^q] at z = 1.

    Deflates by synthetic division while the remainder p(1) is zero to
    :data:`ROOT_AT_ONE_RTOL` relative to the size of the coefficients. For the zero
    polynomial q is ``math.inf``.
    """
    p = np.trim_zeros(np.asarray(p, dtype=float), "f")
    if p.size == 0:
        return math.inf, 0.0
    multiplicity = 0
    while True:
        value = float(np.sum(p))  # p(1)
        if abs(value) > ROOT_AT_ONE_RTOL * max(float(np.sum(np.abs(p))), np.finfo(float).tiny):
            return multiplicity, value
        p = np.cumsum(p)[:-1]  # synthetic division by (z − 1); remainder dropped
        multiplicity += 1
