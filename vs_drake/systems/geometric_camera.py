"""GeometricCamera: the camera as the exact relative position Δx = x_t − x_r."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_size

__all__ = ["GeometricCamera"]


class GeometricCamera(LeafSystem):
    r"""Measures Δx = x_t − x_r exactly and always reports the target as seen.

    This is the paper's vision system before its delay (Fig. 1/2: the camera
    observes the difference between target and robot, V(z) = k_v·z^-d follows in
    :class:`~vs_drake.systems.camera_delay.CameraDelay`). It is direct feedthrough:
    the value at a sample instant t_k is Δx(k).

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
    """

    def __init__(self, *, size: int = 1):
        super().__init__()
        check_size(size)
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

    def _calc_measurement(self, context, output):
        output.SetFromVector(self._target_port.Eval(context) - self._robot_port.Eval(context))
