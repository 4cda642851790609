import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.perfect_predictor import PerfectPredictor

PERIOD = 0.04


def _context(predictor, true_target, delayed=0.0):
    context = predictor.CreateDefaultContext()
    predictor.GetInputPort("delayed_target_position").FixValue(context, [delayed])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    predictor.GetInputPort("true_target_position").FixValue(context, [true_target])
    return context


def test_structure():
    predictor = PerfectPredictor(period_s=PERIOD, size=2)
    assert predictor.GetInputPort("true_target_position").size() == 2
    for name in ("predicted_target_position", "predicted_target_velocity", "prediction_variance"):
        assert predictor.GetOutputPort(name).size() == 2
    context = predictor.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 2  # x_t(k-1), started
    position = predictor.GetOutputPort("predicted_target_position").get_index()
    true_target = predictor.GetInputPort("true_target_position").get_index()
    assert predictor.HasDirectFeedthrough(true_target, position)


def test_one_step_is_position_and_backward_difference():
    predictor = PerfectPredictor(period_s=PERIOD)
    context = _context(predictor, true_target=1.3, delayed=-9.0)
    assert predictor.GetOutputPort("predicted_target_position").Eval(context)[0] == 1.3
    # At rest before t = 0: Der(z) x_t = 0 at k = 0.
    assert predictor.GetOutputPort("predicted_target_velocity").Eval(context)[0] == 0.0
    update = predictor.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(0).get_value()[0] == 1.3
    context.SetDiscreteState(0, [1.0])
    context.SetDiscreteState(1, [1.0])
    assert predictor.GetOutputPort("predicted_target_velocity").Eval(context)[0] == pytest.approx(
        (1.3 - 1.0) / PERIOD, rel=1e-14
    )
    assert predictor.GetOutputPort("prediction_variance").Eval(context)[0] == 0.0


def test_simulated_velocity_lags_by_the_backward_difference():
    builder = DiagramBuilder()
    target = builder.AddSystem(ExpressionSource(expressions=["t**2"]))
    valid = builder.AddSystem(ConstantVectorSource([1.0]))
    predictor = builder.AddSystem(PerfectPredictor(period_s=PERIOD))
    builder.Connect(target.get_output_port(), predictor.GetInputPort("true_target_position"))
    builder.Connect(target.get_output_port(), predictor.GetInputPort("delayed_target_position"))
    builder.Connect(valid.get_output_port(), predictor.GetInputPort("measurement_valid"))
    log = LogVectorOutput(predictor.GetOutputPort("predicted_target_velocity"), builder, PERIOD)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(10 * PERIOD)
    t = np.arange(11) * PERIOD
    expected = np.concatenate([[0.0], (t[1:] ** 2 - t[:-1] ** 2) / PERIOD])
    np.testing.assert_allclose(log.FindLog(simulator.get_context()).data()[0], expected, atol=1e-12)


def test_bad_arguments():
    with pytest.raises(ValueError, match="period_s must be > 0"):
        PerfectPredictor(period_s=-1.0)
    with pytest.raises(ValueError, match="size must be an integer >= 1"):
        PerfectPredictor(period_s=PERIOD, size=0)
