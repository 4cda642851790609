"""CameraDelay: the vision system's latency V(z) = k_v·z^-d (Figs. 1 and 2)."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_period, check_size

__all__ = ["CameraDelay"]


class CameraDelay(LeafSystem):
    r"""Samples a camera measurement every T_h and releases it d samples later.

    Difference equations, at the kinematic instants t_k = k·T_h:

    .. math::

        \Delta x_{out}(k) = k_v\,\Delta x(k-d), \qquad
        x_{r,out}(k) = x_r(k-d), \qquad v_{out}(k) = v(k-d)

    i.e. V(z) = k_v z^{-d} of the paper (Section 2), applied together to the
    measurement Δx, to the robot position at the instant the image was taken
    (Fig. 1's z^-d block on x_r, from which x_t(k−d) = Δx(k−d) + x_r(k−d) is
    rebuilt) and to the measurement's ``valid`` flag.

    Timing: every output evaluated at t_k *before* that instant's update is the
    step-k value above, so a controller sampling at t_k sees exactly d samples of
    delay, not d + 1. The history is held in discrete state; d = 0 is a pure
    feedthrough. Signals are at rest before t = 0 (the first sample fills the whole
    history), so until sample 0 has come through the delay the outputs equal the
    sample taken at t = 0.

    .. pydrake_system::

        name: CameraDelay
        input_ports:
        - measurement
        - robot_position
        - valid
        output_ports:
        - delayed_measurement
        - delayed_robot_position
        - delayed_valid

    Args:
        period_s: T_h, the camera period (s).
        delay_steps: d >= 0, the latency in camera periods.
        gain: k_v, applied to the delayed measurement only.
        size: number of axes m.
    """

    def __init__(self, *, period_s: float, delay_steps: int, gain: float = 1.0, size: int = 1):
        super().__init__()
        check_period("period_s", period_s)
        if isinstance(delay_steps, bool) or not isinstance(delay_steps, int) or delay_steps < 0:
            raise ValueError(f"delay_steps must be an integer >= 0, got {delay_steps!r}")
        if not (isinstance(gain, int | float) and math.isfinite(gain)):
            raise ValueError(f"gain must be a finite number, got {gain!r}")
        check_size(size)
        self._period_s = float(period_s)
        self._delay_steps = delay_steps
        self._gain = float(gain)
        self._size = size
        sample_size = 2 * size + 1  # [Δx, x_r, valid]

        self._measurement_port = self.DeclareVectorInputPort("measurement", size)
        self._robot_port = self.DeclareVectorInputPort("robot_position", size)
        self._valid_port = self.DeclareVectorInputPort("valid", 1)

        if delay_steps > 0:
            self._history = self.DeclareDiscreteState(delay_steps * sample_size)
            self._started = self.DeclareDiscreteState(1)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)

        slices = {
            "delayed_measurement": slice(0, size),
            "delayed_robot_position": slice(size, 2 * size),
            "delayed_valid": slice(2 * size, 2 * size + 1),
        }
        ports = {}
        for name, part in slices.items():
            ports[name] = self.DeclareVectorOutputPort(
                name,
                BasicVector(part.stop - part.start),
                lambda context, output, part=part: output.SetFromVector(
                    self._delayed_sample(context)[part]
                ),
            )
        self._delayed_measurement_port = ports["delayed_measurement"]
        self._delayed_robot_port = ports["delayed_robot_position"]
        self._delayed_valid_port = ports["delayed_valid"]

    @property
    def delay_steps(self) -> int:
        return self._delay_steps

    @property
    def period_s(self) -> float:
        return self._period_s

    def _current_sample(self, context) -> np.ndarray:
        return np.concatenate(
            [
                self._measurement_port.Eval(context),
                self._robot_port.Eval(context),
                self._valid_port.Eval(context),
            ]
        )

    def _delayed_sample(self, context) -> np.ndarray:
        if self._delay_steps == 0 or not context.get_discrete_state(self._started).get_value()[0]:
            sample = self._current_sample(context)
        else:
            history = context.get_discrete_state(self._history).get_value()
            sample = history[-(2 * self._size + 1) :].copy()  # the oldest slot, Δx(k−d)
        sample[: self._size] *= self._gain
        return sample

    def _update(self, context, discrete_state):
        sample = self._current_sample(context)
        if context.get_discrete_state(self._started).get_value()[0]:
            history = context.get_discrete_state(self._history).get_value()
            shifted = np.concatenate([sample, history[: -sample.size]])
        else:
            shifted = np.tile(sample, self._delay_steps)  # at rest before t = 0
        discrete_state.set_value(self._history, shifted)
        discrete_state.set_value(self._started, [1.0])
