"""The kinematic controllers compared in the paper, each a LeafSystem at T_h.

All four share one output, ``velocity_command`` = ẋ_rCont(k), optionally saturated,
and differ in the law and in the signals they read:

- ``proposed`` (Fig. 2, Eqs. 12–13):
  Der(z)·x̂_rRef(k) + K·(x̂_rRef(k) − x_r(k)), with x̂_rRef = x̂_t − Δx_Ref;
- ``corke`` (Fig. 1, Eqs. 19–20): Der(z)·x_t(k−d) + K·(Δx(k−d) − Δx_Ref(k));
- ``corke_predictive`` (Eq. 31): ẋ̂_t(k) + K·(Δx(k−d) − Δx_Ref(k));
- ``pd`` (Ref. [13], Eq. 23): K·e(k) + K_d·Der(z)·e(k), with e = x̂_rRef − x_r;

with Der(z) = (z − 1)/(T_h z) and x_t(k−d) = Δx(k−d) + x_r(k−d) rebuilt from the
delayed measurement (Corke's E(z) = 1 estimator with no prediction).

Timing: the command is direct feedthrough of its inputs, evaluated at t_k before
that instant's updates, so it is the step-k command; the robot's zero-order hold
samples it at t_k and applies it over [t_k, t_{k+1}). The controller's own state is
only Der(z)'s memory of the previous step, at rest before t = 0.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.systems.discrete_derivative import DiscreteDerivative
from vs_drake.validation import (
    check_axis_vector,
    check_optional_positive,
    check_period,
    check_size,
)

__all__ = [
    "KinematicController",
    "ProposedController",
    "CorkeController",
    "CorkePredictiveController",
    "PDController",
    "CONTROLLERS",
]


class KinematicController(LeafSystem):
    """Base class: a law u(k) = f(inputs, Der(z)·s(k)) at period T_h, saturated at ±limit.

    Subclasses name their inputs in ``input_names`` and implement :meth:`_command`;
    those with a Der(z) term also implement :meth:`_differentiated_signal`.

    Args:
        period_s: T_h (s).
        gain: K (1/s), a number or one per axis, >= 0.
        saturation_mps: |ẋ_rCont| limit (m/s) per axis, or None for no limit.
        size: number of axes m.
    """

    input_names: tuple[str, ...] = ()  # the signals the law reads, one port each
    uses_derivative = True

    def __init__(self, *, period_s: float, gain, saturation_mps=None, size: int = 1):
        super().__init__()
        self._period_s = check_period("period_s", period_s)
        self._size = check_size(size)
        self._gain = check_axis_vector("gain", gain, size, minimum=0.0)
        self._saturation = check_optional_positive("saturation_mps", saturation_mps)
        self._inputs = {
            name: self.DeclareVectorInputPort(name, self._size) for name in self.input_names
        }
        if self.uses_derivative:
            self._derivative = DiscreteDerivative(self, period_s=self._period_s, size=size)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)
        self._command_port = self.DeclareVectorOutputPort(
            "velocity_command", BasicVector(size), self._calc_command
        )

    @property
    def period_s(self) -> float:
        return self._period_s

    @property
    def gain(self) -> np.ndarray:
        return self._gain.copy()

    @property
    def saturation_mps(self) -> float | None:
        return self._saturation

    def _read(self, context, name: str) -> np.ndarray:
        return self._inputs[name].Eval(context)

    def _differentiated_signal(self, context) -> np.ndarray:
        raise NotImplementedError

    def _command(self, context, derivative: np.ndarray | None) -> np.ndarray:
        raise NotImplementedError

    def _calc_command(self, context, output):
        derivative = None
        if self.uses_derivative:
            derivative = self._derivative.derivative(context, self._differentiated_signal(context))
        command = self._command(context, derivative)
        if self._saturation is not None:
            command = np.clip(command, -self._saturation, self._saturation)
        output.SetFromVector(command)

    def _update(self, context, discrete_state):
        self._derivative.store(discrete_state, self._differentiated_signal(context))


class ProposedController(KinematicController):
    r"""The proposed scheme (Fig. 2, Eqs. 12–13).

    .. math::

        \hat x_{rRef}(k) = \hat x_t(k) - \Delta x_{Ref}(k), \qquad
        \dot x_{rCont}(k) = \mathrm{Der}(z)\,\hat x_{rRef}(k) + K\,(\hat x_{rRef}(k) - x_r(k))

    .. pydrake_system::

        name: ProposedController
        input_ports:
        - predicted_target_position
        - dx_ref
        - robot_position
        output_ports:
        - velocity_command
    """

    input_names = ("predicted_target_position", "dx_ref", "robot_position")

    def _differentiated_signal(self, context):
        return self._read(context, "predicted_target_position") - self._read(context, "dx_ref")

    def _command(self, context, derivative):
        robot_reference = self._differentiated_signal(context)
        return derivative + self._gain * (robot_reference - self._read(context, "robot_position"))


class CorkeController(KinematicController):
    r"""Corke and Good's scheme (Fig. 1, Eqs. 19–20), no prediction.

    .. math::

        x_t(k-d) = \Delta x(k-d) + x_r(k-d), \qquad
        \dot x_{rCont}(k) = \mathrm{Der}(z)\,x_t(k-d) + K\,(\Delta x(k-d) - \Delta x_{Ref}(k))

    .. pydrake_system::

        name: CorkeController
        input_ports:
        - delayed_measurement
        - delayed_target_position
        - dx_ref
        output_ports:
        - velocity_command
    """

    input_names = ("delayed_measurement", "delayed_target_position", "dx_ref")

    def _differentiated_signal(self, context):
        return self._read(context, "delayed_target_position")

    def _command(self, context, derivative):
        error = self._read(context, "delayed_measurement") - self._read(context, "dx_ref")
        return derivative + self._gain * error


class CorkePredictiveController(KinematicController):
    r"""Corke's law with the feedforward predicted d samples ahead (Eq. 31).

    .. math::

        \dot x_{rCont}(k) = \dot{\hat x}_t(k) + K\,(\Delta x(k-d) - \Delta x_{Ref}(k))

    .. pydrake_system::

        name: CorkePredictiveController
        input_ports:
        - delayed_measurement
        - predicted_target_velocity
        - dx_ref
        output_ports:
        - velocity_command
    """

    input_names = ("delayed_measurement", "predicted_target_velocity", "dx_ref")
    uses_derivative = False

    def _command(self, context, derivative):
        error = self._read(context, "delayed_measurement") - self._read(context, "dx_ref")
        return self._read(context, "predicted_target_velocity") + self._gain * error


class PDController(KinematicController):
    r"""The PD kinematic controller without feedforward of Ref. [13] (Eq. 23).

    .. math::

        e(k) = \hat x_{rRef}(k) - x_r(k), \qquad
        \dot x_{rCont}(k) = K\,e(k) + K_d\,\mathrm{Der}(z)\,e(k)

    .. pydrake_system::

        name: PDController
        input_ports:
        - predicted_target_position
        - dx_ref
        - robot_position
        output_ports:
        - velocity_command

    Args:
        derivative_gain: K_d (dimensionless), a number or one per axis, >= 0.
        (other arguments as :class:`KinematicController`)
    """

    input_names = ("predicted_target_position", "dx_ref", "robot_position")

    def __init__(self, *, derivative_gain=0.0, **kwargs):
        super().__init__(**kwargs)
        self._derivative_gain = check_axis_vector(
            "derivative_gain", derivative_gain, self._size, minimum=0.0
        )

    def _differentiated_signal(self, context):
        robot_reference = self._read(context, "predicted_target_position") - self._read(
            context, "dx_ref"
        )
        return robot_reference - self._read(context, "robot_position")

    def _command(self, context, derivative):
        error = self._differentiated_signal(context)
        return self._gain * error + self._derivative_gain * derivative


CONTROLLERS: dict[str, type[KinematicController]] = {
    "proposed": ProposedController,
    "corke": CorkeController,
    "corke_predictive": CorkePredictiveController,
    "pd": PDController,
}
