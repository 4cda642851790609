"""ExtrapolationPredictor: the line through the last m valid samples, extrapolated d ahead."""

from __future__ import annotations

import numpy as np

from vs_drake.estimation.line_fit import extrapolate_line
from vs_drake.systems.recursive_predictor import RecursivePredictor
from vs_drake.validation import check_count

__all__ = ["ExtrapolationPredictor", "DEFAULT_WINDOW_SAMPLES"]

DEFAULT_WINDOW_SAMPLES = 2  # the two-point extrapolation x̂(k) = z(k) + d·(z(k) − z(k−1))


class ExtrapolationPredictor(RecursivePredictor):
    r"""Linear extrapolation from the last m valid samples (the paper's "linear interpolation").

    With z(k) = x_t(k−d) and the last m valid samples at ages a_i (samples before
    step k; a_1 = 0 when z(k) is valid), the least-squares line through (−a_i, z_i)
    is evaluated d samples after age 0 (:func:`~vs_drake.estimation.line_fit.extrapolate_line`):
    x̂_t(k) = z̄ + b (d − τ̄), ẋ̂_t(k) = b/T_h, variance σ_z²(1/m + (d − τ̄)²/S_ττ).
    For m = 2 without gaps, x̂_t(k) = z(k) + d (z(k) − z(k−1)) — exact on a ramp.

    Memory: the m samples and their ages. A (re)start fills the window with the
    starting sample at ages 0 … m−1 (at rest before it), so the velocity starts at
    0; coasting ages the window, so the prediction runs on along the line and its
    variance grows with (d − τ̄)². Gaps inside the window are fitted at the true
    sample times, so a ramp stays exact across a gap.

    Ports: the :class:`~vs_drake.systems.predictor_interface.TargetPredictor` interface.

    Args:
        window_samples: m >= 2.
        (other arguments as :class:`~vs_drake.systems.recursive_predictor.RecursivePredictor`)
    """

    def __init__(self, *, window_samples: int = DEFAULT_WINDOW_SAMPLES, **options):
        super().__init__(**options)
        self._window = check_count("window_samples", window_samples, minimum=2)
        self._values, self._ages = self._declare_memory(self._window * self.size, self._window)
        self._measurement_variance = self.measurement_std_m**2

    @property
    def window_samples(self) -> int:
        return self._window

    def _start(self, memory, measurement):
        return np.tile(measurement, self._window), np.arange(self._window, dtype=float)

    def _advance(self, memory, measurement):
        values, ages = memory
        return (
            np.concatenate([measurement, values[: -self.size]]),
            np.concatenate([[0.0], ages[:-1] + 1.0]),
        )

    def _coast(self, memory):
        values, ages = memory
        return values, ages + 1.0

    def _predict(self, memory):
        values, ages = memory
        position, velocity, variance = extrapolate_line(
            ages,
            values.reshape(self._window, self.size),
            horizon_steps=self.delay_steps,
            period_s=self.period_s,
            measurement_variance=self._measurement_variance,
        )
        return position, velocity, np.full(self.size, variance)
