"""DiscreteDerivative: Der(z) = (z − 1)/(T z) held as state in a LeafSystem."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from vs_drake.systems.discrete_derivative import DiscreteDerivative


class _Host(LeafSystem):
    def __init__(self):
        super().__init__()
        self.derivative = DiscreteDerivative(self, period_s=0.5, size=2)
        self.input = self.DeclareVectorInputPort("y", 2)
        self.DeclarePeriodicDiscreteUpdateEvent(
            0.5, 0.0, lambda c, s: self.derivative.store(s, self.input.Eval(c))
        )


def test_declares_memory_and_flag():
    context = _Host().CreateDefaultContext()
    assert context.num_discrete_state_groups() == 2
    assert context.get_discrete_state(0).size() == 2 and context.get_discrete_state(1).size() == 1


def test_zero_before_the_first_sample_then_backward_difference():
    host = _Host()
    context = host.CreateDefaultContext()
    host.input.FixValue(context, [1.0, -2.0])
    np.testing.assert_array_equal(
        host.derivative.derivative(context, np.array([1.0, -2.0])), [0, 0]
    )
    stored = host.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(stored)
    np.testing.assert_array_equal(context.get_discrete_state(0).get_value(), [1.0, -2.0])
    np.testing.assert_allclose(
        host.derivative.derivative(context, np.array([2.0, 0.0])),
        [(2.0 - 1.0) / 0.5, (0.0 + 2.0) / 0.5],
    )
