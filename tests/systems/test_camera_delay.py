import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from vs_drake.systems.camera_delay import CameraDelay
from vs_drake.systems.expression_source import ExpressionSource

PERIOD = 0.04


def test_structure():
    delay = CameraDelay(period_s=PERIOD, delay_steps=2, size=2)
    assert [delay.get_input_port(i).get_name() for i in range(delay.num_input_ports())] == [
        "measurement",
        "robot_position",
        "valid",
    ]
    assert [delay.get_output_port(i).get_name() for i in range(delay.num_output_ports())] == [
        "delayed_measurement",
        "delayed_robot_position",
        "delayed_valid",
    ]
    assert delay.GetInputPort("measurement").size() == 2
    assert delay.GetOutputPort("delayed_valid").size() == 1
    context = delay.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 2  # history, started
    assert context.get_discrete_state(0).size() == 2 * (2 * 2 + 1)
    assert (
        CameraDelay(period_s=PERIOD, delay_steps=0)
        .CreateDefaultContext()
        .num_discrete_state_groups()
        == 0
    )
    # Before the first sample the output is the current input (at rest before t = 0).
    assert delay.HasDirectFeedthrough(0, 0)


def _fixed_context(delay, measurement, robot, valid=1.0):
    context = delay.CreateDefaultContext()
    delay.GetInputPort("measurement").FixValue(context, measurement)
    delay.GetInputPort("robot_position").FixValue(context, robot)
    delay.GetInputPort("valid").FixValue(context, [valid])
    return context


def test_one_update_shifts_the_history():
    delay = CameraDelay(period_s=PERIOD, delay_steps=2, gain=3.0)
    context = _fixed_context(delay, [0.5], [7.0], 1.0)
    # Not started: outputs equal k_v·Δx(0), x_r(0), valid(0).
    assert delay.GetOutputPort("delayed_measurement").Eval(context)[0] == 1.5
    assert delay.GetOutputPort("delayed_robot_position").Eval(context)[0] == 7.0
    first = delay.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_array_equal(first.get_vector(0).get_value(), [0.5, 7.0, 1.0] * 2)
    np.testing.assert_array_equal(first.get_vector(1).get_value(), [1.0])
    # Started with history [Δx(k-1), Δx(k-2)] = [[0.2, 5, 1], [0.1, 4, 0]].
    context.SetDiscreteState(0, [0.2, 5.0, 1.0, 0.1, 4.0, 0.0])
    context.SetDiscreteState(1, [1.0])
    assert delay.GetOutputPort("delayed_measurement").Eval(context)[0] == pytest.approx(3.0 * 0.1)
    assert delay.GetOutputPort("delayed_robot_position").Eval(context)[0] == 4.0
    assert delay.GetOutputPort("delayed_valid").Eval(context)[0] == 0.0
    shifted = delay.EvalUniquePeriodicDiscreteUpdate(context)
    np.testing.assert_array_equal(shifted.get_vector(0).get_value(), [0.5, 7.0, 1.0, 0.2, 5.0, 1.0])


@pytest.mark.parametrize("d", [0, 1, 2, 5])
def test_simulated_output_is_the_sample_taken_d_periods_earlier(d):
    builder = DiagramBuilder()
    ramp = builder.AddSystem(ExpressionSource(expressions=["1 + t"]))
    robot = builder.AddSystem(ExpressionSource(expressions=["10 * t"]))
    valid = builder.AddSystem(ConstantVectorSource([1.0]))
    delay = builder.AddSystem(CameraDelay(period_s=PERIOD, delay_steps=d, gain=2.0))
    builder.Connect(ramp.get_output_port(), delay.GetInputPort("measurement"))
    builder.Connect(robot.get_output_port(), delay.GetInputPort("robot_position"))
    builder.Connect(valid.get_output_port(), delay.GetInputPort("valid"))
    measurement_log = LogVectorOutput(delay.GetOutputPort("delayed_measurement"), builder, PERIOD)
    robot_log = LogVectorOutput(delay.GetOutputPort("delayed_robot_position"), builder, PERIOD)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(20 * PERIOD)
    context = simulator.get_context()
    k = np.arange(21)
    sample_k = np.maximum(k - d, 0)  # the sample released at t_k, at rest before t = 0
    log = measurement_log.FindLog(context)
    np.testing.assert_allclose(log.sample_times(), k * PERIOD, atol=1e-12)
    np.testing.assert_allclose(log.data()[0], 2.0 * (1 + sample_k * PERIOD), atol=1e-12)
    np.testing.assert_allclose(
        robot_log.FindLog(context).data()[0], 10 * sample_k * PERIOD, atol=1e-12
    )


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(period_s=0.0, delay_steps=2), "period_s must be > 0"),
        (dict(period_s=float("nan"), delay_steps=2), "period_s must be a finite number"),
        (dict(period_s=PERIOD, delay_steps=-1), "delay_steps must be an integer >= 0"),
        (dict(period_s=PERIOD, delay_steps=1.5), "delay_steps must be an integer >= 0"),
        (dict(period_s=PERIOD, delay_steps=2, gain=float("inf")), "gain must be a finite number"),
        (dict(period_s=PERIOD, delay_steps=2, size=0), "size must be an integer >= 1"),
    ],
)
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        CameraDelay(**kwargs)
