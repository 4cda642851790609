r"""Discrete-time motion models of one target axis: x(k+1) = F x(k) + w(k), z = H x + v.

State x = [p, v] (CV), [p, v, a] (CA) or [p, v, a, j] (Singer jerk), H = [1, 0, …],
sample time T. The process noise w(k) ~ N(0, Q):

- **constant velocity, discrete white-noise acceleration** (DWNA, Bar-Shalom, Li and
  Kirubarajan 2001, §6.3.2): the acceleration is constant over a period and white
  from one period to the next, std σ_a (m/s²),

  .. math:: F = \begin{bmatrix}1 & T\\0 & 1\end{bmatrix},\quad
            Q = σ_a^2\,Γ Γ^T,\quad Γ = [T^2/2,\ T]^T;

- **constant acceleration, discrete Wiener-process acceleration** (DWPA, §6.3.3): the
  acceleration increment over a period is white, std σ_Δa (m/s²),

  .. math:: F = \begin{bmatrix}1 & T & T^2/2\\0 & 1 & T\\0 & 0 & 1\end{bmatrix},\quad
            Q = σ_{Δa}^2\,Γ Γ^T,\quad Γ = [T^2/2,\ T,\ 1]^T;

- **Singer-type jerk model** (Mehrotra and Mahapatra 1997; FKF-NOTES §1): the jerk is a
  first-order Markov process dj/dt = −α j + w, w white with spectral density 2ασ_j²,
  so the jerk's stationary std is σ_j and α = 1/τ_j; F = exp(A T) and
  Q = ∫₀ᵀ exp(Aτ) G 2ασ_j² Gᵀ exp(Aᵀτ) dτ, both computed by Van Loan's method (one
  8×8 matrix exponential, to ~1e-15).

The discrete (piecewise-constant) noise models are used for CV and CA rather than the
continuous white-noise ones of FKF-NOTES §1 because the tracking-index formulas of the
α-β and α-β-γ filters are exact for them: the steady-state Kalman filter of each model
*is* the α-β (α-β-γ) filter of tracking index λ = σ T²/σ_z
(:mod:`vs_drake.estimation.steady_state_gains`; tested against the Riccati equation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vs_drake.validation import check_period, check_positive

__all__ = [
    "MotionModel",
    "constant_velocity_model",
    "constant_acceleration_model",
    "singer_jerk_model",
    "propagation",
]


@dataclass(frozen=True, eq=False)
class MotionModel:
    """F(T) and Q(T) of a linear motion model whose state starts [position, velocity, …]."""

    name: str
    period_s: float
    transition: np.ndarray  # F(T), n×n
    process_noise: np.ndarray  # Q(T), n×n, m²·s^-2i-2j for entries (i, j)

    @property
    def order(self) -> int:
        """n, the state dimension."""
        return self.transition.shape[0]


def constant_velocity_model(*, period_s: float, acceleration_std_mps2: float) -> MotionModel:
    """CV with discrete white-noise acceleration of std σ_a (m/s²)."""
    T = check_period("period_s", period_s)
    sigma = check_positive("acceleration_std_mps2", acceleration_std_mps2)
    gamma = np.array([T**2 / 2, T])
    return MotionModel(
        "constant_velocity", T, np.array([[1.0, T], [0.0, 1.0]]), sigma**2 * np.outer(gamma, gamma)
    )


def constant_acceleration_model(
    *, period_s: float, acceleration_increment_std_mps2: float
) -> MotionModel:
    """CA with white acceleration increments of std σ_Δa (m/s²) per period."""
    T = check_period("period_s", period_s)
    sigma = check_positive("acceleration_increment_std_mps2", acceleration_increment_std_mps2)
    gamma = np.array([T**2 / 2, T, 1.0])
    transition = np.array([[1.0, T, T**2 / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    return MotionModel("constant_acceleration", T, transition, sigma**2 * np.outer(gamma, gamma))


def singer_jerk_model(
    *, period_s: float, jerk_std_mps3: float, jerk_correlation_time_s: float
) -> MotionModel:
    """The Singer-type jerk model: dj/dt = −j/τ_j + w, stationary jerk std σ_j (m/s³)."""
    T = check_period("period_s", period_s)
    sigma = check_positive("jerk_std_mps3", jerk_std_mps3)
    tau = check_positive("jerk_correlation_time_s", jerk_correlation_time_s)
    rate = 1.0 / tau
    drift = np.diag([1.0, 1.0, 1.0], k=1)
    drift[3, 3] = -rate
    noise_input = np.array([0.0, 0.0, 0.0, 1.0])
    spectral_density = 2.0 * rate * sigma**2
    # Van Loan (1978): expm([[-A, G q G^T], [0, A^T]] T) = [[., F^-1 Q], [0, F^T]].
    block = np.zeros((8, 8))
    block[:4, :4] = -drift
    block[:4, 4:] = spectral_density * np.outer(noise_input, noise_input)
    block[4:, 4:] = drift.T
    exponential = _expm(block * T)
    transition = exponential[4:, 4:].T
    process_noise = transition @ exponential[:4, 4:]
    process_noise = (process_noise + process_noise.T) / 2  # symmetric to the last bit
    if not (np.all(np.isfinite(transition)) and np.all(np.isfinite(process_noise))):
        raise ValueError(
            f"jerk_correlation_time_s gives a non-finite model with period_s={T!r}, got {tau!r}"
        )
    return MotionModel("singer_jerk", T, transition, process_noise)


def _expm(matrix: np.ndarray) -> np.ndarray:
    """exp(M) by scaling and squaring a Taylor series, in numpy only.

    scipy.linalg.expm would do, but after one call the next ~0.1 s of predictor updates
    ran ~40 % slower on our 2-core machine, and not with OPENBLAS_NUM_THREADS=1 (it
    seems to wake OpenBLAS worker threads that then spin); every scenario load builds
    the jerk model, so it mattered. An 8×8 matrix needs no LAPACK.
    Accurate to ~1e-15 relative: the scaled matrix has norm <= 1/2 and the series is
    cut at 20 terms (remainder < 2^-21/21!).
    """
    with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is reported
        norm = float(np.max(np.sum(np.abs(matrix), axis=0)))
        if not math.isfinite(norm):
            return np.full_like(matrix, math.nan)
        squarings = max(0, math.ceil(math.log2(norm)) + 1) if norm > 0 else 0
        scaled = matrix / 2.0**squarings
        term, total = np.eye(matrix.shape[0]), np.eye(matrix.shape[0])
        for order in range(1, 21):
            term = term @ scaled / order
            total = total + term
        for _ in range(squarings):
            total = total @ total
    return total


def propagation(model: MotionModel, steps: int) -> tuple[np.ndarray, np.ndarray]:
    r"""F^d and the noise of d open-loop steps, Q_d = Σ_{i<d} F^i Q F^{iT} (d = ``steps``).

    The d-step prediction of a posterior (x, P) is (F^d x, F^d P F^{dT} + Q_d).
    """
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
        raise ValueError(f"steps must be an integer >= 0, got {steps!r}")
    n = model.order
    power, noise = np.eye(n), np.zeros((n, n))
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported below
        for _ in range(steps):
            noise = model.transition @ noise @ model.transition.T + model.process_noise
            power = model.transition @ power
    if not math.isfinite(float(np.max(np.abs(power)))):
        raise ValueError(f"steps gives a non-finite F^d, got {steps!r}")
    return power, noise
