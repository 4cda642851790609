"""FrameTap: hands every k-th camera image, with what was detected, to a callback."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem
from pydrake.systems.sensors import ImageRgba8U

from vs_drake.validation import check_period

__all__ = ["CameraFrame", "FrameTap"]


@dataclass(frozen=True)
class CameraFrame:
    index: int  # k, the frame taken at t_k
    time_s: float
    rgba: np.ndarray  # H×W×4 uint8, a copy
    centroid_px: np.ndarray  # detected (u, v), NaN when not found
    valid: bool
    true_px: np.ndarray  # the marker's true (u, v)


class FrameTap(LeafSystem):
    """At every ``every``-th t_k, calls ``callback(CameraFrame)`` (a periodic publish).

    The callback does whatever I/O the caller wants (the CLI writes PNGs and a video);
    the system itself has no state and changes nothing.

    .. pydrake_system::

        name: FrameTap
        input_ports:
        - color_image
        - centroid_px
        - valid
        - true_px

    Args:
        period_s: T_h (s).
        callback: called with each tapped :class:`CameraFrame`.
        every: tap one frame in ``every`` (>= 1).
    """

    def __init__(self, *, period_s: float, callback: Callable[[CameraFrame], None], every: int = 1):
        super().__init__()
        period = check_period("period_s", period_s)
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        if not callable(callback):
            raise ValueError(f"callback must be callable, got {callback!r}")
        self._period_s = period
        self._every = every
        self._callback = callback
        self._image_port = self.DeclareAbstractInputPort(
            "color_image", AbstractValue.Make(ImageRgba8U())
        )
        self._centroid_port = self.DeclareVectorInputPort("centroid_px", 2)
        self._valid_port = self.DeclareVectorInputPort("valid", 1)
        self._true_port = self.DeclareVectorInputPort("true_px", 2)
        # Publish at every T_h and skip, rather than at every·T_h: fl(j·every·T_h) need
        # not equal fl(k·T_h) to the bit, and the tap must see the kinematic instants.
        self.DeclarePeriodicPublishEvent(period, 0.0, self._tap)

    def _tap(self, context):
        time = context.get_time()
        if round(time / self._period_s) % self._every:
            return
        self._callback(
            CameraFrame(
                index=round(time / self._period_s),
                time_s=time,
                rgba=np.array(self._image_port.Eval(context).data, copy=True),
                centroid_px=self._centroid_port.Eval(context).copy(),
                valid=bool(self._valid_port.Eval(context)[0]),
                true_px=self._true_port.Eval(context).copy(),
            )
        )
