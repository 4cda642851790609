"""FramePositions: world positions of named frames, read from a plant's body poses."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

__all__ = ["FramePositions"]


class FramePositions(LeafSystem):
    r"""One output per frame F: the selected world coordinates of its origin.

    .. math::

        p_{WF} = X_{WB}\,p_{BF}, \qquad \text{output} = p_{WF}[\text{axes}]

    with X_WB the pose of F's body from the plant's ``body_poses`` output and p_BF the
    frame's fixed offset. Used as the geometric camera of Section 6: the camera's
    optical centre and the marker's centre in world X–Y, from which Δx = x_t − x_r
    follows (:class:`~vs_drake.systems.geometric_camera.GeometricCamera`). Direct
    feedthrough.

    .. pydrake_system::

        name: FramePositions
        input_ports:
        - body_poses
        output_ports:
        - <name>_position (one per frame)

    Args:
        plant: the finalized MultibodyPlant whose ``body_poses`` port feeds this system.
        frames: {output name: frame name}, e.g. {"camera": "camera_optical"}.
        axes: world coordinates to output (0 = x, 1 = y, 2 = z).
    """

    def __init__(self, *, plant, frames: dict, axes: Sequence[int] = (0, 1)):
        super().__init__()
        if not plant.is_finalized():
            raise ValueError("plant must be finalized before FramePositions is built")
        axes = list(axes)
        if not axes or any(a not in (0, 1, 2) for a in axes):
            raise ValueError(f"axes must be a non-empty list of 0, 1, 2, got {axes!r}")
        if not frames:
            raise ValueError("frames must name at least one frame")
        self._axes = axes
        self._poses_port = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()])
        )
        for name, frame_name in frames.items():
            if not plant.HasFrameNamed(frame_name):
                raise ValueError(f"frames: the plant has no frame named {frame_name!r}")
            frame = plant.GetFrameByName(frame_name)
            body_index = int(frame.body().index())
            offset = frame.GetFixedPoseInBodyFrame().translation()
            self.DeclareVectorOutputPort(
                f"{name}_position",
                BasicVector(len(axes)),
                lambda context, output, b=body_index, p=offset: output.SetFromVector(
                    np.asarray(self._poses_port.Eval(context)[b].multiply(p))[self._axes]
                ),
            )
