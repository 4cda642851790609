"""BlobDetector: the colour-blob tracker of Section 6.1, image in, Δx (m) out."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer
from pydrake.systems.sensors import ImageRgba8U

from vs_drake.validation import check_period

__all__ = ["BlobDetector", "Detection", "detect_blob", "HsvRange", "RED_MARKER"]


@dataclass(frozen=True)
class HsvRange:
    """OpenCV HSV bounds (H in [0, 180), S, V in [0, 255]); hue may wrap through 0."""

    hue: tuple[int, int]  # (low, high); low > high wraps, e.g. (170, 10) for red
    saturation: tuple[int, int] = (100, 255)
    value: tuple[int, int] = (80, 255)


RED_MARKER = HsvRange(hue=(170, 10))


@dataclass(frozen=True)
class Detection:
    """The largest blob of the colour: centroid (px, pixel centres at integers), area (px)."""

    found: bool
    u: float = math.nan  # column
    v: float = math.nan  # row
    area: float = 0.0
    box: tuple[int, int, int, int] = (0, 0, 0, 0)  # u0, v0, u1, v1 (exclusive)


def detect_blob(
    rgb: np.ndarray,
    colour: HsvRange = RED_MARKER,
    *,
    min_area_px: float = 20.0,
    window: tuple[int, int, int, int] | None = None,
) -> Detection | None:
    """Segments ``colour`` in HSV, opens the mask (3×3), returns the largest blob's moments.

    ``rgb`` is an H×W×3 (or ×4, alpha ignored) uint8 array. The centroid is
    m10/m00, m01/m00 of the blob's binary mask, with pixel (i, j) centred at (i, j)
    (OpenCV's convention; see :mod:`vs_drake.vision` for Drake's).

    ``window`` = (u0, v0, u1, v1) searches only columns u0…u1−1 and rows v0…v1−1 (a
    tracking window); if the blob found there touches a window edge that is not an
    image edge it may extend beyond it, and None is returned so the caller can search
    the whole image.
    """
    if rgb.ndim != 3 or rgb.shape[2] not in (3, 4) or rgb.dtype != np.uint8:
        raise ValueError(f"image must be H×W×3 or ×4 uint8, got {rgb.shape} {rgb.dtype}")
    if window is not None:
        height, width = rgb.shape[:2]
        u0, v0 = max(0, window[0]), max(0, window[1])
        u1, v1 = min(width, window[2]), min(height, window[3])
        found = detect_blob(rgb[v0:v1, u0:u1], colour, min_area_px=min_area_px)
        if found.found:
            left, top, right, bottom = found.box
            cut = (
                left == 0 < u0,
                top == 0 < v0,
                right == u1 - u0 < width - u0,
                bottom == v1 - v0 < height - v0,
            )
            if any(cut):
                return None
            return Detection(
                True,
                u0 + found.u,
                v0 + found.v,
                found.area,
                (u0 + left, v0 + top, u0 + right, v0 + bottom),
            )
        return found
    if rgb.shape[2] == 4:
        rgb = cv2.cvtColor(rgb, cv2.COLOR_RGBA2RGB)
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
    (s_low, s_high), (v_low, v_high) = colour.saturation, colour.value
    low, high = colour.hue
    if low <= high:
        mask = cv2.inRange(hsv, (low, s_low, v_low), (high, s_high, v_high))
    else:
        mask = cv2.inRange(hsv, (low, s_low, v_low), (179, s_high, v_high)) | cv2.inRange(
            hsv, (0, s_low, v_low), (high, s_high, v_high)
        )
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, _KERNEL)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return Detection(False)
    largest = max(contours, key=cv2.contourArea)
    x, y, w, h = cv2.boundingRect(largest)
    # Pixel moments of the blob's own pixels (not the polygon's): draw it alone in its box.
    blob = np.zeros((h, w), np.uint8)
    cv2.drawContours(blob, [largest - (x, y)], 0, 1, thickness=cv2.FILLED)
    blob &= mask[y : y + h, x : x + w] > 0
    moments = cv2.moments(blob, binaryImage=True)
    if moments["m00"] < min_area_px:
        return Detection(False)
    return Detection(
        True,
        x + moments["m10"] / moments["m00"],
        y + moments["m01"] / moments["m00"],
        moments["m00"],
        (x, y, x + w, y + h),
    )


_KERNEL = np.ones((3, 3), np.uint8)


class BlobDetector(LeafSystem):
    r"""Finds the marker in each camera image and measures Δx in metres (Section 6.1).

    At every t_k = k·T_h, from the image taken at t_k:

    .. math::

        \Delta x_X = (u - c_u)/s, \qquad \Delta x_Y = -(v - c_v)/s

    with (u, v) the largest blob's centroid (:func:`detect_blob`), (c_u, c_v) the
    principal point, s the calibrated scale (px/m on the turntable plane), and the minus
    sign because image rows grow towards world −Y (the camera looks down, its +X along
    world X). The outputs at t_k, before that instant's update, are those of image k:
    the :class:`~vs_drake.systems.camera_delay.CameraDelay` downstream then counts d
    frames of acquisition + processing.

    Search: with ``search_window_px`` = w > 0 each image is first searched in the
    (2w + 1)-pixel square around the previous frame's centroid (a tracking window, as
    real-time trackers do; 25× less work at 640×480), and in the whole image when the
    window holds no blob or its blob touches the window's edge; w = 0 searches the
    whole image every frame. With one marker in view both give the same centroid.

    Real-world effects, seeded and off by default, drawn from (seed, k) so that a run
    is reproducible: Gaussian noise of ``pixel_noise_std_px`` on the centroid; each
    frame dropped with ``frame_drop_probability``; frames within ``occlusions_s``
    windows [(t_start, t_end), …] lost. When the marker is not found (dropped, hidden,
    out of view or smaller than ``min_area_px``): ``valid`` is 0, ``measurement`` holds
    the last valid value (0 before any), ``centroid_px`` is NaN, and the run goes on.

    .. pydrake_system::

        name: BlobDetector
        input_ports:
        - color_image
        output_ports:
        - measurement
        - valid
        - centroid_px
        - area_px

    Args:
        period_s: T_h (s), one image per period.
        principal_point_px: (c_u, c_v).
        scale_px_per_m: s.
        colour: the marker's HSV range.
        min_area_px: smallest blob taken as the marker.
        pixel_noise_std_px, frame_drop_probability, occlusions_s, seed,
        search_window_px: as above.
    """

    def __init__(
        self,
        *,
        period_s: float,
        principal_point_px: Sequence[float],
        scale_px_per_m: float,
        colour: HsvRange = RED_MARKER,
        min_area_px: float = 20.0,
        pixel_noise_std_px: float = 0.0,
        frame_drop_probability: float = 0.0,
        occlusions_s: Sequence[Sequence[float]] = (),
        seed: int = 0,
        search_window_px: int = 64,
    ):
        super().__init__()
        self._period_s = check_period("period_s", period_s)
        self._scale = check_period("scale_px_per_m", scale_px_per_m)
        center = np.asarray(principal_point_px, dtype=float)
        if center.shape != (2,) or not np.all(np.isfinite(center)):
            raise ValueError(
                f"principal_point_px must be two finite numbers, got {principal_point_px!r}"
            )
        self._center = center
        self._colour = colour
        self._min_area = float(min_area_px)
        if not (math.isfinite(pixel_noise_std_px) and pixel_noise_std_px >= 0):
            raise ValueError(f"pixel_noise_std_px must be >= 0, got {pixel_noise_std_px!r}")
        if not 0.0 <= frame_drop_probability <= 1.0:
            raise ValueError(
                f"frame_drop_probability must be in [0, 1], got {frame_drop_probability!r}"
            )
        windows = [tuple(map(float, w)) for w in occlusions_s]
        if any(len(w) != 2 or not w[0] <= w[1] for w in windows):
            raise ValueError(
                f"occlusions_s must be [start, end] pairs with start <= end, got {occlusions_s!r}"
            )
        self._noise = float(pixel_noise_std_px)
        self._drop = float(frame_drop_probability)
        self._occlusions = windows
        self._seed = int(seed)

        if (
            isinstance(search_window_px, bool)
            or not isinstance(search_window_px, int)
            or (search_window_px < 0)
        ):
            raise ValueError(f"search_window_px must be an integer >= 0, got {search_window_px!r}")
        self._window = search_window_px

        self._image_port = self.DeclareAbstractInputPort(
            "color_image", AbstractValue.Make(ImageRgba8U())
        )
        self._held = self.DeclareDiscreteState(2)  # last valid Δx (m)
        self._last_centroid = self.DeclareDiscreteState([math.nan, math.nan])  # px
        self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)
        # One detection per image, shared by the four outputs and the update.
        self._detection_cache = self.DeclareCacheEntry(
            "detection",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(Detection(False)), calc=self._calc_detection
            ),
            {self.input_port_ticket(self._image_port.get_index()), self.time_ticket()},
        )
        self._measurement_port = self.DeclareVectorOutputPort(
            "measurement", BasicVector(2), self._calc_measurement
        )
        self._valid_port = self.DeclareVectorOutputPort(
            "valid",
            BasicVector(1),
            lambda context, output: output.SetAtIndex(0, float(self._detection(context).found)),
        )
        self._centroid_port = self.DeclareVectorOutputPort(
            "centroid_px",
            BasicVector(2),
            lambda context, output: output.SetFromVector(
                [self._detection(context).u, self._detection(context).v]
            ),
        )
        self._area_port = self.DeclareVectorOutputPort(
            "area_px",
            BasicVector(1),
            lambda context, output: output.SetAtIndex(0, self._detection(context).area),
        )

    @property
    def scale_px_per_m(self) -> float:
        return self._scale

    def to_metres(self, u: float, v: float) -> np.ndarray:
        """Δx (m, robot X and Y) of a pixel position."""
        return np.array([(u - self._center[0]) / self._scale, -(v - self._center[1]) / self._scale])

    def pixels_of_offset_matrix(self) -> np.ndarray:
        """[c | M] with (u, v) = c + M·[x_t; x_r] (X, Y each): the inverse of to_metres."""
        s = self._scale
        return np.array([[self._center[0], s, 0.0, -s, 0.0], [self._center[1], 0.0, -s, 0.0, s]])

    def _detection(self, context) -> Detection:
        return self._detection_cache.Eval(context)

    def _calc_detection(self, context, value):
        time = context.get_time()
        k = round(time / self._period_s)
        rng = np.random.default_rng([self._seed, k]) if (self._noise or self._drop) else None
        lost = any(start <= time <= end for start, end in self._occlusions) or (
            self._drop > 0 and rng.random() < self._drop
        )
        if lost:
            value.set_value(Detection(False))
            return
        pixels = self._image_port.Eval(context).data
        detection = None
        last_u, last_v = context.get_discrete_state(self._last_centroid).get_value()
        if self._window and math.isfinite(last_u):
            u, v, half = int(round(last_u)), int(round(last_v)), self._window
            window = (u - half, v - half, u + half + 1, v + half + 1)
            detection = detect_blob(pixels, self._colour, min_area_px=self._min_area, window=window)
            if detection is not None and not detection.found:
                detection = None  # lost from the window: look everywhere
        if detection is None:
            detection = detect_blob(pixels, self._colour, min_area_px=self._min_area)
        if detection.found and self._noise > 0:
            du, dv = rng.normal(0.0, self._noise, size=2)
            detection = Detection(True, detection.u + du, detection.v + dv, detection.area)
        value.set_value(detection)

    def _calc_measurement(self, context, output):
        detection = self._detection(context)
        if detection.found:
            output.SetFromVector(self.to_metres(detection.u, detection.v))
        else:
            output.SetFromVector(context.get_discrete_state(self._held).get_value())

    def _update(self, context, discrete_state):
        detection = self._detection(context)
        discrete_state.set_value(self._last_centroid, [detection.u, detection.v])
        if detection.found:
            discrete_state.set_value(self._held, self.to_metres(detection.u, detection.v))
