"""SyntheticCamera: the turntable as the camera sees it, drawn with OpenCV (no GL)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import Cylinder, Role
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem
from pydrake.systems.sensors import CameraInfo, ImageRgba8U

__all__ = ["SyntheticCamera", "Disc", "discs_of_body"]

_SUBPIXEL_BITS = 4  # OpenCV draws with 1/16-pixel precision


@dataclass(frozen=True)
class Disc:
    """A flat circular face: centre and normal in its body's frame, radius, colour."""

    body_index: int
    center_B: np.ndarray  # m
    radius_m: float
    rgba: tuple[int, int, int, int]


def discs_of_body(plant, scene_graph, body) -> list[Disc]:
    """The top faces of ``body``'s perception cylinders whose axis is the body's z."""
    inspector = scene_graph.model_inspector()
    frame_id = plant.GetBodyFrameIdOrThrow(body.index())
    discs = []
    for geometry in inspector.GetGeometries(frame_id, Role.kPerception):
        shape = inspector.GetShape(geometry)
        if not isinstance(shape, Cylinder):
            continue
        X_BG = inspector.GetPoseInFrame(geometry)
        if not np.allclose(X_BG.rotation().matrix()[:, 2], [0, 0, 1]):
            continue
        properties = inspector.GetPerceptionProperties(geometry)
        colour = properties.GetPropertyOrDefault("phong", "diffuse", None)
        if colour is None:
            continue
        rgba = tuple(int(round(255 * c)) for c in (colour.r(), colour.g(), colour.b(), colour.a()))
        top = X_BG.multiply([0.0, 0.0, shape.length() / 2])
        discs.append(Disc(int(body.index()), np.asarray(top), shape.radius(), rgba))
    return discs


class SyntheticCamera(LeafSystem):
    r"""Draws flat discs (the turntable and its marker) through a pinhole camera.

    For a disc of radius R centred at p_C = (X, Y, Z) in the camera frame (Drake's
    convention: +Z forward, +X right, +Y down), with the disc facing the camera:

    .. math::

        u = f_x X / Z + c_u, \qquad v = f_y Y / Z + c_v, \qquad r = f_x R / Z

    drawn anti-aliased at 1/16-pixel precision, farthest first, over a uniform
    background — the picture RenderEngineVtk renders of the same scene (the turntable
    faces the camera in the experiment), at a fraction of the cost and with no GL.
    (c_u, c_v) is the CameraInfo principal point, which Drake measures from the image's
    corner; OpenCV draws with pixel (i, j) centred at (i, j), so u and v above are
    shifted by −1/2 before drawing (see :mod:`vs_drake.vision`).

    .. pydrake_system::

        name: SyntheticCamera
        input_ports:
        - body_poses
        output_ports:
        - color_image

    Args:
        intrinsics: a CameraInfo.
        camera_body_index, X_BC: the camera's body and its pose in that body.
        discs: what to draw (:func:`discs_of_body`).
        background_rgba: the clear colour.
    """

    def __init__(
        self,
        *,
        intrinsics: CameraInfo,
        camera_body_index: int,
        X_BC: RigidTransform,
        discs: list[Disc],
        background_rgba=(204, 229, 255, 255),
    ):
        super().__init__()
        if not discs:
            raise ValueError("discs must list at least one disc to draw")
        self._info = intrinsics
        self._camera_body = int(camera_body_index)
        self._X_BC = X_BC
        self._discs = list(discs)
        self._background = np.empty((intrinsics.height(), intrinsics.width(), 4), np.uint8)
        self._background[:] = background_rgba
        self._poses_port = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()])
        )
        self._image_port = self.DeclareAbstractOutputPort(
            "color_image",
            lambda: AbstractValue.Make(ImageRgba8U(intrinsics.width(), intrinsics.height())),
            self._draw,
        )

    def project(self, poses, disc: Disc, X_CW: RigidTransform | None = None):
        """(u, v, r, Z) of a disc for the given body poses (``X_CW``: the world in the
        camera frame, if already computed for these poses)."""
        if X_CW is None:
            X_CW = poses[self._camera_body].multiply(self._X_BC).inverse()
        p_C = X_CW.multiply(poses[disc.body_index].multiply(disc.center_B))
        depth = float(p_C[2])
        info = self._info
        # Pixel-centre coordinates: Drake's principal point is measured from the corner.
        u = info.focal_x() * p_C[0] / depth + info.center_x() - 0.5
        v = info.focal_y() * p_C[1] / depth + info.center_y() - 0.5
        return u, v, info.focal_x() * disc.radius_m / depth, depth

    def _draw(self, context, value):
        poses = self._poses_port.Eval(context)
        image = value.get_mutable_value()
        pixels = image.mutable_data
        np.copyto(pixels, self._background)
        X_CW = poses[self._camera_body].multiply(self._X_BC).inverse()  # once per image
        projected = [(self.project(poses, disc, X_CW), disc.rgba) for disc in self._discs]
        scale = 1 << _SUBPIXEL_BITS
        for (u, v, radius, depth), rgba in sorted(projected, key=lambda item: -item[0][3]):
            if depth <= 0:
                continue  # behind the camera
            cv2.circle(
                pixels,
                (int(round(u * scale)), int(round(v * scale))),
                int(round(radius * scale)),
                rgba,
                thickness=-1,
                lineType=cv2.LINE_AA,
                shift=_SUBPIXEL_BITS,
            )
