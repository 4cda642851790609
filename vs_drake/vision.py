"""The eye-in-hand camera of Section 6: rendered (Drake RgbdSensor) or synthetic (OpenCV).

Both cameras sit on the gantry's ``camera_optical`` frame (looking down, its image
plane parallel to the turntable) with the same pinhole intrinsics: W×H pixels, focal
length f pixels, principal point at the image centre, so that a point on the
turntable plane, at distance h below the camera, is imaged at s = f/h pixels per
metre — 400 px/m with the defaults (f = 400 px, h = 1 m; Section 6.2). The blob
detector converts pixels to metres with that s.

Pixel conventions (the half pixel that bites): Drake's CameraInfo measures the
principal point (c_x, c_y) from the top-left *corner* of the image, pixel (i, j)
covering [i, i + 1) × [j, j + 1) (OpenGL's window coordinates) — the renderer puts a
point at u_corner = f·X/Z + c_x. OpenCV's moments, and our pixel coordinates, put the
*centre* of pixel (i, j) at (i, j): u = u_corner − 1/2. We therefore set
(c_x, c_y) = (W/2, H/2), the geometric centre, which is ((W − 1)/2, (H − 1)/2) in
pixel-centre coordinates. (Drake's field-of-view constructor uses W/2 − 1/2, which
is half a pixel off centre in its own convention.)

``camera: rendered`` renders with RenderEngineVtk (EGL, headless) or, with
``vision.render_engine: gl``, RenderEngineGl (GLX: an X display, Xvfb when headless;
no anti-aliasing pass, about 3× faster on Mesa's software renderer); ``camera:
synthetic`` draws the turntable's discs with OpenCV from the same projection, for speed
and for machines without EGL; ``camera: geometric`` (no image) measures Δx exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    MakeRenderEngineGl,
    MakeRenderEngineVtk,
    RenderCameraCore,
    RenderEngineGlParams,
    RenderEngineVtkParams,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import OutputPort
from pydrake.systems.sensors import CameraInfo, RgbdSensor

from vs_drake.systems.blob_detector import BlobDetector
from vs_drake.systems.synthetic_camera import SyntheticCamera, discs_of_body
from vs_drake.virtual_display import DisplayUnavailableError, ensure_display

__all__ = [
    "CameraModel",
    "RenderingUnavailableError",
    "add_camera",
    "camera_intrinsics",
    "principal_point_px",
    "project_point",
]

RENDERER_NAME = "renderer"
BACKGROUND_RGBA = (204, 229, 255, 255)  # the default clear colour of both render engines


class RenderingUnavailableError(RuntimeError):
    """The rendered camera could not start a renderer on this machine."""


@dataclass
class CameraModel:
    image: OutputPort  # ImageRgba8U, the image taken at each evaluation time
    detector: BlobDetector
    intrinsics: CameraInfo
    scale_px_per_m: float  # on the turntable plane


def camera_intrinsics(options) -> CameraInfo:
    """W×H, focal f, principal point at the image centre (W/2, H/2) in Drake's convention."""
    width, height, focal = options.width_px, options.height_px, options.focal_px
    return CameraInfo(
        width=width,
        height=height,
        focal_x=focal,
        focal_y=focal,
        center_x=width / 2,
        center_y=height / 2,
    )


def principal_point_px(intrinsics: CameraInfo) -> tuple[float, float]:
    """The principal point in pixel-centre coordinates (OpenCV's, the detector's)."""
    return intrinsics.center_x() - 0.5, intrinsics.center_y() - 0.5


def add_camera(builder, hardware, scenario) -> CameraModel:
    """Adds the scenario's camera (rendered or synthetic) and the blob detector."""
    vision = scenario.vision
    plant = hardware.plant
    options = scenario.cartesian
    camera_frame = plant.GetFrameByName(options.camera_frame)
    X_BC = camera_frame.GetFixedPoseInBodyFrame()
    intrinsics = camera_intrinsics(vision)
    if scenario.camera == "rendered":
        image = _add_rendered_camera(builder, hardware, camera_frame, X_BC, intrinsics, vision)
    else:
        marker_body = plant.GetFrameByName(options.marker_frame).body()
        synthetic = builder.AddNamedSystem(
            "camera",
            SyntheticCamera(
                intrinsics=intrinsics,
                camera_body_index=int(camera_frame.body().index()),
                X_BC=X_BC,
                discs=discs_of_body(plant, hardware.scene_graph, marker_body),
                background_rgba=BACKGROUND_RGBA,
            ),
        )
        builder.Connect(plant.get_body_poses_output_port(), synthetic.get_input_port())
        image = synthetic.get_output_port()

    scale = vision.focal_px / _height_above_turntable(plant, options)
    detector = builder.AddNamedSystem(
        "blob_detector",
        BlobDetector(
            period_s=scenario.periods().kinematic_s,
            principal_point_px=principal_point_px(intrinsics),
            scale_px_per_m=scale,
            min_area_px=vision.min_area_px,
            pixel_noise_std_px=vision.pixel_noise_std_px,
            frame_drop_probability=vision.frame_drop_probability,
            occlusions_s=vision.occlusions_s,
            seed=scenario.seed,
        ),
    )
    builder.Connect(image, detector.get_input_port())
    return CameraModel(image=image, detector=detector, intrinsics=intrinsics, scale_px_per_m=scale)


def _height_above_turntable(plant, options) -> float:
    """Camera optical centre above the marker's plane at the default configuration (m)."""
    context = plant.CreateDefaultContext()
    camera = plant.GetFrameByName(options.camera_frame).CalcPoseInWorld(context).translation()
    marker = plant.GetFrameByName(options.marker_frame).CalcPoseInWorld(context).translation()
    return float(camera[2] - marker[2])


def _add_rendered_camera(builder, hardware, camera_frame, X_BC, intrinsics, vision):
    _add_renderer(hardware.scene_graph, vision)
    core = RenderCameraCore(RENDERER_NAME, intrinsics, ClippingRange(0.05, 10.0), RigidTransform())
    sensor = builder.AddNamedSystem(
        "camera",
        RgbdSensor(
            hardware.plant.GetBodyFrameIdOrThrow(camera_frame.body().index()),
            X_BC,
            ColorRenderCamera(core, False),
            DepthRenderCamera(core, DepthRange(0.06, 9.0)),
        ),
    )
    builder.Connect(hardware.scene_graph.get_query_output_port(), sensor.query_object_input_port())
    return sensor.color_image_output_port()


# The render engine kind this process has started: EGL (VTK) and GLX (RenderEngineGl)
# contexts do not mix in one process (the second one crashes or fails every frame).
_engine_in_process: list[str] = []


def _add_renderer(scene_graph, vision) -> None:
    """RenderEngineVtk (EGL or GLX) or RenderEngineGl, or a one-line error saying why not."""
    kind = "RenderEngineGl" if vision.render_engine == "gl" else "RenderEngineVtk"
    if _engine_in_process and _engine_in_process[0] != kind:
        raise RenderingUnavailableError(
            f"camera: rendered: this process already renders with {_engine_in_process[0]},"
            f" and {kind} cannot share a process with it: use one render engine per process"
        )
    _add_engine(scene_graph, vision)
    _engine_in_process[:] = [kind]


def _add_engine(scene_graph, vision) -> None:
    if vision.render_engine == "gl":
        name = "RenderEngineGl"
        advice = "it renders through an X display, or use --set vision.render_engine=vtk"
    else:
        name = f"a {vision.render_backend} renderer"
        advice = "headless rendering needs EGL with Mesa (Debian: apt-get install libegl1"
        advice += " libgl1-mesa-dri), or use --set camera=synthetic"
    try:
        if vision.render_engine == "gl":
            ensure_display()
            engine = MakeRenderEngineGl(RenderEngineGlParams())
        else:
            params = RenderEngineVtkParams()
            params.backend = vision.render_backend
            engine = MakeRenderEngineVtk(params)
        scene_graph.AddRenderer(RENDERER_NAME, engine)
    except (DisplayUnavailableError, RuntimeError) as error:
        reason = str(error).strip().splitlines()[0]
        raise RenderingUnavailableError(
            f"camera: rendered could not start {name} ({reason}); {advice}"
        ) from None


def project_point(X_WC: RigidTransform, p_W, intrinsics: CameraInfo) -> np.ndarray:
    """Pinhole projection (u, v), in pixel-centre coordinates, of a world point."""
    p_C = X_WC.inverse().multiply(np.asarray(p_W, dtype=float))
    c_u, c_v = principal_point_px(intrinsics)
    return np.array(
        [
            intrinsics.focal_x() * p_C[0] / p_C[2] + c_u,
            intrinsics.focal_y() * p_C[1] / p_C[2] + c_v,
        ]
    )


def annotate_frame(frame) -> np.ndarray:
    """A BGR copy of a :class:`~vs_drake.systems.frame_tap.CameraFrame` for people to look at:
    the detected centroid as a green cross, the marker's true position as a yellow
    circle, and the time and detection status."""
    import cv2

    image = cv2.cvtColor(frame.rgba, cv2.COLOR_RGBA2BGR)
    true_u, true_v = frame.true_px
    if np.isfinite(true_u) and np.isfinite(true_v):
        centre = (int(round(true_u)), int(round(true_v)))
        cv2.circle(image, centre, 16, (0, 220, 255), 2, cv2.LINE_AA)
    if frame.valid:
        u, v = frame.centroid_px
        cv2.drawMarker(
            image,
            (int(round(u)), int(round(v))),
            (0, 200, 0),
            cv2.MARKER_CROSS,
            14,
            1,
            cv2.LINE_AA,
        )
    status = "marker found" if frame.valid else "marker LOST"
    label = f"t = {frame.time_s:6.2f} s  frame {frame.index}  {status}"
    cv2.putText(image, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    return image
