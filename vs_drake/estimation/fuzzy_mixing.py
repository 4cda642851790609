r"""The fuzzy combination of five filters (FKF-NOTES §3, a reconstruction of Ref. [20]).

A Wang (1997) fuzzy system: singleton fuzzifier, product inference, Gaussian
membership functions μ(x; c) = exp(−((x − c)/w)²) of one width w, centre-average
defuzzification. Inputs, per axis:

- υ ∈ [0, 1], the *invisibility*: an exponentially smoothed "target not seen" flag,
  υ(k) = λ_v υ(k−1) + (1 − λ_v)(1 − valid(k)) (kept by the predictor). Sets:
  *Inside* μ(υ; 0), *Outside* μ(υ; 1). (FKF-NOTES measures visibility from the
  feature's pixel position; a predictor only sees ``measurement_valid``, so "outside
  the image" is read as "recently not measured".)
- x_a = min(|â|/a_ref, 1) and x_j = min(|ĵ|/j_ref, 1), the normalised acceleration
  and jerk of the jerk-model Kalman filter's posterior. Sets: *Velocity*
  μ(x_a; 0)·μ(x_j; 0), *Acceleration* μ(x_a; 1)·μ(x_j; 0), *Jerk* μ(x_j; 1).

Rules (FKF-NOTES §3), in the order of :data:`COMPONENTS`:

====  ===========================  =================
 l    premise                      filter
====  ===========================  =================
 0    Inside ∧ Velocity            Kalman CV
 1    Inside ∧ Acceleration        Kalman CA
 2    Inside ∧ Jerk                Kalman jerk
 3    Outside ∧ Velocity           α-β
 4    Outside ∧ Acceleration       α-β-γ
====  ===========================  =================

Output ŷ = Σ_l w_l ŷ_l / Σ_l w_l, for the position and for the velocity; the variance
is the mixture's, Σ_l w_l (σ_l² + (ŷ_l − ŷ)²) / Σ_l w_l. Clipping x_a, x_j to [0, 1]
and w >= 0.1 keep every μ >= exp(−100), so Σ_l w_l > 0 in double precision.
"""

from __future__ import annotations

import math

import numpy as np

from vs_drake.validation import check_positive

__all__ = ["COMPONENTS", "FuzzyMixer", "MIN_WIDTH"]

COMPONENTS = ("kalman_cv", "kalman_ca", "kalman_jerk", "alpha_beta", "alpha_beta_gamma")
MIN_WIDTH = 0.1


class FuzzyMixer:
    """Rule weights and the centre-average combination (see the module docstring).

    Args:
        acceleration_scale_mps2: a_ref, the |â| that is fully "Acceleration".
        jerk_scale_mps3: j_ref, the |ĵ| that is fully "Jerk".
        width: w >= 0.1, the width of every membership function.
    """

    def __init__(self, *, acceleration_scale_mps2: float, jerk_scale_mps3: float, width: float):
        self._acceleration_scale = check_positive(
            "fuzzy_acceleration_scale_mps2", acceleration_scale_mps2
        )
        self._jerk_scale = check_positive("fuzzy_jerk_scale_mps3", jerk_scale_mps3)
        if not (isinstance(width, int | float) and math.isfinite(width) and width >= MIN_WIDTH):
            raise ValueError(f"fuzzy_width must be a number >= {MIN_WIDTH}, got {width!r}")
        self._width = float(width)

    def weights(self, invisibility: float, acceleration, jerk) -> np.ndarray:
        """w_l per rule and axis, shape (5, m), from υ and the per-axis â, ĵ."""
        inside, outside = self._visibility(invisibility)
        return np.array(
            [
                self._rule_weights(inside, outside, a, j)
                for a, j in zip(acceleration, jerk, strict=True)
            ]
        ).T

    def mix(self, invisibility: float, acceleration, jerk, position, velocity, variance):
        """(x̂, ẋ̂, variance) per axis: the centre-average of the (5, m) filter predictions.

        Plain floats, axis by axis: with a few axes numpy's per-call cost would
        dominate the predictor's update.
        """
        inside, outside = self._visibility(invisibility)
        size = len(acceleration)
        mixed = np.empty((3, size))
        for axis in range(size):
            weights = self._rule_weights(inside, outside, acceleration[axis], jerk[axis])
            total = sum(weights)
            positions = position[:, axis].tolist()
            mean = sum(w * p for w, p in zip(weights, positions, strict=True)) / total
            rate = sum(w * v for w, v in zip(weights, velocity[:, axis].tolist(), strict=True))
            spread = sum(
                w * (s + (p - mean) ** 2)
                for w, s, p in zip(weights, variance[:, axis].tolist(), positions, strict=True)
            )
            mixed[:, axis] = (mean, rate / total, spread / total)
        return mixed[0], mixed[1], mixed[2]

    def _visibility(self, invisibility: float) -> tuple[float, float]:
        """(μ_Inside, μ_Outside) of υ."""
        width = self._width
        return (
            math.exp(-((invisibility / width) ** 2)),
            math.exp(-(((invisibility - 1.0) / width) ** 2)),
        )

    def _rule_weights(self, inside: float, outside: float, acceleration, jerk) -> tuple:
        """The five rules' products for one axis, in the order of COMPONENTS."""
        width = self._width
        x_a = min(abs(acceleration) / self._acceleration_scale, 1.0)
        x_j = min(abs(jerk) / self._jerk_scale, 1.0)
        jerk_small = math.exp(-((x_j / width) ** 2))
        velocity = math.exp(-((x_a / width) ** 2)) * jerk_small
        accelerating = math.exp(-(((x_a - 1.0) / width) ** 2)) * jerk_small
        jerk_large = math.exp(-(((x_j - 1.0) / width) ** 2))
        return (
            inside * velocity,
            inside * accelerating,
            inside * jerk_large,
            outside * velocity,
            outside * accelerating,
        )
