"""The rules every recursive predictor shares: timing, start, coasting, restart (issue 5)."""

import math

import numpy as np
import pytest
from predictor_stepping import PERIOD, RECURSIVE_PREDICTORS, step_through
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.recursive_predictor import RecursivePredictor

NAMES = list(RECURSIVE_PREDICTORS)


def _make(name, d=2, **options):
    return RECURSIVE_PREDICTORS[name](period_s=PERIOD, delay_steps=d, **options)


def _state(context):
    return np.concatenate(
        [
            context.get_discrete_state(i).get_value()
            for i in range(context.num_discrete_state_groups())
        ]
    )


@pytest.mark.parametrize("name", NAMES)
def test_structure(name):
    predictor = _make(name, size=3)
    assert isinstance(predictor, RecursivePredictor)
    assert predictor.num_input_ports() == 2 and predictor.num_output_ports() == 3
    z = predictor.GetInputPort("delayed_target_position").get_index()
    for port in ("predicted_target_position", "predicted_target_velocity", "prediction_variance"):
        assert predictor.GetOutputPort(port).size() == 3
        assert predictor.HasDirectFeedthrough(z, predictor.GetOutputPort(port).get_index())
    assert predictor.delay_steps == 2


@pytest.mark.parametrize("name", NAMES)
def test_before_the_first_valid_sample_the_input_passes_with_infinite_variance(name):
    logs, context = step_through(_make(name), [0.3, 0.7, -0.2], valid=[0, 0, 0])
    np.testing.assert_array_equal(logs["predicted_target_position"][:, 0], [0.3, 0.7, -0.2])
    np.testing.assert_array_equal(logs["predicted_target_velocity"][:, 0], [0, 0, 0])
    assert np.all(np.isinf(logs["prediction_variance"]))
    np.testing.assert_array_equal(context.get_discrete_state(0).get_value(), [0.0, 0.0])


@pytest.mark.parametrize("name", NAMES)
def test_a_start_is_at_rest_at_the_measurement(name):
    logs, context = step_through(_make(name, d=5), [0.3, 1.25], valid=[0, 1])
    assert logs["predicted_target_position"][1, 0] == pytest.approx(1.25, rel=1e-15)
    assert logs["predicted_target_velocity"][1, 0] == 0.0
    assert math.isfinite(logs["prediction_variance"][1, 0])
    np.testing.assert_array_equal(context.get_discrete_state(0).get_value(), [1.0, 0.0])


@pytest.mark.parametrize("name", NAMES)
def test_the_simulator_uses_the_newest_measurement_at_its_own_instant(name):
    """Logged at t_k, x̂_t(k) is the step computed from z(k) = x(t_k), not from z(k−1)."""
    signal = "sin(3*t) + t"
    builder = DiagramBuilder()
    source = builder.AddSystem(ExpressionSource(expressions=[signal]))
    valid = builder.AddSystem(ExpressionSource(expressions=["1"]))
    predictor = builder.AddSystem(_make(name))
    builder.Connect(source.get_output_port(), predictor.GetInputPort("delayed_target_position"))
    builder.Connect(valid.get_output_port(), predictor.GetInputPort("measurement_valid"))
    logs = {
        port: LogVectorOutput(predictor.GetOutputPort(port), builder, PERIOD)
        for port in ("predicted_target_position", "predicted_target_velocity")
    }
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(20 * PERIOD)
    t = np.arange(21) * PERIOD
    stepped, _ = step_through(_make(name), source.evaluate(t)[0])
    for port, log in logs.items():
        recorded = log.FindLog(simulator.get_context())
        np.testing.assert_allclose(recorded.sample_times(), t, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(recorded.data()[0], stepped[port][:, 0])


@pytest.mark.parametrize("name", NAMES)
def test_coasting_continues_the_model_and_grows_the_variance(name):
    predictor = _make(name, max_coast_steps=6)
    ramp = 0.5 + 0.08 * np.arange(40)
    valid = np.ones(40)
    valid[30:36] = 0  # a gap of 6 = max_coast_steps samples
    logs, _ = step_through(predictor, np.where(valid > 0, ramp, -99.0), valid)
    variance = logs["prediction_variance"][:, 0]
    assert np.all(np.diff(variance[29:36]) > 0)
    # The gap is bridged: no restart, so the velocity is not reset to 0 after it.
    assert logs["predicted_target_velocity"][36, 0] > 1.0


@pytest.mark.parametrize("name", NAMES)
def test_a_gap_longer_than_max_coast_restarts_from_the_first_valid_sample(name):
    samples = np.sin(np.arange(30) * 0.3)
    valid = np.ones(30)
    valid[20:25] = 0  # 5 invalid samples > max_coast_steps = 4
    logs, context = step_through(_make(name, max_coast_steps=4), samples, valid)
    fresh_logs, fresh_context = step_through(_make(name, max_coast_steps=4), samples[25:])
    # (== up to the fuzzy centre average's rounding)
    assert logs["predicted_target_position"][25, 0] == pytest.approx(samples[25], rel=1e-15)
    if name == "fuzzy":  # its invisibility remembers the gap; its filters restarted
        np.testing.assert_array_equal(
            context.get_discrete_state(1).get_value(),
            fresh_context.get_discrete_state(1).get_value(),
        )
        return
    for port in logs:
        np.testing.assert_array_equal(logs[port][25:], fresh_logs[port], err_msg=port)
    np.testing.assert_array_equal(_state(context), _state(fresh_context))


@pytest.mark.parametrize("name", NAMES)
def test_valid_means_above_one_half(name):
    logs, context = step_through(_make(name), [1.0, 2.0, 3.0], valid=[0.4, 0.6, 0.4])
    assert np.isinf(logs["prediction_variance"][0, 0])
    assert logs["predicted_target_position"][1, 0] == 2.0  # the start
    np.testing.assert_array_equal(context.get_discrete_state(0).get_value(), [1.0, 1.0])


def test_the_base_class_has_no_memory_rules():
    predictor = RecursivePredictor(period_s=PERIOD, delay_steps=1)
    context = predictor.CreateDefaultContext()
    predictor.GetInputPort("delayed_target_position").FixValue(context, [0.0])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    with pytest.raises(NotImplementedError):
        predictor.GetOutputPort("predicted_target_position").Eval(context)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize(
    "options,message",
    [
        ({"delay_steps": -1}, "delay_steps must be an integer >= 0, got -1"),
        ({"delay_steps": 1.0}, "delay_steps must be an integer >= 0, got 1.0"),
        ({"measurement_std_m": 0.0}, "measurement_std_m must be > 0, got 0.0"),
        ({"max_coast_steps": -2}, "max_coast_steps must be an integer >= 0, got -2"),
        ({"period_s": -0.04}, "period_s must be > 0"),
        ({"size": 0}, "size must be an integer >= 1"),
    ],
)
def test_bad_common_arguments(name, options, message):
    arguments = {"period_s": PERIOD, "delay_steps": 2} | options
    with pytest.raises(ValueError, match=message):
        RECURSIVE_PREDICTORS[name](**arguments)
