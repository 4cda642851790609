"""GeometricCamera: the camera as the relative position Δx = x_t − x_r, optionally noisy."""

from __future__ import annotations

import math

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.noise import CAMERA_NOISE_STREAM, gaussian_draw
from vs_drake.validation import check_period, check_size

__all__ = ["GeometricCamera"]


class GeometricCamera(LeafSystem):
    r"""Measures Δx = x_t − x_r (plus optional seeded noise); always reports the target seen.

    This is the paper's vision system before its delay (Fig. 1/2: the camera
    observes the difference between target and robot, V(z) = k_v·z^-d follows in
    :class:`~vs_drake.systems.camera_delay.CameraDelay`). It is direct feedthrough:
    the value at a sample instant t_k is

    .. math::

        Δx_{meas}(k) = x_t(k) - x_r(k) + σ\,n(k), \qquad n(k) \sim N(0, I)

    with n(k) a pure function of (seed, k) (:func:`vs_drake.noise.gaussian_draw`), so
    the output is the same however often Drake evaluates it, and a scenario with the
    same seed gives the same numbers. The sample index of time t is
    k = ⌊t/T_h + 10⁻⁶⌋ (the frame taken at or before t; robust to t = fl(k·T_h)).
    With σ = 0 (the default) the measurement is exact and ``period_s`` is not needed.

    .. pydrake_system::

        name: GeometricCamera
        input_ports:
        - target_position
        - robot_position
        output_ports:
        - measurement
        - valid

    Args:
        size: number of axes m.
        noise_std_m: σ (m) >= 0, the std of the noise on each axis of Δx.
        seed: the noise's seed, an integer in [0, 2**128).
        period_s: T_h (s), the camera period; required when noise_std_m > 0.
    """

    def __init__(
        self,
        *,
        size: int = 1,
        noise_std_m: float = 0.0,
        seed: int = 0,
        period_s: float | None = None,
    ):
        super().__init__()
        check_size(size)
        if not (
            isinstance(noise_std_m, int | float)
            and not isinstance(noise_std_m, bool)
            and math.isfinite(noise_std_m)
            and noise_std_m >= 0
        ):
            raise ValueError(f"noise_std_m must be a finite number >= 0, got {noise_std_m!r}")
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**128:
            raise ValueError(f"seed must be an integer in [0, 2**128), got {seed!r}")
        if noise_std_m > 0 and period_s is None:
            raise ValueError(f"period_s must be given when noise_std_m > 0, got {period_s!r}")
        self._size = size
        self._noise_std = float(noise_std_m)
        self._seed = seed
        self._period_s = None if period_s is None else check_period("period_s", period_s)
        self._target_port = self.DeclareVectorInputPort("target_position", size)
        self._robot_port = self.DeclareVectorInputPort("robot_position", size)
        self._measurement_port = self.DeclareVectorOutputPort(
            "measurement", BasicVector(size), self._calc_measurement
        )
        self._valid_port = self.DeclareVectorOutputPort(
            "valid",
            BasicVector(1),
            lambda context, output: output.SetAtIndex(0, 1.0),
            prerequisites_of_calc={self.nothing_ticket()},
        )

    @property
    def noise_std_m(self) -> float:
        return self._noise_std

    @property
    def seed(self) -> int:
        return self._seed

    def sample_index(self, time_s: float) -> int:
        """k, the frame taken at or before ``time_s`` (needs period_s)."""
        return math.floor(time_s / self._period_s + 1e-6)

    def noise(self, index: int):
        """σ·n(k), the noise added to sample ``index``."""
        return self._noise_std * gaussian_draw(
            seed=self._seed, stream=CAMERA_NOISE_STREAM, index=index, size=self._size
        )

    def _calc_measurement(self, context, output):
        relative = self._target_port.Eval(context) - self._robot_port.Eval(context)
        if self._noise_std > 0.0:
            relative = relative + self.noise(self.sample_index(context.get_time()))
        output.SetFromVector(relative)
