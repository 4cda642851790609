"""DivergenceGuard: ends a simulation when the robot position leaves a bound."""

from __future__ import annotations

from pydrake.systems.framework import EventStatus, LeafSystem

from vs_drake.validation import check_axis_vector, check_period, check_size

__all__ = ["DivergenceGuard"]


class DivergenceGuard(LeafSystem):
    """At every t_k = k·T_h, stops the Simulator if any |x_r| > its limit or is not finite.

    A periodic publish event returning ``EventStatus.ReachedTermination``: the
    Simulator ends ``AdvanceTo`` at that instant, after the instant's other publishes
    (so loggers keep the sample that diverged). Checking at T_h rather than after every
    integration step keeps the check off the 1 kHz path.

    .. pydrake_system::

        name: DivergenceGuard
        input_ports:
        - position

    Args:
        period_s: T_h (s).
        limit_m: the bound on |x_r| (m), > 0: one number, or one per axis.
        size: number of axes.
    """

    def __init__(self, *, period_s: float, limit_m: float, size: int = 1):
        super().__init__()
        period = check_period("period_s", period_s)
        size = check_size(size)
        self._limits = check_axis_vector("limit_m", limit_m, size, positive=True).tolist()
        self._position_port = self.DeclareVectorInputPort("position", size)
        self.DeclarePeriodicPublishEvent(period, 0.0, self._check)

    def _check(self, context):
        positions = self._position_port.Eval(context)
        # Plain comparisons: NaN fails them.
        if all(-b <= x <= b for x, b in zip(positions, self._limits, strict=True)):
            return EventStatus.Succeeded()
        return EventStatus.ReachedTermination(self, "diverged")
