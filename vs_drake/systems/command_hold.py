"""CommandHold: the zero-order hold ZOH_Th that applies ẋ_rCont(k) from t_k on (Fig. 3)."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_period, check_size

__all__ = ["CommandHold"]


class CommandHold(LeafSystem):
    r"""Samples the kinematic command at every t_k = k·T_h and holds it until t_{k+1}.

    .. math::

        y(t) = u(k), \qquad t \in [t_k, t_{k+1}), \qquad y(t) = 0 \text{ for } t < 0

    Why not Drake's ZeroOrderHold: at an instant t_k, Drake applies every discrete
    update from the values *before* that instant, so a low-level loop updating at the
    same t_k would still read u(k−1) from a discrete hold and the new command would act
    one fast period late. This hold samples with an *unrestricted* update, which the
    Simulator performs before the discrete updates of the same instant: the low-level
    systems updating at t_k already read u(k), and the loop keeps the camera's d as its
    only delay (PAPER-NOTES, "Conventions"). The sampled command itself is computed
    from the values before the instant, like every other step-k signal.

    .. pydrake_system::

        name: CommandHold
        input_ports:
        - command
        output_ports:
        - held_command

    Args:
        period_s: T_h (s).
        size: number of axes.
    """

    def __init__(self, *, period_s: float, size: int = 1):
        super().__init__()
        self._period_s = check_period("period_s", period_s)
        size = check_size(size)
        self._command_port = self.DeclareVectorInputPort("command", size)
        self._held = self.DeclareDiscreteState(size)  # commands before t = 0 are zero
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._period_s, 0.0, self._sample)
        self._held_port = self.DeclareVectorOutputPort(
            "held_command",
            BasicVector(size),
            lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._held).get_value()
            ),
            prerequisites_of_calc={self.xd_ticket()},
        )

    @property
    def period_s(self) -> float:
        return self._period_s

    def _sample(self, context, state):
        state.get_mutable_discrete_state(self._held).set_value(self._command_port.Eval(context))
