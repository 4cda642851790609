"""TargetPredictor: the port interface of every predictor E(z) (Fig. 2)."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_period, check_size

__all__ = ["TargetPredictor"]


class TargetPredictor(LeafSystem):
    r"""Base class: predicts the target d samples ahead of the newest measurement.

    Inputs, at the kinematic instants t_k = k·T_h:

    - ``delayed_target_position``: x_t(k−d) = Δx(k−d) + x_r(k−d), rebuilt from the
      delayed camera measurement and the robot position when the image was taken;
    - ``measurement_valid``: 1 when that measurement saw the target, else 0.

    Outputs, for the *current* step k:

    - ``predicted_target_position``: x̂_t(k);
    - ``predicted_target_velocity``: the estimate of ẋ_t(k);
    - ``prediction_variance``: the predictor's variance of x̂_t(k) (0 when it has none).

    Every output evaluated at t_k before that instant's update is the step-k value,
    so the kinematic controller sees no delay beyond the camera's d.

    Subclasses declare their state and update at ``period_s`` and implement
    ``_calc_position``, ``_calc_velocity`` and ``_calc_variance``. A subclass whose
    docstring has no ``.. pydrake_system::`` block (its ports are exactly these) gets
    this block, under its own name, appended by :meth:`__init_subclass__`: one source
    for the interface's port list.

    .. pydrake_system::

        name: TargetPredictor
        input_ports:
        - delayed_target_position
        - measurement_valid
        output_ports:
        - predicted_target_position
        - predicted_target_velocity
        - prediction_variance
    """

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.__doc__ and ".. pydrake_system::" not in cls.__doc__:
            block = TargetPredictor.__doc__[
                TargetPredictor.__doc__.index("    .. pydrake_system::") :
            ]
            cls.__doc__ = (
                cls.__doc__.rstrip()
                + "\n\n"
                + block.replace("name: TargetPredictor", f"name: {cls.__name__}")
            )

    def __init__(self, *, period_s: float, size: int = 1):
        super().__init__()
        self._period_s = check_period("period_s", period_s)
        self._size = check_size(size)
        self._delayed_target_port = self.DeclareVectorInputPort("delayed_target_position", size)
        self._valid_port = self.DeclareVectorInputPort("measurement_valid", 1)
        self._position_port = self.DeclareVectorOutputPort(
            "predicted_target_position", BasicVector(size), self._calc_position
        )
        self._velocity_port = self.DeclareVectorOutputPort(
            "predicted_target_velocity", BasicVector(size), self._calc_velocity
        )
        self._variance_port = self.DeclareVectorOutputPort(
            "prediction_variance", BasicVector(size), self._calc_variance
        )

    @property
    def period_s(self) -> float:
        return self._period_s

    @property
    def size(self) -> int:
        return self._size

    def _calc_position(self, context, output):
        raise NotImplementedError

    def _calc_velocity(self, context, output):
        raise NotImplementedError

    def _calc_variance(self, context, output):
        raise NotImplementedError
