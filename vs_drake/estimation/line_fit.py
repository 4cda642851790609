r"""Linear extrapolation: the least-squares line through the last m samples, d ahead.

Samples y_i taken τ_i samples from now (τ_i = −age_i <= 0, possibly unevenly spaced
after a gap) are fitted by y = a + b τ; with τ̄, ȳ their means and
S_ττ = Σ (τ_i − τ̄)²:

.. math::

    b = \frac{Σ (τ_i - τ̄)(y_i - ȳ)}{S_{ττ}}, \qquad
    \hat y(h) = ȳ + b\,(h - τ̄), \qquad \dot{\hat y} = b / T, \qquad
    \mathrm{var}\,\hat y(h) = σ_z^2 \Big(\frac{1}{m} + \frac{(h - τ̄)^2}{S_{ττ}}\Big)

for independent measurement errors of variance σ_z². With m = 2 and no gap this is
ŷ(k+d) = y(k) + d·(y(k) − y(k−1)).
"""

from __future__ import annotations

import numpy as np

__all__ = ["extrapolate_line"]


def extrapolate_line(
    ages: np.ndarray,
    values: np.ndarray,
    *,
    horizon_steps: float,
    period_s: float,
    measurement_variance: float,
) -> tuple[np.ndarray, np.ndarray, float]:
    """(position, velocity, variance) of the line fit ``horizon_steps`` after age 0.

    Args:
        ages: (m,) distinct ages of the samples in periods (0 = the newest).
        values: (m, axes) the samples, one row per age.
        horizon_steps: h, how many periods after age 0 to predict.
        period_s: T (s), to turn the slope into a velocity.
        measurement_variance: σ_z² (m²).
    """
    count = ages.size
    mean_time = -float(ages.sum()) / count
    centred = -ages - mean_time
    spread = float(centred @ centred)
    lead = horizon_steps - mean_time
    # ŷ(h) and the slope are linear in the samples: one weight vector each.
    position = (1.0 / count + (lead / spread) * centred) @ values
    velocity = (centred @ values) / (spread * period_s)
    variance = measurement_variance * (1.0 / count + lead * lead / spread)
    return position, velocity, variance
