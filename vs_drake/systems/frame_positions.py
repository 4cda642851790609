"""FramePositions: world positions of named bodies, read from a plant's body poses."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

__all__ = ["FramePositions"]


class FramePositions(LeafSystem):
    r"""One output per body: the selected world coordinates of its origin, p_W[axes].

    Used as the geometric camera of Section 6 before the vision chain exists: the
    camera's optical centre and the marker's centre in world X–Y, from which
    Δx = x_t − x_r follows (:class:`~vs_drake.systems.geometric_camera.GeometricCamera`).
    Direct feedthrough of the plant's ``body_poses`` output.

    .. pydrake_system::

        name: FramePositions
        input_ports:
        - body_poses
        output_ports:
        - <body name>_position (one per body)

    Args:
        plant: the finalized MultibodyPlant whose ``body_poses`` port feeds this system.
        bodies: {output name: body name (or body)}, e.g. {"camera": "camera_optical"}.
        axes: world coordinates to output (0 = x, 1 = y, 2 = z).
    """

    def __init__(self, *, plant, bodies: dict, axes: Sequence[int] = (0, 1)):
        super().__init__()
        if not plant.is_finalized():
            raise ValueError("plant must be finalized before FramePositions is built")
        axes = list(axes)
        if not axes or any(a not in (0, 1, 2) for a in axes):
            raise ValueError(f"axes must be a non-empty list of 0, 1, 2, got {axes!r}")
        self._axes = axes
        self._poses_port = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()])
        )
        self._ports = {}
        for name, body in bodies.items():
            if isinstance(body, str):
                if not plant.HasBodyNamed(body):
                    raise ValueError(f"bodies: the plant has no body named {body!r}")
                body = plant.GetBodyByName(body)
            index = int(body.index())
            self._ports[name] = self.DeclareVectorOutputPort(
                f"{name}_position",
                BasicVector(len(axes)),
                lambda context, output, index=index: output.SetFromVector(
                    np.asarray(self._poses_port.Eval(context)[index].translation())[self._axes]
                ),
            )
