r"""α-β and α-β-γ filters: gains from a tracking index, gain vectors, stability.

Bar-Shalom's convention (FKF-NOTES §2), innovation ν = z − x̄ and sample time T:

- α-β: x̂ = x̄ + α ν, v̂ = v̄ + (β/T) ν, i.e. the gain vector K = [α, β/T];
- α-β-γ: K = [α, β/T, γ/(2T²)].

With the tracking index λ = σ T²/σ_z (σ the process-noise std of the discrete
white-noise model in :mod:`vs_drake.estimation.motion_models`, σ_z the measurement
std), the steady-state Kalman gains are (Kalata 1984; Gray and Murray 1993):

.. math::

    α\beta:\quad α = -\frac{λ^2 + 8λ - (λ + 4)\sqrt{λ^2 + 8λ}}{8},\quad
    β = \frac{λ^2 + 4λ - λ\sqrt{λ^2 + 8λ}}{4},

which satisfy β = 2(2 − α) − 4√(1 − α) and λ² = β²/(1 − α); and

.. math::

    αβγ:\quad s^3 + (λ/2 - 3)s^2 + (λ/2 + 3)s - 1 = 0,\ 0 < s < 1,\qquad
    α = 1 - s^2,\ β = 2(1 - s)^2,\ γ = 2λs.

The cubic is −1 at s = 0 and λ at s = 1, so it has a root in (0, 1); it has only one
there (tested over λ ∈ [1e-4, 1e4]).

A fixed-gain filter's error obeys e(k) = (I − K H) F e(k−1); it is stable iff the
spectral radius of (I − K H) F is < 1. For α-β that is the Jury region
0 < α < 2, 0 < β < 4 − 2α, from the characteristic polynomial
z² + (α + β − 2) z + (1 − α).
"""

from __future__ import annotations

import math

import numpy as np

from vs_drake.validation import check_period, check_positive

__all__ = [
    "tracking_index",
    "alpha_beta_from_tracking_index",
    "alpha_beta_gamma_from_tracking_index",
    "alpha_beta_gain",
    "alpha_beta_gamma_gain",
    "error_spectral_radius",
]


def tracking_index(*, period_s: float, process_std_mps2: float, measurement_std_m: float) -> float:
    """λ = σ T²/σ_z (dimensionless)."""
    T = check_period("period_s", period_s)
    sigma = check_positive("process_std_mps2", process_std_mps2)
    return sigma * T**2 / check_positive("measurement_std_m", measurement_std_m)


def alpha_beta_from_tracking_index(index: float) -> tuple[float, float]:
    """(α, β) of the steady-state constant-velocity Kalman filter of tracking index λ."""
    lam = check_positive("tracking_index", index)
    root = math.sqrt(lam * lam + 8.0 * lam)
    alpha = -(lam * lam + 8.0 * lam - (lam + 4.0) * root) / 8.0
    beta = (lam * lam + 4.0 * lam - lam * root) / 4.0
    return alpha, beta


def alpha_beta_gamma_from_tracking_index(index: float) -> tuple[float, float, float]:
    """(α, β, γ) of the steady-state constant-acceleration Kalman filter of index λ."""
    lam = check_positive("tracking_index", index)
    roots = np.roots([1.0, lam / 2.0 - 3.0, lam / 2.0 + 3.0, -1.0])
    inside = [r.real for r in roots if abs(r.imag) <= 1e-9 * max(1.0, abs(r)) and 0 < r.real < 1]
    if len(inside) != 1:
        raise ValueError(f"tracking_index gives {len(inside)} roots s in (0, 1), got {lam!r}")
    s = inside[0]
    return 1.0 - s * s, 2.0 * (1.0 - s) ** 2, 2.0 * lam * s


def alpha_beta_gain(*, period_s: float, alpha: float, beta: float) -> np.ndarray:
    """K = [α, β/T], after checking that (α, β) is in the stability region."""
    T = check_period("period_s", period_s)
    alpha, beta = _finite("alpha", alpha), _finite("beta", beta)
    if not 0.0 < alpha < 2.0:
        raise ValueError(f"alpha must be in (0, 2) for a stable α-β filter, got {alpha!r}")
    if not 0.0 < beta < 4.0 - 2.0 * alpha:
        raise ValueError(
            f"beta must be in (0, 4 - 2*alpha) = (0, {4.0 - 2.0 * alpha:g}) for a stable"
            f" α-β filter, got {beta!r}"
        )
    return np.array([alpha, beta / T])


def alpha_beta_gamma_gain(
    *, period_s: float, alpha: float, beta: float, gamma: float
) -> np.ndarray:
    """K = [α, β/T, γ/(2T²)], after checking that the filter's error dynamics are stable."""
    T = check_period("period_s", period_s)
    alpha, beta, gamma = _finite("alpha", alpha), _finite("beta", beta), _finite("gamma", gamma)
    gain = np.array([alpha, beta / T, gamma / (2.0 * T * T)])
    transition = np.array([[1.0, T, T * T / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    radius = error_spectral_radius(transition, gain)
    if not radius < 1.0:
        raise ValueError(
            f"gamma must make the α-β-γ filter stable with alpha={alpha!r}, beta={beta!r}"
            f" (spectral radius of (I - K H) F is {radius:.6g} >= 1), got {gamma!r}"
        )
    return gain


def error_spectral_radius(transition: np.ndarray, gain: np.ndarray) -> float:
    """ρ((I − K H) F), H = [1, 0, …]: < 1 iff the fixed-gain filter is stable."""
    n = transition.shape[0]
    h = np.zeros(n)
    h[0] = 1.0
    error_dynamics = (np.eye(n) - np.outer(gain, h)) @ transition
    return float(np.max(np.abs(np.linalg.eigvals(error_dynamics))))


def _finite(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return float(value)
