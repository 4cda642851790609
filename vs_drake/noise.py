"""Reproducible Gaussian noise indexed by (seed, stream, sample): a counter-based generator.

A stateless system (a camera whose output is a function of time) may be evaluated
several times at one instant, and Drake does not promise how often; noise drawn from
a stateful generator would then depend on the evaluation order. Here a draw is a
pure function of its indices: Philox (Salmon et al. 2011, numpy's
``np.random.Philox``) keyed by the seed, with the sample index and a stream number
(one per noise source) in the high words of its 256-bit counter. Draws advance the
low word, so different (index, stream) pairs never share random numbers, and the
same triple always gives the same numbers.
"""

from __future__ import annotations

import numpy as np

__all__ = ["gaussian_draw", "CAMERA_NOISE_STREAM"]

CAMERA_NOISE_STREAM = 0  # GeometricCamera's measurement noise; new sources take new numbers


def gaussian_draw(*, seed: int, stream: int, index: int, size: int) -> np.ndarray:
    """``size`` standard normal numbers that depend only on (seed, stream, index) >= 0."""
    for name, value in (("seed", seed), ("stream", stream), ("index", index)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
            raise ValueError(f"{name} must be an integer >= 0, got {value!r}")
    if not 0 <= seed < 2**128:
        raise ValueError(f"seed must be < 2**128, got {seed!r}")
    generator = np.random.Generator(np.random.Philox(key=seed, counter=[0, 0, index, stream]))
    return generator.standard_normal(size)
