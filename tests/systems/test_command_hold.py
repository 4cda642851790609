import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, ZeroOrderHold

from vs_drake.systems.command_hold import CommandHold
from vs_drake.systems.expression_source import ExpressionSource

T = 0.04


def test_structure():
    hold = CommandHold(period_s=T, size=2)
    assert hold.get_input_port().get_name() == "command" and hold.get_input_port().size() == 2
    assert hold.get_output_port().get_name() == "held_command"
    context = hold.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 1
    assert not hold.HasDirectFeedthrough(0, 0)
    np.testing.assert_array_equal(hold.get_output_port().Eval(context), [0.0, 0.0])  # t < 0


def test_one_sample_stores_the_input():
    # pydrake binds no one-shot call for periodic unrestricted updates: take one step.
    hold = CommandHold(period_s=T)
    simulator = Simulator(hold)
    context = simulator.get_mutable_context()
    hold.get_input_port().FixValue(context, [2.5])
    simulator.AdvanceTo(T / 2)  # the sample at t = 0
    assert context.get_discrete_state(0).get_value()[0] == 2.5
    hold.get_input_port().FixValue(context, [-1.0])
    simulator.AdvanceTo(0.9 * T)  # no sample before t = T
    assert hold.get_output_port().Eval(context)[0] == 2.5


class _FastReader(LeafSystem):
    """Records, at each of its updates, the time and the value its input shows."""

    def __init__(self, period):
        super().__init__()
        self.seen = []
        self.input = self.DeclareVectorInputPort("u", 1)
        self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

    def _update(self, context, state):
        self.seen.append((context.get_time(), self.input.Eval(context)[0]))


def _seen_by_fast_reader(hold_factory):
    builder = DiagramBuilder()
    ramp = builder.AddSystem(ExpressionSource(expressions=["1 + t"]))
    hold = builder.AddSystem(hold_factory())
    reader = builder.AddSystem(_FastReader(T / 4))
    builder.Connect(ramp.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), reader.get_input_port())
    Simulator(builder.Build()).AdvanceTo(3 * T)
    return reader.seen


def test_a_low_level_update_at_t_k_already_sees_the_command_of_t_k():
    """The command sampled at t_k acts over [t_k, t_{k+1}): fast step j reads u(floor(j/4))."""
    seen = _seen_by_fast_reader(lambda: CommandHold(period_s=T))
    assert len(seen) == 12
    for j, (time, value) in enumerate(seen):
        assert time == pytest.approx(j * T / 4, abs=1e-15)
        assert value == pytest.approx(1 + (j // 4) * T, abs=1e-15)


def test_drakes_discrete_zoh_would_be_one_fast_step_late():
    """Why CommandHold exists: with ZeroOrderHold the fast update at t_k still reads u(k−1)."""
    seen = _seen_by_fast_reader(lambda: ZeroOrderHold(T, 1))
    assert seen[4][1] == pytest.approx(1.0)  # at t_1 it still holds u(0), not u(1)


def test_simulated_output_is_piecewise_constant():
    builder = DiagramBuilder()
    ramp = builder.AddSystem(ExpressionSource(expressions=["t"]))
    hold = builder.AddSystem(CommandHold(period_s=T))
    builder.Connect(ramp.get_output_port(), hold.get_input_port())
    log = LogVectorOutput(hold.get_output_port(), builder, T / 2)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(2 * T)
    data = log.FindLog(simulator.get_context())
    # Logged at t before that instant's update: 0 at t=0 (before the first sample), then
    # u(k) = t_k over [t_k, t_{k+1}).
    np.testing.assert_allclose(data.data()[0], [0.0, 0.0, 0.0, T, T], atol=1e-15)


def test_bad_arguments():
    with pytest.raises(ValueError, match="period_s must be > 0"):
        CommandHold(period_s=0.0)
    with pytest.raises(ValueError, match="size must be an integer >= 1"):
        CommandHold(period_s=T, size=0)
