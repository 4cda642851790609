"""Exact multi-rate periods: T_h = n·T_s to the bit (the paper's Assumption 2).

Drake fires a periodic event with period P (offset 0) at the floating-point times
fl(k·P). A kinematic loop at T_h and a low-level loop at T_s = T_h/n therefore meet
only if fl(k·T_h) == fl(n·k·T_s) for every k. With naive periods they do not: for
T_h = 0.04 and n = 7, fl(0.04/7)·7 != 0.04, and the fast event that should coincide
with a kinematic instant lands one ulp before or after it, flipping the order of
the two updates.

The fix is to choose the pair so that n·T_s equals T_h *exactly* in real
arithmetic. Then k·T_h and (n·k)·T_s are the same real number for every k, and
rounding maps them to the same double. We keep T_h as given when T_h/n happens to be
a double; otherwise we round T_s to a mantissa with ceil(log2 n) trailing zero bits
(so that n·T_s needs no rounding) and set T_h = n·T_s, a change of a few ulps
(relative 2^-53·n at most).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

__all__ = ["MultiRatePeriods", "commensurate_periods", "MAX_RATIO"]

_MANTISSA_BITS = 53
MAX_RATIO = 1 << 20  # n beyond this leaves too few mantissa bits for T_s


@dataclass(frozen=True)
class MultiRatePeriods:
    """A kinematic period and a low-level period with kinematic_s == ratio·low_level_s exactly."""

    kinematic_s: float  # T_h, the camera / kinematic-controller period
    low_level_s: float  # T_s, the low-level (joint) loop period
    ratio: int  # n = T_h / T_s

    def kinematic_time(self, k: int) -> float:
        """The time of the k-th kinematic instant, computed as Drake computes it."""
        return k * self.kinematic_s

    def num_samples(self, t_final_s: float) -> int:
        """Number of kinematic instants in [0, t_final_s], both ends included."""
        # A relative tolerance keeps t_final = 30 with T_h = 0.04 at 751 samples even
        # though 30/0.04 rounds to 749.9999999999999.
        return math.floor(t_final_s / self.kinematic_s * (1 + 1e-12)) + 1


def commensurate_periods(kinematic_period_s: float, ratio: int) -> MultiRatePeriods:
    """Returns (T_h, T_s) with T_h == ratio·T_s exactly, T_h within a few ulps of the request.

    Raises ValueError for a non-positive or non-finite period or a ratio < 1.
    """
    if not (isinstance(kinematic_period_s, int | float) and math.isfinite(kinematic_period_s)):
        raise ValueError(f"Th must be a finite number, got {kinematic_period_s!r}")
    if kinematic_period_s <= 0:
        raise ValueError(f"Th must be > 0, got {kinematic_period_s!r}")
    if isinstance(ratio, bool) or not isinstance(ratio, int) or not 1 <= ratio <= MAX_RATIO:
        raise ValueError(f"n must be an integer in [1, {MAX_RATIO}], got {ratio!r}")

    exact_fast = Fraction(kinematic_period_s) / ratio
    if float(exact_fast) > 0 and Fraction(float(exact_fast)) == exact_fast:
        return MultiRatePeriods(float(kinematic_period_s), float(exact_fast), ratio)

    # Round T_s to (53 - b) significant bits, b = bits needed for n, so n·T_s is exact.
    spare_bits = ratio.bit_length()
    mantissa, exponent = math.frexp(float(exact_fast))  # 0.5 <= mantissa < 1
    scale = _MANTISSA_BITS - spare_bits
    fast = math.ldexp(round(math.ldexp(mantissa, scale)), exponent - scale)
    slow = ratio * fast
    if not (math.isfinite(slow) and fast > 0 and Fraction(slow) == ratio * Fraction(fast)):
        raise ValueError(f"Th = {kinematic_period_s!r} with n = {ratio} has no exact T_s = T_h/n")
    return MultiRatePeriods(slow, fast, ratio)
